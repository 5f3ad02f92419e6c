"""The simulator's buffered per-revolution metrics (record + fold) equal the sample-by-sample
definition (:func:`revolution_step`): same rows (revolution bounds exactly, numbers within a
few ulp), whatever the speed, the direction, the buffer's size and the number of orders."""

import numba as nb
import numpy as np
import pytest

from hdtorque.sim.revolutions import (
    FOLD_SPAN,
    N_ROW_FIXED,
    metrics_state,
    revolution_record,
    revolution_step,
)

DT = 1.024e-4


@nb.njit(_nrt=False)  # not cached: a cache would keep the inlined kernels of an older source
def _by_step(q, e, dt, m, rows):
    n = 0
    for k in range(q.size):
        n = revolution_step(m, rows, n, k, k * dt, q[k], e[k])
        if n < 0:
            return k
    return n


@nb.njit(_nrt=False)  # not cached: a cache would keep the inlined kernels of an older source
def _by_record(q, e, dt, m, rows):
    n = 0
    for k in range(q.size):
        n = revolution_record(m, rows, n, k, q[k], e[k], dt)
        if n < 0:
            return k
    return n


def _rows(fn, q, e, nord=6, n_buffer=256, n_rows=None):
    rows = np.zeros((n_rows if n_rows is not None else q.size, N_ROW_FIXED + nord))
    n = fn(q, e, DT, metrics_state(nord, n_buffer) if fn is _by_record else metrics_state(nord),
           rows)
    return n, rows[:max(n, 0)]


def _trajectory(kind, n=60000, seed=0):
    rng = np.random.default_rng(seed)
    k = np.arange(n)
    if kind == "slow":  # 11.4 rev/s backwards, with a speed ripple
        q = -2 * np.pi * 11.4 * DT * k + 0.02 * np.sin(2e-3 * k)
    elif kind == "fast":  # 60 rev/s forwards
        q = 2 * np.pi * 60.0 * DT * k
    elif kind == "huge-steps":  # 0.6 rad a sample: beyond the fold's span every sample
        q = 0.6 * k + 0.1 * np.sin(0.01 * k)
    elif kind == "jumps":  # slow, with a jump of 4 rad every 700 samples (beyond the series)
        q = -2 * np.pi * 5.0 * DT * k - 4.0 * (k // 700)
    elif kind == "reversals":  # a pendulum swinging over revolution boundaries
        q = 3.0 + 9.0 * np.sin(2 * np.pi * 0.4 * DT * k) + 2 * np.pi * 2.0 * DT * k
    else:
        raise ValueError(kind)
    e = 0.4 * np.sin(2 * q + 0.3) + 0.1 * np.cos(5 * q) + 0.02 * rng.standard_normal(n)
    return q, e


@pytest.mark.parametrize("kind", ["slow", "fast", "huge-steps", "jumps", "reversals"])
@pytest.mark.parametrize("nord, n_buffer", [(6, 256), (6, 5), (3, 256), (6, 1)])
def test_fold_equals_the_sample_by_sample_metrics(kind, nord, n_buffer):
    q, e = _trajectory(kind)
    n_a, a = _rows(_by_step, q, e, nord)
    n_b, b = _rows(_by_record, q, e, nord, n_buffer)
    assert n_a == n_b > 3
    assert np.array_equal(a[:, :2], b[:, :2])  # the same revolutions, sample for sample
    scale = np.max(np.abs(a[:, 2:]), axis=0)
    assert np.all(np.abs(a[:, 2:] - b[:, 2:]) <= 1e-11 * scale)


def test_a_full_rows_buffer_stops_at_the_same_sample():
    q, e = _trajectory("slow")
    k_a, _ = _rows(_by_step, q, e, n_rows=2)
    k_b, _ = _rows(_by_record, q, e, n_rows=2)
    assert k_a == k_b  # the sample completing the third revolution
    assert k_a > 0


def test_a_nan_angle_writes_no_row_and_the_run_goes_on():
    q, e = _trajectory("slow")
    q = q.copy()
    q[20000] = np.nan
    n_a, a = _rows(_by_step, q, e)
    n_b, b = _rows(_by_record, q, e)
    assert n_a == n_b
    assert np.array_equal(a[:, :2], b[:, :2])
    assert np.allclose(a[:, 2:], b[:, 2:], rtol=1e-11, equal_nan=True)


def test_the_span_keeps_the_rotation_within_its_series():
    # the series of sin and cos hold to |d| <= 0.75 rad: the span and one sample of 0.25 rad
    assert FOLD_SPAN + 0.25 <= 0.75
