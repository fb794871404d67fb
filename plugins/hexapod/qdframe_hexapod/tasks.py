"""qdframe tasks of legged robots: layer-1 primitives, layer-2 walks and the single-layer baseline.

PrimitiveTask, WalkTask and SingleLayerTask work for any robot.LeggedSpec; a robot plugin subclasses
them and sets the class attributes ``spec`` (the robot), ``swing_first`` (the legs whose gait starts
with a swing) and ``walk_low`` / ``walk_high`` (the reach of 5 cycles, the walks' descriptor box).
The hexapod's are HexapodPrimitiveTask, HexapodWalkTask and HexapodSingleLayerTask.

All are deterministic (seeds are ignored). Walk and baseline evaluations run on the physics engine
named by ``engine`` ("pybullet" or "mujoco", engines/) and are invalid when the robot flips over
or leaves the ground; their fitness is then -pi and their descriptor the pose at the stop.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar, Literal, Optional, Sequence

import numpy as np
from qdframe.legacy import renamed
from qdframe.recipes.schema import is_placeholder
from qdframe.task import Evaluation, Task

from qdframe_hexapod import baseline, fitness, gait, primitives
from qdframe_hexapod.robot import PEXOD, LeggedSpec
from qdframe_hexapod.engines.contract import Engine, check_timestep

Orientation = Literal["direction", "unwrapped", "axis"]  # fitness.ORIENTATIONS

DEFAULT_TIMESTEP = 1 / 240
# Reach of layer 2 and of the baseline in 5 cycles (docs/hexapod-physics.md): the 100 x 100 grid.
WALK_DESCRIPTOR_LOW = np.array([-1.25, -0.8])
WALK_DESCRIPTOR_HIGH = np.array([1.25, 0.8])
_CHUNK = 64  # genomes whose trajectories are built at once (memory: 64 x 1200 x 18 floats)


def load_leg_repertoire(source, where: str = "repertoire") -> gait.Repertoire:
    """A leg repertoire from a run folder (qdframe.storage.results.load_archive), an .npz file with arrays
    "genome" (m, 3) and "descriptor" (m, 3), a dict of those arrays, or a Repertoire. A source
    that is not a leg repertoire (a layer-2 run, say) is a ValueError naming ``where``."""
    if isinstance(source, gait.Repertoire):
        return source
    name = source if isinstance(source, (str, Path)) else "the given arrays"
    if isinstance(source, (str, Path)):
        path = Path(source)
        if path.is_dir():
            from qdframe.storage.results import load_archive  # provided by the core

            source = load_archive(path)
        elif not path.exists():
            raise ValueError(f"{where}: {path} does not exist")
        else:
            try:
                with np.load(path) as data:
                    source = {k: data[k] for k in data.files}
            except (OSError, ValueError) as exc:
                raise ValueError(f"{where}: {path} is not a run folder or an .npz file ({exc})") from None
    genome, descriptor = (np.asarray(source.get(k, np.zeros((0, 0)))) for k in ("genome", "descriptor"))
    if genome.ndim != 2 or descriptor.ndim != 2 or genome.shape[1:] != (3,) or descriptor.shape[1:] != (3,):
        raise ValueError(f"{where}: {name} is not a layer-1 leg repertoire: its genomes have "
                         f"{genome.shape[1] if genome.ndim == 2 else '?'} values and its descriptors "
                         f"{descriptor.shape[1] if descriptor.ndim == 2 else '?'} (a leg repertoire, "
                         f"a run of a primitive task, has 3 and 3)")
    if len(genome) == 0:
        raise ValueError(f"{where}: {name} has no primitives")
    return gait.Repertoire(genome, descriptor)


class _PhysicsTask(Task):
    """Shared part of the walking tasks: one simulator (of ``engine``, engines/) per worker,
    trajectories -> Evaluation.

    Parameters:
        timestep: the physics step (s, > 0 and at most what the engine integrates stably:
            pybullet 1/40, MuJoCo 1/80)
        self_collision: simulate contacts between the links of different legs (false: legs pass
            through each other; a leg with itself or the body never collides)
        servo_tau: time constant of the first-order joint servos (s, > 0)
        min_distance: a walk ending closer than this to its start is scored against the start
            orientation (the arc's tangent is noise there) (m, >= 0)
        engine: the physics engine, ``pybullet`` or ``mujoco`` (engines/)
        orientation: how the arrival-orientation error is read (fitness.py): ``direction``
            (-|wrap(yaw - tangent)|, in [-pi, 0]), ``unwrapped`` (no wrap, in [-2 pi, 0]) or
            ``axis`` (the tangent as a line, in [-pi/2, 0])
    """

    spec: ClassVar[LeggedSpec] = PEXOD
    walk_low: ClassVar[np.ndarray] = WALK_DESCRIPTOR_LOW
    walk_high: ClassVar[np.ndarray] = WALK_DESCRIPTOR_HIGH
    # added after runs were made: left out of the recipe hash at their defaults (qdframe.recipes.recipe)
    hashed_when_set: ClassVar[tuple[str, ...]] = ("engine", "orientation")
    status_params: ClassVar[tuple[str, ...]] = ("engine",)  # named by qdframe status
    # no setting draws on the seed (no noise, no random terrain; the engines reset history-free):
    # a walk is a function of the genome, so a copy takes its cached result (qdframe/executors/cache.py)
    deterministic: ClassVar[bool] = True

    def __init__(self, timestep: float, self_collision: bool, servo_tau: float,
                 min_distance: float, engine: str, orientation: str = "direction") -> None:
        if orientation not in fitness.ORIENTATIONS:
            raise ValueError(f"orientation must be one of {', '.join(fitness.ORIENTATIONS)}, got {orientation!r}")
        if not servo_tau > 0:
            raise ValueError(f"servo_tau must be > 0 s (the servos' time constant), got {servo_tau}")
        if not min_distance >= 0:
            raise ValueError(f"min_distance must be >= 0 m, got {min_distance}")
        self.engine = engine
        self.orientation = orientation
        self.timestep = check_timestep(timestep, engine)
        self.self_collision = self_collision
        self.servo_tau = servo_tau
        self.min_distance = min_distance
        self.descriptor_dim = 2
        self.descriptor_names = ("final x in the start frame (m)", "final y (m)")
        self.fitness_name = "-|arrival-orientation error| (rad)" + (
            "" if orientation == "direction" else f", read as {orientation!r}")
        self.fitness_low = float(fitness.LOWEST[orientation])  # also what an invalid walk scores
        self.descriptor_low = np.array(self.walk_low, dtype=float)
        self.descriptor_high = np.array(self.walk_high, dtype=float)
        self.simulator = None

    def setup(self) -> None:
        if self.simulator is None:
            # made here, not in __init__: registering the plugin must not load a physics engine
            from qdframe_hexapod.engines import make_simulator

            self.simulator = make_simulator(self.engine, spec=self.spec, timestep=self.timestep,
                                            self_collision=self.self_collision, servo_tau=self.servo_tau)

    def close(self) -> None:
        if self.simulator is not None:
            self.simulator.close()
            self.simulator = None

    def __getstate__(self) -> dict:
        """Pickle the parameters only; the simulator is rebuilt by setup() where the task lands."""
        return {**self.__dict__, "simulator": None}

    def trajectories(self, genomes: np.ndarray) -> np.ndarray:
        """Joint targets (n, steps, spec.n_joints) rad of genomes (n, genome_dim), as evaluate() runs them."""
        raise NotImplementedError

    def evaluate(self, genomes: np.ndarray, seeds: np.ndarray | None = None) -> Evaluation:
        """Genomes (n, genome_dim), clipped to the bounds; seeds are ignored (deterministic)."""
        self.setup()
        g = np.asarray(genomes, dtype=float).reshape(-1, self.genome_dim)
        g = np.clip(g, self.genome_low, self.genome_high)
        results = []
        for start in range(0, len(g), _CHUNK):
            for traj in self.trajectories(g[start:start + _CHUNK]):
                results.append(self.simulator.run(traj))
        pose = np.array([r.pose for r in results]).reshape(-1, 3)
        valid = np.array([r.valid for r in results], dtype=bool)
        theta = fitness.orientation_error(pose[:, 0], pose[:, 1], pose[:, 2], self.min_distance)
        score = fitness.orientation_fitness(pose[:, 0], pose[:, 1], pose[:, 2], self.orientation,
                                            self.min_distance)
        return Evaluation(
            fitness=np.where(valid, score, self.fitness_low),
            descriptors=pose[:, :2],
            valid=valid,
            extras={
                "yaw": pose[:, 2],
                "orientation_error": theta,
                "max_tilt": np.array([r.max_tilt for r in results]),
                "flipped": np.array([r.flipped for r in results], dtype=bool),
                "launched": np.array([r.launched for r in results], dtype=bool),
            },
        )


class PrimitiveTask(Task):
    """Layer 1 for one leg of ``spec``: genome (a1, a2, phi) in [-1, 1]^3 -> descriptor
    (p_s, p_e, h) in [0, 1]^3; kinematic (no physics), vectorised, fitness 0 (see primitives.py).

    Parameters:
        leg: the leg whose repertoire the run builds, in the leg order of robot.py; all legs share
            the kinematics, so it names the run rather than changing the walks (leg index, 0 to
            the robot's legs - 1: 0..5 for the hexapod, 0..3 for the quadruped)
    """

    spec: ClassVar[LeggedSpec] = PEXOD
    deterministic: ClassVar[bool] = True  # kinematic: a function of the genome, seeds ignored

    def __init__(self, *, leg: int = 0) -> None:
        if not 0 <= leg < self.spec.n_legs:
            raise ValueError(f"leg must be in 0..{self.spec.n_legs - 1}, got {leg}")
        self.leg = leg
        self.genome_dim = 3
        self.genome_low = primitives.GENOME_LOW.copy()
        self.genome_high = primitives.GENOME_HIGH.copy()
        self.descriptor_dim = 3
        self.descriptor_names = ("start position p_s", "end position p_e", "height h")
        self.descriptor_low = np.zeros(3)
        self.descriptor_high = np.ones(3)
        self.fitness_name, self.fitness_low = "none: always 0 (novelty search)", 0.0

    def evaluate(self, genomes: np.ndarray, seeds: np.ndarray | None = None) -> Evaluation:
        g = np.asarray(genomes, dtype=float).reshape(-1, 3)
        return Evaluation(fitness=np.zeros(len(g)), descriptors=primitives.descriptors(g),
                          valid=primitives.is_valid(g))


class HexapodPrimitiveTask(PrimitiveTask):
    """Layer 1 for one hexapod leg: genome (a1, a2, phi) in [-1, 1]^3 -> descriptor (p_s, p_e, h) in
    [0, 1]^3.

    Kinematic (no physics), vectorised; fitness 0 (novelty search has no quality). Genotypes with
    p_e outside [0, 1] are invalid (see primitives.py). All legs share the same kinematics; ``leg``
    (0..5, order in robot.py) names the repertoire being built.
    """


class WalkTask(_PhysicsTask):
    """Layer 2 of ``spec`` (L legs): genome (2 L,) in [0, 1] (p_s of each leg, then p_e), the legs
    in ``swing_first`` starting with their swing -> final (x, y) m, fitness -|theta| (fitness.py).

    Parameters:
        repertoires: the layer-1 leg repertoires, one per leg in the leg order of robot.py: run
            folders of a primitive task (or .npz files with arrays genome and descriptor), read
            and checked when the task is built (one entry per leg; null: the exact inverse map,
            an ideal repertoire)
        timestep: the physics step (s, > 0, at most pybullet 1/40 or MuJoCo 1/80, and dividing
            0.5 s, the half cycle)
        swing_height: the swing-height parameter x: the swing's primitive is looked up at height
            1 - x (layer-1 height units, 0 to 0.4; 0 the highest swing)
        coupling: the stance's height: ``swing_only`` (0 whatever x) or ``thesis`` (x, as the
            thesis pairs them) (gait.py)
        cycles: 1 Hz gait cycles a controller walks (cycles, >= 1)
    """

    swing_first: ClassVar[Sequence[int]] = gait.TRIPOD_SWING_FIRST

    def __init__(
        self,
        *,
        repertoires: Optional[list[str]] = None,
        timestep: float = DEFAULT_TIMESTEP,
        swing_height: float = 0.0,
        coupling: Literal["swing_only", "thesis"] = "swing_only",
        cycles: int = 5,
        self_collision: bool = False,
        servo_tau: float = 0.03,
        min_distance: float = fitness.MIN_DISTANCE,
        engine: Engine = "pybullet",
        orientation: Orientation = "direction",
    ) -> None:
        super().__init__(timestep, self_collision, servo_tau, min_distance, engine, orientation)
        n_legs = self.spec.n_legs
        gait.primitive_queries(np.zeros((1, 2 * n_legs)), swing_height, coupling)  # validates both
        if repertoires is not None and len(repertoires) != n_legs:
            raise ValueError(f"repertoires must list {n_legs} legs, got {len(repertoires)}")
        primitives.steps_per(0.5, timestep)
        # read (and checked) here, before any worker starts: a run of the wrong kind is refused;
        # folders a pipeline has not made yet (validation only) are placeholders
        self.repertoires = None if repertoires is None or any(map(is_placeholder, repertoires)) else [
            load_leg_repertoire(s, f"repertoires[{leg}]") for leg, s in enumerate(repertoires)]
        self.swing_height = swing_height
        self.coupling = coupling
        if cycles < 1:
            raise ValueError(f"cycles must be >= 1 (gait cycles a controller walks), got {cycles}")
        self.cycles = cycles
        self.genome_dim = 2 * n_legs
        self.genome_low = np.zeros(2 * n_legs)
        self.genome_high = np.ones(2 * n_legs)

    def trajectories(self, genomes: np.ndarray) -> np.ndarray:
        return gait.walk_trajectories(genomes, self.timestep, repertoires=self.repertoires,
                                      swing_height=self.swing_height, coupling=self.coupling,
                                      cycles=self.cycles, swing_first=self.swing_first)


class HexapodWalkTask(WalkTask):
    """Layer 2: genome (12,) in [0, 1] (p_s of legs 0..5, then p_e) -> descriptor final (x, y) m in
    the start frame, fitness -|theta| (fitness.py); extras yaw, orientation_error, max_tilt, flipped,
    launched. Tripod gait: legs 0, 2, 4 swing first.

    repertoires: 6 leg repertoires (run folders or .npz paths; in Python also dicts of arrays or
    gait.Repertoire), leg order of robot.py; None uses the exact inverse map (an ideal repertoire).
    swing_height, coupling: the swing-height parameter x in [0, 0.4] and its coupling (gait.py).
    engine: the physics engine, "pybullet" or "mujoco" (engines/).
    orientation: how the arrival-orientation error is read (fitness.py; "direction" by default).
    """


class SingleLayerTask(_PhysicsTask):
    """Baseline of ``spec`` (L legs): genome (3 L,) in [-1, 1] ([a1, a2, phi] per leg, baseline.py)
    -> the walks' descriptor and fitness; full 1 Hz cycles for ``duration`` s, the commanded yaw
    clipped to +-``yaw_limit`` rad (default pi/8, layer 1's range; 3 pi/8 or more: unclipped).

    Parameters:
        timestep: the physics step (s, > 0, at most pybullet 1/40 or MuJoCo 1/80, and dividing
            duration)
        duration: how long a walk lasts (s, a multiple of timestep, at least one step)
        yaw_limit: the commanded leg yaw is clipped to +-yaw_limit (rad, > 0; 3 pi/8 or more: the
            range a1 and phi reach, unclipped)
    """

    hashed_when_set: ClassVar[tuple[str, ...]] = ("engine", "orientation", "yaw_limit")

    def __init__(
        self,
        *,
        timestep: float = DEFAULT_TIMESTEP,
        duration: float = 5.0,
        self_collision: bool = False,
        servo_tau: float = 0.03,
        min_distance: float = fitness.MIN_DISTANCE,
        engine: Engine = "pybullet",
        orientation: Orientation = "direction",
        yaw_limit: float = primitives.YAW_SCALE,
    ) -> None:
        super().__init__(timestep, self_collision, servo_tau, min_distance, engine, orientation)
        primitives.steps_per(duration, timestep)
        if not yaw_limit > 0:
            raise ValueError(f"yaw_limit must be > 0 rad, got {yaw_limit}")
        self.yaw_limit = float(yaw_limit)
        self.duration = duration
        self.genome_dim = self.spec.n_joints
        self.genome_low = -np.ones(self.genome_dim)
        self.genome_high = np.ones(self.genome_dim)

    def trajectories(self, genomes: np.ndarray) -> np.ndarray:
        return baseline.baseline_trajectories(genomes, self.timestep, self.duration, self.yaw_limit)


class HexapodSingleLayerTask(SingleLayerTask):
    """Baseline: genome (18,) in [-1, 1] ([a1, a2, phi] per leg, baseline.py) -> the same descriptor,
    fitness and extras as hexapod_walk; full 1 Hz cycles for ``duration`` s, yaw bounded to
    +-yaw_limit (pi/8 by default; 3 pi/8, the range a1 and phi reach, leaves it unclipped).
    engine: the physics engine, "pybullet" or "mujoco" (engines/). orientation: how the
    arrival-orientation error is read (fitness.py; "direction" by default)."""


__getattr__ = renamed(__name__, {"load_repertoire": "load_leg_repertoire"})  # its name until the planning plugin's repertoires took it
