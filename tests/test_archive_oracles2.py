"""Archive's adapt_high >= 0 and adapt_stall >= 1: the bounds accepted, each value below refused by
name with its bound and value (messages written here)."""

import pytest

from qdframe.containers import Archive


def make(**kw):
    return Archive(threshold=0.1, k=3, genome_dim=2, coverage_shape=[4, 4], coverage_bounds=[(0.0, 1.0), (0.0, 1.0)], **kw)


def test_the_bounds_are_accepted():
    a = make(adapt_high=0, adapt_stall=1)
    assert (a.adapt_high, a.adapt_stall) == (0, 1)


@pytest.mark.parametrize("kw, message", [
    ({"adapt_high": -1}, "archive: adapt_high must be >= 0, got -1"),
    ({"adapt_stall": 0}, "archive: adapt_stall must be >= 1, got 0"),
    ({"adapt_high": -2, "adapt_stall": 0}, "archive: adapt_high must be >= 0, got -2"),
    ({"adapt_high": 0, "adapt_stall": 0}, "archive: adapt_stall must be >= 1, got 0"),
])
def test_a_value_below_is_refused_by_name(kw, message):
    with pytest.raises(ValueError) as e:
        make(**kw)
    assert str(e.value) == message
