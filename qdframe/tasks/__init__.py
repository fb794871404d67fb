"""Built-in benchmark tasks, registered as the ``benchmarks`` plugin.

- ``sphere`` and ``rastrigin``: the standard QD benchmarks of pyribs and QDax: the negated
  (shifted) function as fitness, descriptors the clipped sums of the two genome halves.
- ``arm``: the planar arm: joint angles -> end-effector position, fitness -variance of angles.
"""

from qdframe.plugins import hookimpl
from qdframe.tasks.arm import PlanarArm
from qdframe.tasks.functions import Rastrigin, Sphere


@hookimpl
def qdframe_register(registry):
    registry.add("task", "sphere", Sphere)
    registry.add("task", "rastrigin", Rastrigin)
    registry.add("task", "arm", PlanarArm)


__all__ = ["PlanarArm", "Rastrigin", "Sphere"]
