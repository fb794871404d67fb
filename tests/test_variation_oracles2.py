"""IsoLine's sigma checks name the parameter and its value (messages written here)."""

import math

import pytest

from qdframe.operators.variation import IsoLine


@pytest.mark.parametrize("kwargs, message", [
    ({"iso_sigma": -0.5}, "iso_line: iso_sigma must be >= 0, got -0.5"),
    ({"line_sigma": -1.0}, "iso_line: line_sigma must be >= 0, got -1.0"),
    ({"line_sigma": math.nan}, "iso_line: line_sigma must be >= 0, got nan"),
])
def test_a_negative_or_nan_sigma_is_refused_by_name(kwargs, message):
    with pytest.raises(ValueError) as e:
        IsoLine(**kwargs)
    assert str(e.value) == message


def test_zero_sigmas_are_accepted():
    op = IsoLine(iso_sigma=0, line_sigma=0)
    assert (op.iso_sigma, op.line_sigma) == (0.0, 0.0)
