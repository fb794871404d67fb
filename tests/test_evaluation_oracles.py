"""Evaluation, the batch result every task returns (qdframe/task.py), against its documented
shapes and types: fitness (n,) float, descriptors (n, d) float (an empty batch keeps its width),
valid (n,) bool read as truth values, and a batch made of one chunk or several."""

import numpy as np
import pytest

from qdframe.task import Evaluation


def test_fitness_is_a_flat_float_array_whatever_it_is_given_as():
    ev = Evaluation(fitness=[[1], [2], [3]], descriptors=[[0, 0], [1, 1], [2, 2]])
    assert ev.fitness.dtype == np.float64 and ev.fitness.shape == (3,)
    assert ev.fitness.tolist() == [1.0, 2.0, 3.0]
    halves = Evaluation(fitness=np.array([1, 2], dtype=np.int64), descriptors=[[0], [1]])
    halves.fitness /= 2  # float: an int array would refuse the in-place true division
    assert halves.fitness.tolist() == [0.5, 1.0]


def test_an_empty_batch_keeps_its_descriptor_width():
    ev = Evaluation(fitness=[], descriptors=np.zeros((0, 3)))
    assert ev.descriptors.shape == (0, 3) and len(ev) == 0
    with pytest.raises(ValueError):  # an empty batch of descriptors that are not (0, d)
        Evaluation(fitness=[], descriptors=np.zeros((0, 2, 2)))
    full = Evaluation(fitness=[1.0, 2.0], descriptors=np.arange(8.0).reshape(2, 2, 2))
    assert full.descriptors.shape == (2, 4)  # one row per individual


def test_valid_is_a_bool_mask_of_one_value_per_individual():
    assert Evaluation(fitness=[1.0, 2.0], descriptors=[[0], [1]]).valid.tolist() == [True, True]
    assert Evaluation(fitness=[1.0, 2.0], descriptors=[[0], [1]]).valid.dtype == np.bool_
    ev = Evaluation(fitness=[1.0, 2.0, 3.0], descriptors=[[0], [1], [2]], valid=[0, 2, 1])
    assert ev.valid.dtype == np.bool_ and ev.valid.tolist() == [False, True, True]
    assert ev.fitness[ev.valid].tolist() == [2.0, 3.0]  # a mask, not the positions 0, 2 and 1
    column = Evaluation(fitness=[1.0, 2.0], descriptors=[[0], [1]], valid=[[True], [False]])
    assert column.valid.shape == (2,)
    with pytest.raises(ValueError):
        Evaluation(fitness=[1.0, 2.0], descriptors=[[0], [1]], valid=[True, False, True])


def test_concatenate_joins_one_chunk_or_several_in_order():
    a = Evaluation(fitness=[1.0], descriptors=[[0.1]], extras={"e": np.array([[1, 2]])})
    b = Evaluation(fitness=[2.0, 3.0], descriptors=[[0.2], [0.3]], valid=[False, True],
                   extras={"e": np.array([[3, 4], [5, 6]])})
    one = Evaluation.concatenate([a])
    assert one.fitness.tolist() == [1.0] and one.extras["e"].tolist() == [[1, 2]]
    both = Evaluation.concatenate([a, b])
    assert both.fitness.tolist() == [1.0, 2.0, 3.0] and both.valid.tolist() == [True, False, True]
    assert both.descriptors.tolist() == [[0.1], [0.2], [0.3]]
    assert both.extras["e"].tolist() == [[1, 2], [3, 4], [5, 6]]
