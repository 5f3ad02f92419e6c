import os

import numpy as np
import pytest

# One compile process per test worker: the suite's workers use the cores already, and the
# index of each kernel's cache then holds only what run_loop's own typing compiled
# (test_split_compile.py checks the split's plan against it).
os.environ["HDTORQUE_COMPILE_JOBS"] = "1"


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)
