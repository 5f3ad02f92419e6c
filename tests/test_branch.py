"""Branch-probability hints (hdtorque._branch): the value unchanged, LLVM's weights set."""

import math

import numba as nb
import pytest

from hdtorque._branch import likely, unlikely


@nb.njit(cache=False)
def _hinted(x):
    if unlikely(x > 1.0):
        return math.sin(x)
    if likely(-0.5 < x and x < 0.5):
        return 1.0
    return 2.0


def test_the_value_is_the_condition():
    assert _hinted(2.0) == math.sin(2.0)
    assert _hinted(0.1) == 1.0
    assert _hinted(0.7) == 2.0
    assert nb.njit(cache=False)(lambda c: (likely(c), unlikely(c)))(True) == (True, True)
    assert nb.njit(cache=False)(lambda c: (likely(c), unlikely(c)))(False) == (False, False)


def test_llvm_gets_the_weights():
    llvm = _hinted.inspect_llvm(_hinted.signatures[0])
    weights = [line for line in llvm.splitlines() if '"branch_weights"' in line]
    assert weights, "no branch weights in the optimized module"
    assert "llvm.expect" not in "".join(l for l in llvm.splitlines() if "call" in l)


def test_a_number_is_refused():
    with pytest.raises(nb.core.errors.TypingError):
        nb.njit(cache=False)(lambda x: unlikely(x))(1.0)
