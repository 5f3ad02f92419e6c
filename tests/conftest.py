import os

import numpy as np
import pytest

# One compile process per test worker: the suite's workers use the cores already, and on a
# fresh clone no helper puts the split's plan into the kernels' cache indexes before
# test_split_compile.py checks that plan against the entries of run_loop's own typing.
os.environ["HDTORQUE_COMPILE_JOBS"] = "1"


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)
