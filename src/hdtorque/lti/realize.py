"""Continuous designs -> well-conditioned state space -> discrete realizations.

P_n's coefficients reach 4.8e10 and Q_im has a four-fold pole, so polynomial
forms lose many digits. Designs are therefore carried as zeros, poles and gain
and realized as a cascade of first/second-order sections (scipy's
``zpk2sos(analog=True)``), each section balanced, the cascade balanced again.
Discretization of that state space is scipy's ``cont2discrete`` (its formulas,
:mod:`.transforms`), the same call python-control's ``sample_system`` makes, so
the two agree to rounding. python-control is imported only when a
python-control system is asked for (:func:`continuous_ss`, ``to_control``) or
given: a simulation's design never imports it (2-3 s of every command's start).
"""

from __future__ import annotations

import dataclasses
import math
import sys as _sys
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

from .._validate import positive
from ..errors import DesignError, ParameterError
from .transforms import bilinear, section_ss, zoh

if TYPE_CHECKING:
    import control

__all__ = [
    "Zpk",
    "METHODS",
    "ContinuousLTI",
    "DiscreteLTI",
    "is_state_space",
    "as_zpk",
    "zpk_product",
    "zpk_inverse",
    "continuous_ss",
    "discretize",
]

METHODS = ("zoh", "tustin", "matched")

Zpk = tuple  # (zeros, poles, gain): ndarray[complex], ndarray[complex], float
SystemLike = "control.TransferFunction | control.StateSpace | ContinuousLTI | tuple"


def _control_class(sys, *names: str) -> bool:
    """Whether ``sys`` is one of python-control's ``names`` classes, without importing it
    (a python-control object exists only once python-control is imported)."""
    control = _sys.modules.get("control")
    return control is not None and isinstance(sys, tuple(getattr(control, n) for n in names))


def is_state_space(sys) -> bool:
    """Whether ``sys`` is a continuous state space (a ContinuousLTI or python-control's)."""
    return isinstance(sys, ContinuousLTI) or _control_class(sys, "StateSpace")


@dataclasses.dataclass(frozen=True, eq=False)
class ContinuousLTI:
    """A continuous SISO state space ``x' = A x + B u``, ``y = C x + D u`` (frozen numbers).

    The continuous sibling of :class:`DiscreteLTI`: what hdtorque's own
    linearizations return internally, accepted wherever a python-control
    system is (:func:`as_zpk`, :func:`continuous_ss`, :func:`discretize`).

    Attributes
    ----------
    A, B, C, D : ndarray
        Shapes (n, n), (n, 1), (1, n), (1, 1), as python-control keeps them.
    name : str
        Label.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    name: str = "sys"

    def __post_init__(self):
        a = np.atleast_2d(np.asarray(self.A, float))
        n = a.shape[0]
        for f, shape in (("A", (n, n)), ("B", (n, 1)), ("C", (1, n)), ("D", (1, 1))):
            arr = np.array(getattr(self, f), float).reshape(shape)
            arr.setflags(write=False)
            object.__setattr__(self, f, arr)

    @property
    def nstates(self) -> int:
        """Number of states."""
        return self.A.shape[0]

    def dcgain(self) -> float:
        """Gain at s = 0, D - C A^-1 B."""
        if self.nstates == 0:
            return float(self.D[0, 0])
        return float(self.D[0, 0] - (self.C @ np.linalg.solve(self.A, self.B))[0, 0])

    def poles(self) -> np.ndarray:
        """Eigenvalues of A, rad/s (as python-control's ``poles``)."""
        return np.linalg.eigvals(self.A) if self.nstates else np.zeros(0, complex)

    def to_control(self) -> control.StateSpace:
        """The same system as a python-control ``StateSpace`` (input u, output y)."""
        import control

        return control.ss(self.A, self.B, self.C, self.D, name=self.name, inputs="u",
                          outputs="y")


def as_zpk(sys: SystemLike, *, name: str = "sys") -> Zpk:
    """Zeros, poles and gain of a continuous SISO system given in any form.

    Parameters
    ----------
    sys : control.TransferFunction, control.StateSpace, ContinuousLTI or (zeros, poles, gain)
        A continuous-time, proper SISO system.
    name : str
        Used in error messages.

    Raises
    ------
    DesignError
        If the system is not SISO, not continuous, improper or has
        non-finite coefficients.
    """
    if isinstance(sys, tuple) and len(sys) == 3:
        z, p, k = (np.atleast_1d(np.asarray(sys[0], complex)),
                   np.atleast_1d(np.asarray(sys[1], complex)), sys[2])
        k = float(np.real(k))
    elif isinstance(sys, ContinuousLTI):
        _check_finite(name, np.concatenate([np.ravel(sys.A), np.ravel(sys.B),
                                            np.ravel(sys.C), np.ravel(sys.D)]))
        z, p, k = _ss_zpk(sys.A, sys.B, sys.C, sys.D)
    elif _control_class(sys, "StateSpace", "TransferFunction"):
        if not sys.issiso():
            raise DesignError(f"{name} must be SISO, got {sys.ninputs} inputs, "
                              f"{sys.noutputs} outputs")
        if not sys.isctime(strict=True):
            raise DesignError(f"{name} must be a continuous-time system (dt=0), got dt={sys.dt}")
        if _control_class(sys, "TransferFunction"):
            num = np.trim_zeros(np.asarray(sys.num[0][0], float), "f")
            den = np.trim_zeros(np.asarray(sys.den[0][0], float), "f")
            _check_finite(name, np.concatenate([num, den]))
            if den.size == 0:
                raise DesignError(f"{name} has a zero denominator")
            if num.size > den.size:
                raise DesignError(
                    f"{name} must be proper (numerator degree <= denominator degree), "
                    f"got degrees {num.size - 1} > {den.size - 1}")
            z = np.roots(num) if num.size else np.zeros(0)
            p = np.roots(den)
            k = float(num[0] / den[0]) if num.size else 0.0
        else:
            _check_finite(name, np.concatenate([np.ravel(sys.A), np.ravel(sys.B),
                                                np.ravel(sys.C), np.ravel(sys.D)]))
            z, p, k = _ss_zpk(sys.A, sys.B, sys.C, sys.D)
    else:
        raise DesignError(f"{name} must be a python-control system, a ContinuousLTI or a "
                          f"(zeros, poles, gain) tuple, got {type(sys).__name__}")
    _check_finite(name, np.concatenate([np.atleast_1d(z), np.atleast_1d(p), [k]]))
    if len(z) > len(p):
        raise DesignError(f"{name} must be proper: {len(z)} zeros > {len(p)} poles")
    return np.asarray(z, complex), np.asarray(p, complex), k


def zpk_product(*factors: Zpk) -> Zpk:
    """Product of systems in zeros-poles-gain form (no polynomial multiplication)."""
    z = np.concatenate([np.asarray(f[0], complex) for f in factors])
    p = np.concatenate([np.asarray(f[1], complex) for f in factors])
    k = float(np.prod([f[2] for f in factors]))
    return z, p, k


def zpk_inverse(sys: Zpk) -> Zpk:
    """Inverse 1/G of a system in zeros-poles-gain form (may be improper)."""
    z, p, k = sys
    if k == 0:
        raise DesignError("cannot invert a system whose gain is zero")
    return np.asarray(p, complex), np.asarray(z, complex), 1.0 / k


def continuous_ss(sys: SystemLike, *, name: str = "sys") -> control.StateSpace:
    """A well-conditioned continuous state-space realization of ``sys``.

    Parameters
    ----------
    sys : control.TransferFunction, control.StateSpace, ContinuousLTI or (zeros, poles, gain)
        Proper, continuous SISO system.
    name : str
        Name of the returned system and of the errors.

    Returns
    -------
    control.StateSpace
        A cascade of balanced first/second-order sections, balanced once more
        as a whole.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.lti.realize import continuous_ss
    >>> sys = continuous_ss(paper.nominal_plant())
    >>> bool(abs(sys.dcgain() - 4.8371e10 / 4.8480e10) < 1e-13)
    True
    """
    import control

    return control.ss(*_continuous_abcd(sys, name), name=name)


def _continuous_abcd(sys, name: str):
    """(A, B, C, D) arrays of :func:`continuous_ss` (no python-control object made)."""
    if is_state_space(sys):
        if not isinstance(sys, ContinuousLTI) and (not sys.issiso()
                                                   or not sys.isctime(strict=True)):
            as_zpk(sys, name=name)  # raises the right message
        return _balance(sys.A, sys.B, sys.C, sys.D)
    z, p, k = as_zpk(sys, name=name)
    a, b, c, d = _cascade_from_zpk(z, p, k, analog=True)
    return a, np.reshape(b, (-1, 1)), np.reshape(c, (1, -1)), np.atleast_2d(d)


@dataclasses.dataclass(frozen=True, eq=False)
class DiscreteLTI:
    """A discrete SISO realization ``x[k+1] = A x[k] + B u[k]``, ``y[k] = C x[k] + D u[k]``.

    Frozen numbers only: the runtime kernels, the analysis and code export all
    read these arrays.

    Attributes
    ----------
    A, B, C, D : ndarray
        Shapes (n, n), (n,), (n,), scalar D as a 0-d array.
    dt : float
        Sample period, s.
    method : str
        Discretization method used (``"zoh"``, ``"tustin"``, ``"matched"``).
    name : str
        Label of the design.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: float
    dt: float
    method: str
    name: str = "sys"

    def __post_init__(self):
        for f in ("A", "B", "C"):
            arr = np.ascontiguousarray(np.asarray(getattr(self, f), float))
            arr.setflags(write=False)
            object.__setattr__(self, f, arr)
        object.__setattr__(self, "D", float(self.D))

    @property
    def order(self) -> int:
        """Number of states."""
        return self.A.shape[0]

    def frequency_response(self, omega) -> np.ndarray:
        """Complex response at z = exp(j omega dt).

        Parameters
        ----------
        omega : array_like
            Angular frequencies, rad/s.
        """
        omega = np.atleast_1d(np.asarray(omega, float))
        return self.frequency_response_z(np.exp(1j * omega * self.dt))

    def frequency_response_z(self, z) -> np.ndarray:
        """Complex response C (zI - A)^-1 B + D at complex points ``z``."""
        z = np.atleast_1d(np.asarray(z, complex))
        n = self.order
        if n == 0:
            return np.full(z.shape, self.D, complex)
        # batched solve: (z_i I - A) x_i = B
        mats = z[:, None, None] * np.eye(n)[None, :, :] - self.A[None, :, :]
        x = np.linalg.solve(mats, np.broadcast_to(self.B, (z.size, n))[..., None])[..., 0]
        return x @ self.C + self.D

    def dcgain(self) -> float:
        """Gain at z = 1."""
        return float(np.real(self.frequency_response([0.0])[0]))

    def poles(self) -> np.ndarray:
        """Eigenvalues of A."""
        return np.linalg.eigvals(self.A) if self.order else np.zeros(0, complex)

    def to_control(self) -> control.StateSpace:
        """The same realization as a discrete python-control system."""
        import control

        n = self.order
        return control.ss(self.A, self.B.reshape(n, 1), self.C.reshape(1, n), [[self.D]],
                          self.dt, name=self.name)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {"name": self.name, "dt": self.dt, "method": self.method,
                "A": self.A.tolist(), "B": self.B.tolist(), "C": self.C.tolist(), "D": self.D}


def discretize(sys: SystemLike, dt: float, *, method: str = "tustin",
               prewarp_hz: float | None = None, name: str | None = None) -> DiscreteLTI:
    """Discrete, well-conditioned realization of a continuous proper design.

    Parameters
    ----------
    sys : control.TransferFunction, control.StateSpace, ContinuousLTI or (zeros, poles, gain)
        Continuous, proper (or biproper) SISO design.
    dt : float
        Sample period, s (> 0).
    method : {"tustin", "zoh", "matched"}
        Zero-order hold (exact for a plant driven through a D/A converter),
        Tustin/bilinear (optionally prewarped), or matched pole-zero
        (python-control's convention: finite zeros and poles mapped by
        exp(s dt), DC gain matched).
    prewarp_hz : float, optional
        Tustin only: frequency, Hz, at which the discrete response equals the
        continuous one exactly.
    name : str, optional
        Label; defaults to the system's name.

    Returns
    -------
    DiscreteLTI

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.lti import discretize
    >>> pd = discretize(paper.nominal_plant(), paper.TS, method="zoh")
    >>> abs(pd.dcgain() - 4.8371e10 / 4.8480e10) < 1e-10
    True
    """
    dt = positive("dt", dt, "s")
    if method == "bilinear":
        method = "tustin"
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    label = name or getattr(sys, "name", None) or "sys"
    if prewarp_hz is not None:
        if method != "tustin":
            raise ParameterError(
                f"prewarp_hz applies to method 'tustin' only, got method {method!r}")
        from .._validate import below_nyquist

        below_nyquist("prewarp_hz", prewarp_hz, dt)
    if method == "matched":
        z, p, k = as_zpk(sys, name=label)
        zd, pd, kd = _matched_zpk(z, p, k, dt, label)
        a, b, c, d = _cascade_from_zpk(zd, pd, kd, analog=False)
        return DiscreteLTI(a, b, c, d, dt, method, label)
    a, b, c, d = _continuous_abcd(sys, label)
    t_eff = dt
    if prewarp_hz is not None:
        w0 = 2 * math.pi * prewarp_hz
        t_eff = 2 * math.tan(w0 * dt / 2) / w0
    if a.shape[0] == 0:
        return DiscreteLTI(np.zeros((0, 0)), np.zeros(0), np.zeros(0), float(d[0, 0]), dt,
                           method, label)
    ad, bd, cd, dd = (zoh if method == "zoh" else bilinear)(a, b, c, d, t_eff)
    return DiscreteLTI(ad, bd[:, 0], cd[0, :], dd[0, 0], dt, method, label)


def _check_finite(name: str, values) -> None:
    if not np.all(np.isfinite(values)):
        raise DesignError(f"{name} must have finite coefficients, got {np.asarray(values)!r}")


def _matched_zpk(z, p, k, dt, name):
    zd = np.exp(np.asarray(z) * dt)
    pd = np.exp(np.asarray(p) * dt)
    if np.any(np.abs(p) == 0) or np.any(np.abs(z) == 0):
        raise DesignError(f"method 'matched' matches the DC gain; {name} has a pole or zero at s=0")
    dc_c = k * np.prod(-z) / np.prod(-p)
    dc_d = np.prod(1 - zd) / np.prod(1 - pd)
    return zd, pd, float(np.real(dc_c / dc_d))


def _ss_zpk(a, b, c, d):
    a = np.atleast_2d(np.asarray(a, float))
    n = a.shape[0]
    b = np.asarray(b, float).reshape(n, 1)
    c = np.asarray(c, float).reshape(1, n)
    d = float(np.asarray(d).ravel()[0])
    poles = np.linalg.eigvals(a) if n else np.zeros(0, complex)
    pencil_a = np.block([[a, b], [c, np.array([[d]])]])
    pencil_b = np.zeros((n + 1, n + 1))
    pencil_b[:n, :n] = np.eye(n)
    ev = scipy.linalg.eigvals(pencil_a, pencil_b)
    zeros = ev[np.isfinite(ev) & (np.abs(ev) < 1e12)]
    # gain from the response at a point far from poles and zeros
    s0 = 1j * (1.0 + np.max(np.abs(np.concatenate([poles, zeros, [1.0]]))))
    h = (c @ np.linalg.solve(s0 * np.eye(n) - a, b))[0, 0] + d if n else d
    k = h * np.prod(s0 - poles) / np.prod(s0 - zeros)
    return zeros, poles, float(np.real(k))


def _cascade_from_zpk(z, p, k, *, analog: bool):
    """Series connection of balanced sections; returns (A, B, C, D) arrays.

    Sections are polynomials in positive powers of s (or z) with at most two
    poles each, so a strictly proper discrete system keeps its zeros at
    infinity (scipy's ``zpk2sos`` would put them at z = 0, a pure advance).
    The same algebra holds in s and in z; ``analog`` only documents intent.
    """
    z = np.asarray(z, complex)
    p = np.asarray(p, complex)
    if len(p) == 0:
        return np.zeros((0, 0)), np.zeros(0), np.zeros(0), float(k)
    a = np.zeros((0, 0))
    b = np.zeros((0, 1))
    c = np.zeros((1, 0))
    d = np.array([[1.0]])
    for i, (zs, ps) in enumerate(_pair_sections(z, p)):
        gain = k if i == 0 else 1.0
        num = gain * np.real(np.poly(zs)) if len(zs) else np.array([gain])
        den = np.real(np.poly(ps))
        sa, sb, sc, sd = section_ss(num, den)
        sa, sb, sc, sd = _balance(sa, sb, sc, sd)
        a, b, c, d = _series(a, b, c, d, sa, sb, sc, sd)
    a, b, c, d = _balance(a, b, c, d)
    return a, b[:, 0], c[0, :], float(d[0, 0])


def _conjugate_groups(roots):
    """Split roots into conjugate pairs and real singles."""
    roots = np.asarray(roots, complex)
    tol = 1e-9 * np.maximum(1.0, np.abs(roots))
    real = np.sort(np.real(roots[np.abs(roots.imag) <= tol]))
    upper = roots[roots.imag > tol]
    pairs = [np.array([r, np.conj(r)]) for r in upper[np.argsort(np.abs(upper))]]
    return pairs, [np.array([r + 0j]) for r in real]


def _pair_sections(z, p):
    """Group poles into sections of order <= 2, each with at most as many zeros."""
    p_pairs, p_real = _conjugate_groups(p)
    z_pairs, z_real = _conjugate_groups(z)
    if len(z_pairs) * 2 + len(z_real) != len(z) or len(p_pairs) * 2 + len(p_real) != len(p):
        raise DesignError("zeros and poles must come in complex-conjugate pairs")
    sections = list(p_pairs)
    sections += [np.concatenate(p_real[i:i + 2]) for i in range(0, len(p_real), 2)]
    zeros_of = [np.zeros(0, complex) for _ in sections]
    free = [len(s) for s in sections]
    for zp in z_pairs:
        i = next((i for i, f in enumerate(free) if f == 2), None)
        if i is None:  # only first-order sections left: split the pair over two
            raise DesignError("cannot place a complex zero pair: too few complex poles")
        zeros_of[i], free[i] = zp, 0
    for zr in z_real:
        i = next(i for i, f in enumerate(free) if f > 0)
        zeros_of[i] = np.concatenate([zeros_of[i], zr])
        free[i] -= 1
    return list(zip(zeros_of, sections, strict=True))


def _series(a1, b1, c1, d1, a2, b2, c2, d2):
    """System 1 followed by system 2."""
    n1, n2 = a1.shape[0], a2.shape[0]
    a = np.zeros((n1 + n2, n1 + n2))
    a[:n1, :n1] = a1
    a[n1:, :n1] = b2 @ c1
    a[n1:, n1:] = a2
    b = np.vstack([b1, b2 @ d1])
    c = np.hstack([d2 @ c1, c2])
    d = d2 @ d1
    return a, b, c, d


def _balance(a, b, c, d):
    """Diagonal state scaling that balances [[A, B], [C, D]] (MATLAB's ssbal)."""
    a = np.atleast_2d(np.asarray(a, float))
    n = a.shape[0]
    b = np.asarray(b, float).reshape(n, -1)
    c = np.asarray(c, float).reshape(-1, n)
    d = np.atleast_2d(np.asarray(d, float))
    if n == 0:
        return a, b, c, d
    m = np.zeros((n + 1, n + 1))
    m[:n, :n] = np.abs(a)
    m[:n, n] = np.max(np.abs(b), axis=1)
    m[n, :n] = np.max(np.abs(c), axis=0)
    _, (scale, _) = scipy.linalg.matrix_balance(m, permute=False, separate=True)
    s = scale[:n] / scale[n]
    return (a * s[None, :]) / s[:, None], b / s[:, None], c * s[None, :], d
