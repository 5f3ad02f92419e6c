"""The filter bank (hdtorque.lti.kernels): A by columns, every order stepped as x <- A x + B u."""

import numpy as np
import pytest

from hdtorque.lti.kernels import filter_run, make_bank, transition_matrix
from hdtorque.lti.realize import DiscreteLTI


def _random_lti(rng, n):
    return DiscreteLTI(A=rng.standard_normal((n, n)) * 0.4, B=rng.standard_normal(n),
                       C=rng.standard_normal(n), D=float(rng.standard_normal()), dt=1e-4,
                       method="zoh")


def _reference(r, u):
    """The recurrence in the kernel's order of sums, in plain Python floats."""
    n = r.order
    x = [0.0] * n
    y = []
    for uk in u:
        yk = float(r.D) * uk
        for i in range(n):
            yk += float(r.C[i]) * x[i]
        y.append(yk)
        new = []
        for i in range(n):
            acc = float(r.B[i]) * uk
            for j in range(n):
                acc += float(r.A[i, j]) * x[j]
            new.append(acc)
        x = new
    return np.array(y), np.array(x)


@pytest.mark.parametrize("orders", [(4,), (3, 4), (4, 2, 5), (1,)])
def test_every_filter_steps_bit_for_bit_as_its_recurrence(orders):
    rng = np.random.default_rng(sum(orders))
    lti = [_random_lti(rng, n) for n in orders]
    A, B, C, D, order = make_bank(lti)
    X = np.zeros_like(B)
    u = rng.standard_normal(300)
    for f, r in enumerate(lti):
        assert np.array_equal(transition_matrix(A, order, f), r.A)
        y = np.empty_like(u)
        filter_run(A, B, C, D, order, X, f, u, y, np.zeros(B.shape[1]))
        y_ref, x_ref = _reference(r, u)
        assert np.array_equal(y, y_ref)
        assert np.array_equal(X[f, :r.order], x_ref)
        assert np.all(X[f, r.order:] == 0.0)  # the padding stays zero
