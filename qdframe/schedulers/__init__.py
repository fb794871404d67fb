"""Schedulers: how a generation's batch is shared among the emitters. Registered names in brackets.

:class:`Fixed` [fixed]: every emitter every generation, in fixed shares. :class:`Bandit`
[bandit]: UCB1 over the emitters (Multi-Emitter MAP-Elites). Both follow
:class:`~qdframe.schedulers.base.Scheduler`.
"""

from qdframe.schedulers.bandit import Bandit
from qdframe.schedulers.base import Scheduler
from qdframe.schedulers.fixed import Fixed

__all__ = ["Bandit", "Fixed", "Scheduler"]
