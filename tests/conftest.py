import inspect

import numpy as np
import pytest
from hypothesis import settings

# Property tests draw the same examples on every run (the book's rule: seeded randomness everywhere), so a
# failure is reproducible and CI does not pass or fail by the draw.
settings.register_profile("seeded", derandomize=True)
settings.load_profile("seeded")


@pytest.fixture
def rng():
    return np.random.default_rng(20130509)  # the thesis's submission date


def random_unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def public_functions(module):
    """Names of the public functions a module defines itself (not those it imports), sorted."""
    return sorted(name for name, obj in vars(module).items()
                  if inspect.isfunction(obj) and obj.__module__ == module.__name__ and not name.startswith("_"))


@pytest.fixture
def close_figures():
    """Close every matplotlib figure after the test (figure modules use it as ``autouse`` via usefixtures)."""
    yield
    import matplotlib.pyplot as plt  # only the figure tests need matplotlib

    plt.close("all")
