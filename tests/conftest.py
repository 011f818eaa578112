import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(20130509)  # the thesis's submission date


def random_unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)
