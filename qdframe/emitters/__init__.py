"""Emitters: who makes a generation's genomes. Registered names in brackets.

Emitters (qdframe.emitters.base.Emitter): :class:`Selection` [selection] (selector and
variation, today's loop), :class:`CMAME` [cma_me], :class:`CMAMAE` [cma_mae]; :class:`CMAES`
is the CMA-ES the two CMA emitters run. How a batch is shared among them: qdframe.schedulers.
"""

from qdframe.emitters.base import Emitter
from qdframe.emitters.cma import CMAMAE, CMAME
from qdframe.emitters.cmaes import CMAES
from qdframe.emitters.selection import Selection

__all__ = ["CMAES", "CMAMAE", "CMAME", "Emitter", "Selection"]
