"""The hexapod tasks' refusals, word for word: each bad parameter or repertoire gets one message
that names the parameter, its range and the value given (written out here, not read from the
code), and a leg index is checked against the leg count of the task's robot (6 legs: 0..5)."""

import re

import numpy as np
import pytest

from qdframe_hexapod.baseline import baseline_trajectories
from qdframe_hexapod.tasks import (HexapodPrimitiveTask, HexapodSingleLayerTask, HexapodWalkTask,
                                   load_leg_repertoire)


def refused(call, message: str) -> None:
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == message


@pytest.mark.parametrize("leg", [-1, 6, 7])
def test_a_leg_outside_the_hexapods_six_is_refused_naming_0_to_5(leg):
    refused(lambda: HexapodPrimitiveTask(leg=leg), f"leg must be in 0..5, got {leg}")


@pytest.mark.parametrize("leg", range(6))
def test_every_one_of_the_six_legs_is_accepted(leg):
    assert HexapodPrimitiveTask(leg=leg).leg == leg


def test_the_walks_parameters_are_refused_by_name():
    refused(lambda: HexapodWalkTask(orientation="sideways"),
            "orientation must be one of direction, unwrapped, axis, got 'sideways'")
    refused(lambda: HexapodSingleLayerTask(orientation="up"),
            "orientation must be one of direction, unwrapped, axis, got 'up'")
    refused(lambda: HexapodWalkTask(repertoires=["a", "b"]), "repertoires must list 6 legs, got 2")
    refused(lambda: HexapodWalkTask(cycles=0), "cycles must be >= 1 (gait cycles a controller walks), got 0")
    refused(lambda: HexapodSingleLayerTask(yaw_limit=0.0), "yaw_limit must be > 0 rad, got 0.0")
    refused(lambda: baseline_trajectories(np.zeros((1, 17)), 0.01),
            "a single-layer genome has 3 genes per leg, got 17")


def test_a_repertoire_that_is_not_one_is_refused_naming_where_and_what(tmp_path):
    missing = tmp_path / "nowhere.npz"
    refused(lambda: load_leg_repertoire(str(missing), "repertoires[2]"), f"repertoires[2]: {missing} does not exist")
    junk = tmp_path / "junk.npz"
    junk.write_text("not an archive")
    with pytest.raises(ValueError) as e:
        load_leg_repertoire(str(junk), "repertoires[0]")
    assert re.fullmatch(rf"repertoires\[0\]: {re.escape(str(junk))} is not a run folder or an \.npz file \(.+\)",
                        str(e.value)), str(e.value)
    layer2 = {"genome": np.zeros((4, 12)), "descriptor": np.zeros((4, 2))}
    refused(lambda: load_leg_repertoire(layer2, "repertoires[1]"),
            "repertoires[1]: the given arrays is not a layer-1 leg repertoire: its genomes have 12 values and its "
            "descriptors 2 (a leg repertoire, a run of a primitive task, has 3 and 3)")
    flat = {"genome": np.zeros(3), "descriptor": np.zeros((1, 3))}
    refused(lambda: load_leg_repertoire(flat),
            "repertoire: the given arrays is not a layer-1 leg repertoire: its genomes have ? values and its "
            "descriptors 3 (a leg repertoire, a run of a primitive task, has 3 and 3)")
    refused(lambda: load_leg_repertoire({"descriptor": np.zeros((2, 3))}),
            "repertoire: the given arrays is not a layer-1 leg repertoire: its genomes have 0 values and its "
            "descriptors 3 (a leg repertoire, a run of a primitive task, has 3 and 3)")
    empty = tmp_path / "empty.npz"
    np.savez(empty, genome=np.zeros((0, 3)), descriptor=np.zeros((0, 3)))
    refused(lambda: load_leg_repertoire(str(empty), "repertoires[5]"), f"repertoires[5]: {empty} has no primitives")
