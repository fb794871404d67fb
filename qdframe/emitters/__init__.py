"""Emitters and schedulers: who makes a generation's genomes. Registered names in brackets.

Emitters (qdframe.emitters.base.Emitter): :class:`Selection` [selection] (selector and
variation, today's loop), :class:`CMAME` [cma_me], :class:`CMAMAE` [cma_mae]. Schedulers
(qdframe.emitters.schedulers): :class:`Fixed` [fixed] shares, :class:`Bandit` [bandit] (UCB1).
"""

from .base import Emitter
from .cma import CMAMAE, CMAME
from .cmaes import CMAES
from .schedulers import Bandit, Fixed, Scheduler
from .selection import Selection

__all__ = ["CMAES", "CMAMAE", "CMAME", "Bandit", "Emitter", "Fixed", "Scheduler", "Selection"]
