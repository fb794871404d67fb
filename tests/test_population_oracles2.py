"""Population's k >= 1: 1 accepted, 0 refused with the exact message (written here)."""

import pytest

from qdframe.containers import Population


def test_k_of_one_is_accepted_and_zero_refused():
    assert Population(size=4, k=1, genome_dim=2, descriptor_dim=2).k == 1
    with pytest.raises(ValueError) as e:
        Population(size=4, k=0, genome_dim=2, descriptor_dim=2)
    assert str(e.value) == "population: k must be >= 1, got 0"
