"""Weighted rational fit of a continuous transfer function to frequency-response data.

The model is ``G(s) = N(s)/D(s)`` with ``deg N = num_order`` and a monic
``D`` of degree ``order`` (the form of eq. (1) of the paper). It is fitted
by Sanathanan-Koerner iterations, polished by a Levenberg-Marquardt step on
the weighted output error, with unstable poles reflected into the left half
plane and the numerator re-fitted to the final poles.

Conditioning: P_n's coefficients span 1 to 4.8e10, so every polynomial is
written in the scaled variable ``x = s / omega_ref`` (``omega_ref`` the
geometric mean of the data's band) and the least-squares columns are
normalized; coefficients in s are formed only at the end.
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import scipy.optimize

from ..errors import DataError, ParameterError
from .frf import FrfData

__all__ = ["WEIGHTINGS", "RationalFit", "check_orders", "fit_rational"]

#: Named weightings of :func:`fit_rational`.
WEIGHTINGS = ("auto", "noise", "relative", "uniform")


@dataclasses.dataclass(frozen=True, eq=False)
class RationalFit:
    """A rational model fitted to frequency-response data, and how well it fits.

    Attributes
    ----------
    num, den : ndarray
        Numerator and monic denominator, descending powers of s (rad/s).
    poles, zeros : ndarray of complex
        Roots of ``den`` and ``num``, rad/s.
    dc_gain : float
        ``G(0)`` (``inf`` for a pole at s = 0).
    freq_hz : ndarray
        Frequencies of the data fitted, Hz.
    response : ndarray of complex
        The data.
    fitted : ndarray of complex
        ``G(j 2 pi freq_hz)``.
    error : ndarray
        Relative error per frequency, ``|G(jw) - H| / |H|``.
    max_error, rms_error : float
        Maximum and root-mean-square of ``error``. On noisy data these hold
        the data's own noise (large where the signal-to-noise ratio is low).
    weighted_rms : float
        ``sqrt(mean |w (G - H)|^2)``. With ``"noise"`` weighting it is about 1
        when the model explains the data to within their noise (a little more
        when the std comes from few periods), and much larger when the order
        is too low.
    order, num_order : int
        Number of poles and numerator degree.
    weighting : str
        ``"noise"`` (1/std of the data), ``"relative"`` (1/|H|),
        ``"uniform"`` or ``"given"``.
    omega_ref : float
        Frequency scaling used, rad/s.
    iterations : int
        Sanathanan-Koerner iterations run.
    reflected : int
        Unstable poles reflected into the left half plane.
    """

    num: np.ndarray
    den: np.ndarray
    poles: np.ndarray
    zeros: np.ndarray
    dc_gain: float
    freq_hz: np.ndarray
    response: np.ndarray
    fitted: np.ndarray
    error: np.ndarray
    max_error: float
    rms_error: float
    weighted_rms: float
    order: int
    num_order: int
    weighting: str
    omega_ref: float
    iterations: int
    reflected: int

    @property
    def sys(self) -> control.TransferFunction:
        """The fitted model as a continuous python-control transfer function."""
        return control.tf(self.num.tolist(), self.den.tolist(), name="P_fit", inputs="u",
                          outputs="y")

    @property
    def natural_freq_hz(self) -> np.ndarray:
        """Natural frequency of each pole, Hz."""
        return np.abs(self.poles) / (2 * np.pi)

    @property
    def damping(self) -> np.ndarray:
        """Damping ratio of each pole (1 for a real pole)."""
        mag = np.abs(self.poles)
        return np.where(mag > 0, -self.poles.real / np.where(mag > 0, mag, 1.0), -1.0)

    def to_dict(self) -> dict:
        """Plain-JSON form: poles and zeros as [re, im] pairs in rad/s."""
        return {
            "num": self.num.tolist(), "den": self.den.tolist(),
            "poles": [[float(p.real), float(p.imag)] for p in self.poles],
            "zeros": [[float(z.real), float(z.imag)] for z in self.zeros],
            "natural_freq_hz": self.natural_freq_hz.tolist(), "damping": self.damping.tolist(),
            "dc_gain": self.dc_gain if math.isfinite(self.dc_gain) else None,
            "order": self.order, "num_order": self.num_order,
            "max_error": self.max_error, "rms_error": self.rms_error,
            "weighted_rms": self.weighted_rms,
            "n_points": int(self.freq_hz.size),
            "freq_range_hz": [float(self.freq_hz[0]), float(self.freq_hz[-1])],
            "weighting": self.weighting, "omega_ref": self.omega_ref,
            "iterations": self.iterations, "reflected": self.reflected,
            "freq_hz": self.freq_hz.tolist(), "error": self.error.tolist(),
        }


def _order(name: str, value, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < lo:
        raise ParameterError(f"{name} must be an integer >= {lo}, got {value!r}")
    return int(value)


def _weights(frf: FrfData, weights) -> tuple[np.ndarray, str]:
    h = frf.response
    if isinstance(weights, str):
        if weights not in WEIGHTINGS:
            raise ParameterError(f"weights must be one of {', '.join(WEIGHTINGS)} or an array, "
                                 f"got {weights!r}")
        if weights == "auto":
            weights = "noise" if frf.std is not None and np.all(frf.std > 0) else "relative"
        if weights == "noise":
            if frf.std is None or not np.all(frf.std > 0):
                raise DataError("weights 'noise' needs the data's std > 0 at every frequency")
            return 1.0 / frf.std, "noise"
        if weights == "relative":
            if np.any(h == 0):
                raise DataError("weights 'relative' needs a non-zero response at every frequency")
            return 1.0 / np.abs(h), "relative"
        return np.ones(h.size), "uniform"
    w = np.asarray(weights, float)
    if w.shape != h.shape or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ParameterError(f"weights must be {h.size} finite values > 0, got "
                             f"{'shape ' + str(w.shape) if w.shape != h.shape else 'bad values'}")
    return w, "given"


def _vander(x, deg):
    """Columns x**0 .. x**deg."""
    return x[:, None] ** np.arange(deg + 1)[None, :]


def _lstsq(a, b):
    """Least squares on stacked real/imaginary rows, with column normalization."""
    ar = np.vstack([a.real, a.imag])
    br = np.concatenate([b.real, b.imag])
    scale = np.linalg.norm(ar, axis=0)
    scale[scale == 0] = 1.0
    theta = np.linalg.lstsq(ar / scale, br, rcond=None)[0]
    return theta / scale


def _numerator(x, h, w, den, m):
    """Numerator (ascending, in x) minimizing sum |w (N/D - H)|^2 for a fixed D."""
    dval = np.polyval(den[::-1], x)
    a = (w / dval)[:, None] * _vander(x, m)
    return _lstsq(a, w * h)


def _sk(x, h, w, n, m, max_iter, tol):
    """Sanathanan-Koerner iterations; returns ascending (num, den) in x, den monic."""
    vn = _vander(x, m)
    vd = _vander(x, n - 1)
    xn = x**n
    d_prev = np.ones(x.size, complex)
    den = None
    best = (np.inf, None, None)
    iterations = 0
    for _ in range(max_iter):
        iterations += 1
        wk = w / np.abs(d_prev)
        a = np.hstack([vn, -h[:, None] * vd]) * wk[:, None]
        theta = _lstsq(a, wk * h * xn)
        new_den = np.concatenate([theta[m + 1:], [1.0]])
        d_prev = np.polyval(new_den[::-1], x)
        cost = np.sum(np.abs(w * (np.polyval(theta[m::-1], x) / d_prev - h)) ** 2)
        if cost < best[0]:
            best = (cost, theta[: m + 1], new_den)
        if den is not None and np.max(np.abs(new_den - den)) <= tol * np.max(np.abs(new_den)):
            break
        den = new_den
    if best[1] is None:  # every iterate non-finite
        raise DataError("the rational fit failed: non-finite coefficients (check the data)")
    return best[1], best[2], iterations


def _reflect(den):
    """Reflect roots with Re >= 0 into the left half plane; ascending monic coefficients."""
    roots = np.roots(den[::-1])
    bad = roots.real >= 0
    if not np.any(bad):
        return den, 0
    roots = np.where(bad, -np.abs(roots.real) - 1e-12 * np.abs(roots) + 1j * roots.imag, roots)
    return np.real(np.poly(roots))[::-1], int(np.sum(bad))


def _residuals(theta, x, h, w, m):
    num = theta[: m + 1]
    den = np.concatenate([theta[m + 1:], [1.0]])
    r = w * (np.polyval(num[::-1], x) / np.polyval(den[::-1], x) - h)
    return np.concatenate([r.real, r.imag])


def check_orders(order: int, num_order: int | None = None) -> tuple[int, int]:
    """Validate the number of poles and the numerator degree of a fit, before any work.

    Returns
    -------
    (int, int)
        ``order`` (>= 1) and ``num_order`` (0 to ``order``; default ``order - 1``).

    Examples
    --------
    >>> check_orders(4)
    (4, 3)
    >>> check_orders(0)
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: order must be an integer >= 1, got 0
    """
    n = _order("order", order, 1)
    m = n - 1 if num_order is None else _order("num_order", num_order, 0)
    if m > n:
        raise ParameterError(f"num_order must be <= order = {n} (a proper model), got {m}")
    return n, m


def fit_rational(frf: FrfData, order: int, *, num_order: int | None = None,
                 weights="auto", omega_ref: float | None = None, stable: bool = True,
                 refine: bool = True, max_iter: int = 100, tol: float = 1e-10) -> RationalFit:
    """Fit ``G(s) = N(s)/D(s)`` with ``order`` poles to frequency-response data.

    Parameters
    ----------
    frf : FrfData
        Data to fit, e.g. from :func:`~hdtorque.ident.estimate_frf_periodic`
        or :func:`~hdtorque.ident.read_csv`.
    order : int
        Number of poles (degree of the monic denominator), >= 1; 4 for P_n of
        eq. (1).
    num_order : int, optional
        Numerator degree, 0 <= num_order <= order; default ``order - 1``
        (strictly proper).
    weights : {"auto", "noise", "relative", "uniform"} or array_like
        Weight of each point's complex error. ``"noise"``: 1/std of the data
        (maximum likelihood for Gaussian errors); ``"relative"``: 1/|H|, equal
        relative accuracy everywhere; ``"auto"``: ``"noise"`` when the data
        carry a std, else ``"relative"``.
    omega_ref : float, optional
        Frequency scaling, rad/s (> 0); default the geometric mean of the
        lowest and highest non-zero data frequency.
    stable : bool
        Reflect poles with Re(p) >= 0 into the left half plane and re-fit the
        numerator to them.
    refine : bool
        Polish the Sanathanan-Koerner solution by Levenberg-Marquardt on the
        weighted output error (kept only if it lowers that error and, with
        ``stable``, keeps the poles stable).
    max_iter : int
        Maximum Sanathanan-Koerner iterations.
    tol : float
        Relative change of the denominator at which the iterations stop.

    Returns
    -------
    RationalFit
        ``.sys`` is the python-control transfer function.

    Raises
    ------
    DataError
        If there are fewer frequency points than parameters
        (``num_order + 1 + order``), or the data cannot carry the weighting.
    ParameterError
        For bad orders, weights or scaling.

    Notes
    -----
    With ``x_k = j omega_k / omega_ref``, iteration ``i`` solves the linear
    least-squares problem

    .. math:: \\min \\sum_k \\left| \\frac{w_k}{D_{i-1}(x_k)}
              \\left(N_i(x_k) - H_k D_i(x_k)\\right) \\right|^2,

    whose fixed point weights the output error ``N/D - H`` by ``w_k``
    (Sanathanan & Koerner; the first iteration, ``D_0 = 1``, is Levy's
    method). Real and imaginary parts are stacked so the coefficients are
    real.

    References
    ----------
    C. K. Sanathanan, J. Koerner, "Transfer function synthesis as a ratio of
    two complex polynomials", IEEE Trans. Autom. Control 8(1), 1963.
    R. Pintelon, J. Schoukens, *System Identification: A Frequency Domain
    Approach*, 2nd ed., Wiley-IEEE, 2012, ch. 7 and 9.

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque import paper
    >>> from hdtorque.ident import FrfData, fit_rational
    >>> f = np.geomspace(1.0, 500.0, 200)
    >>> frf = FrfData(f, paper.nominal_plant()(2j * np.pi * f))
    >>> fit = fit_rational(frf, 4, num_order=0)
    >>> bool(np.allclose(fit.den, paper.PN_DEN, rtol=1e-8)), fit.max_error < 1e-8
    (True, True)
    """
    if not isinstance(frf, FrfData):
        raise ParameterError(f"frf must be an FrfData, got {type(frf).__name__}")
    n, m = check_orders(order, num_order)
    max_iter = _order("max_iter", max_iter, 1)
    n_params = m + 1 + n
    if len(frf) < n_params:
        raise DataError(f"need at least {n_params} frequency points to fit {n} poles and "
                        f"{m + 1} numerator coefficients, got {len(frf)}")
    w, weighting = _weights(frf, weights)
    omega = frf.omega
    if omega_ref is None:
        pos = omega[omega > 0]
        omega_ref = math.sqrt(pos[0] * pos[-1]) if pos.size else 1.0
    elif not (math.isfinite(omega_ref) and omega_ref > 0):
        raise ParameterError(f"omega_ref must be > 0 rad/s, got {omega_ref!r}")
    omega_ref = float(omega_ref)
    x = 1j * omega / omega_ref
    h = frf.response

    num, den, iterations = _sk(x, h, w, n, m, max_iter, tol)
    reflected = 0
    if stable:
        den, reflected = _reflect(den)
    num = _numerator(x, h, w, den, m)

    if refine:
        theta0 = np.concatenate([num, den[:-1]])
        cost0 = np.sum(_residuals(theta0, x, h, w, m) ** 2)
        if np.isfinite(cost0):
            sol = scipy.optimize.least_squares(_residuals, theta0, args=(x, h, w, m),
                                               method="lm", x_scale="jac", max_nfev=200 * n)
            den1 = np.concatenate([sol.x[m + 1:], [1.0]])
            ok = np.all(np.isfinite(sol.x)) and 2 * sol.cost < cost0
            if ok and stable:
                ok = bool(np.all(np.roots(den1[::-1]).real < 0))
            if ok:
                num, den = sol.x[: m + 1], den1

    fitted = np.polyval(num[::-1], x) / np.polyval(den[::-1], x)
    with np.errstate(divide="ignore", invalid="ignore"):
        err = np.abs(fitted - h) / np.abs(h)
    err = np.where(np.isfinite(err), err, np.abs(fitted - h))
    poles = np.sort_complex(np.roots(den[::-1]) * omega_ref)
    zeros = np.sort_complex(np.roots(np.trim_zeros(num[::-1], "f")) * omega_ref
                            if np.any(num != 0) else np.zeros(0, complex))
    # descending coefficients in s: x**i = s**i / omega_ref**i, den monic in s
    powers_d = omega_ref ** (n - np.arange(n + 1))
    powers_n = omega_ref ** (n - np.arange(m + 1))
    den_s = (den * powers_d)[::-1]
    num_s = (num * powers_n)[::-1]
    dc = float(num[0] / den[0]) if den[0] != 0 else math.inf
    return RationalFit(
        num=_frozen(num_s), den=_frozen(den_s), poles=_frozen(poles), zeros=_frozen(zeros),
        dc_gain=dc, freq_hz=frf.freq_hz, response=frf.response, fitted=_frozen(fitted),
        error=_frozen(err), max_error=float(np.max(err)),
        rms_error=float(np.sqrt(np.mean(err**2))),
        weighted_rms=float(np.sqrt(np.mean(np.abs(w * (fitted - h)) ** 2))), order=n,
        num_order=m, weighting=weighting, omega_ref=omega_ref, iterations=iterations,
        reflected=reflected)


def _frozen(arr) -> np.ndarray:
    arr = np.array(arr)
    arr.setflags(write=False)
    return arr
