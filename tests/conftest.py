import numpy as np
import pytest

from qdframe.individuals import Individuals


def make_batch(descriptors, fitness=None, start_id=0, genome_dim=2, parents=None):
    d = np.asarray(descriptors, dtype=float)
    n = d.shape[0]
    f = np.zeros(n) if fitness is None else np.asarray(fitness, dtype=float)
    p = -np.ones(n, dtype=np.int64) if parents is None else np.asarray(parents, dtype=np.int64)
    return Individuals(np.arange(n * genome_dim, dtype=float).reshape(n, genome_dim), d, f,
                       np.arange(start_id, start_id + n, dtype=np.int64), p)


@pytest.fixture
def batch():
    return make_batch


import os
import sys
from pathlib import Path

SUPPORT = Path(__file__).parent / "support"
REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(SUPPORT))
# worker processes (process pool, Dask) import the test plugins too
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(SUPPORT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])

from hypothesis import HealthCheck, settings  # noqa: E402

# "ci" (the default): few examples, derandomized, so the suite's time and results are fixed;
# HYPOTHESIS_PROFILE=thorough for a longer search
settings.register_profile("ci", max_examples=40, derandomize=True, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("thorough", max_examples=2_000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
