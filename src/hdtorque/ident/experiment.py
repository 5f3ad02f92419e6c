"""The identification experiment on a simulated plant: excite, sample, add sensor noise.

:func:`simulate_experiment` drives a plant with an excitation held by the
D/A converter (one sample period ``dt``) and returns what the torque sensor
would record. The plant is a linear discrete realization (such as the
zero-order-hold discretization of P_n of eq. (1)) or the physical actuator
model, run open loop with its own sensor and D/A converter.

:func:`identify_actuator` is the whole experiment on the actuator (section
2.1 of the paper: the output held, here by a dynamometer at a constant
speed): a log-spaced multisine shaped against the expected gain
(:func:`shaped_multisine`), a command offset that cancels the drag torque,
the periodic FRF estimate, the exclusion of the lines where the
kinematic-error ripple makes the measurement non-coherent, and the rational
fit. It returns an :class:`Identification`.
"""

from __future__ import annotations

import dataclasses

import control
import numpy as np

from .. import paper
from .._validate import finite, in_range, nonnegative
from ..errors import DataError, ParameterError
from ..lti import DiscreteFilter, DiscreteLTI, discretize
from ..lti.realize import as_zpk
from .excitation import Excitation, MultisineParams
from .fit import RationalFit, check_orders, fit_rational
from .frf import FrfData, TimeData, estimate_frf_periodic

__all__ = ["DEFAULT_MULTISINE", "DEFAULT_NOISE_STD", "DEFAULT_ACTUATOR_MULTISINE",
           "DEFAULT_BOOST", "DEFAULT_MIN_COHERENCE", "nominal_realization",
           "simulate_experiment", "shaped_multisine", "Identification", "identify_actuator",
           "NUM_ORDER_TOLERANCE", "select_num_order"]

#: The default experiment: every line from 1 to 500 Hz at 0.6 Hz spacing (1.68 s periods at
#: the paper's 0.1024 ms), five periods (the first dropped as the transient), 5 Nm peak.
DEFAULT_MULTISINE = MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, dt=paper.TS,
                                    period_samples=16384, periods=5, amplitude=5.0)
#: Default standard deviation of the torque sensor's noise, Nm (an assumption: a few
#: 1e-3 of the sensor's range is typical of strain-gauge torque sensors).
DEFAULT_NOISE_STD = 0.01

#: The default experiment on the actuator (:func:`identify_actuator`): 20 log-spaced lines per
#: decade from 1 to 500 Hz on a 0.6 Hz grid (48 lines), 18 periods of 1.68 s (the first two
#: dropped as the transient, 16 averaged), 20 Nm peak. Few lines carry much power each, which
#: lifts them above the leakage of the kinematic-error ripple (about 1.8 Nm at order 2).
DEFAULT_ACTUATOR_MULTISINE = MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, dt=paper.TS,
                                             period_samples=16384, periods=18, amplitude=20.0,
                                             lines_per_decade=20)
#: Default largest amplitude ratio between lines of :func:`shaped_multisine`.
DEFAULT_BOOST = 10.0
#: Default coherence below which a line of the actuator's FRF is excluded. Coherence 0.8 is a
#: per-period signal-to-noise ratio of 2 (6 dB); averaged over 16 periods such a line is still
#: known to about 1 dB, so every line kept is far more precise than the +-2 dB a model needs.
DEFAULT_MIN_COHERENCE = 0.8


def nominal_realization(dt: float = paper.TS) -> DiscreteLTI:
    """Zero-order-hold realization of P_n of eq. (1) at the sample period ``dt``, s.

    Examples
    --------
    >>> from hdtorque.ident import nominal_realization
    >>> round(nominal_realization().dcgain(), 5)
    0.99775
    """
    return discretize(paper.nominal_plant(), dt, method="zoh", name="P_n")


def simulate_experiment(plant_realization, excitation: Excitation, *, noise_std: float = 0.0,
                        seed=None, offset_nm: float = 0.0) -> TimeData:
    """Run the open-loop identification experiment on a simulated plant.

    Parameters
    ----------
    plant_realization : DiscreteLTI, control system or PhysicalActuator
        The plant from command u (Nm) to transmitted torque y (Nm). A
        :class:`~hdtorque.plant.PhysicalActuator` runs open loop at the
        excitation's ``dt`` with its own sensor noise, resolution and D/A
        converter (``noise_std`` is then added on top). A
        :class:`~hdtorque.lti.DiscreteLTI` must have the excitation's ``dt``;
        a continuous python-control system is discretized with a zero-order
        hold at that ``dt`` (exact for a command held by the D/A).
    excitation : Excitation
        The command, e.g. :func:`~hdtorque.ident.multisine`.
    noise_std : float
        Standard deviation of white, Gaussian sensor noise added to y, Nm (>= 0).
    seed : int, numpy.random.Generator or None
        Seed of the noise.
    offset_nm : float
        Constant command added to the excitation, Nm (e.g. to cancel the drag
        torque of a turning motor, see :func:`identify_actuator`).

    Returns
    -------
    TimeData
        ``t`` of the excitation, ``u`` the command (excitation + offset), ``y``
        as measured. The plant starts at rest, so the first samples hold the
        transient.

    Examples
    --------
    >>> from hdtorque.ident import (MultisineParams, multisine, nominal_realization,
    ...                             simulate_experiment)
    >>> ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=4096))
    >>> data = simulate_experiment(nominal_realization(), ex, noise_std=0.01, seed=1)
    >>> data.y.shape == ex.u.shape
    True
    """
    if not isinstance(excitation, Excitation):
        raise ParameterError(f"excitation must be an Excitation, got {type(excitation).__name__}")
    noise_std = nonnegative("noise_std", noise_std, "Nm")
    offset_nm = finite("offset_nm", offset_nm, "Nm")
    dt = excitation.dt
    u = excitation.u + offset_nm if offset_nm else excitation.u
    if hasattr(plant_realization, "sim_arrays"):
        from ..sim.open_loop import open_loop_response

        y = open_loop_response(plant_realization, u, dt)
        if noise_std > 0:
            y = y + noise_std * np.random.default_rng(seed).standard_normal(y.size)
        return TimeData(excitation.t, u, y, dt)
    if isinstance(plant_realization, control.TransferFunction | control.StateSpace):
        plant_realization = discretize(plant_realization, dt, method="zoh")
    if not isinstance(plant_realization, DiscreteLTI):
        raise ParameterError("plant_realization must be a DiscreteLTI or a continuous "
                             f"python-control system, got {type(plant_realization).__name__}")
    if not np.isclose(plant_realization.dt, dt, rtol=1e-12, atol=0.0):
        raise ParameterError(f"plant_realization.dt must equal the excitation's dt = {dt:g} s, "
                             f"got {plant_realization.dt:g} s")
    y = DiscreteFilter(plant_realization).run(u)
    if noise_std > 0:
        y = y + noise_std * np.random.default_rng(seed).standard_normal(y.size)
    return TimeData(excitation.t, u, y, dt)


def _gain(reference, freq_hz) -> np.ndarray:
    """|reference(j 2 pi f)| of a continuous system in any form accepted by ``as_zpk``."""
    z, p, k = as_zpk(paper.nominal_plant_zpk() if reference is None else reference,
                     name="reference")
    s = 2j * np.pi * np.asarray(freq_hz, float)
    num = np.prod(s[:, None] - np.asarray(z, complex)[None, :], axis=1)
    den = np.prod(s[:, None] - np.asarray(p, complex)[None, :], axis=1)
    return np.abs(k * num / den)


def shaped_multisine(params: MultisineParams, *, reference=None,
                     boost: float = DEFAULT_BOOST) -> Excitation:
    """Multisine whose line amplitudes rise where the expected plant gain falls.

    Parameters
    ----------
    params : MultisineParams
        Band, grid, periods and peak (``amplitude``, Nm); ``lines_per_decade``
        gives a log-spaced set of lines.
    reference : control system or (zeros, poles, gain), optional
        The gain expected of the plant (default P_n of eq. (1)).
    boost : float
        Largest amplitude ratio between two lines (>= 1; 1 gives the flat
        multisine of :func:`~hdtorque.ident.multisine`).

    Returns
    -------
    Excitation
        Peak ``amplitude``; ``kind`` is ``"multisine"``.

    Notes
    -----
    Line k gets the amplitude ``a_k = clip(|P(f_1)| / |P(f_k)|, 1, boost)``
    with ``f_1`` the lowest line: flat where the plant's gain is at or above
    its low-frequency value (below and through the resonance, where a large
    input would drive the output beyond the gear's first stiffness segment),
    rising as the plant rolls off, so that the output keeps a useful
    signal-to-noise ratio up to the top of the band. The phases are
    Schroeder's for an arbitrary power spectrum,
    ``phi_k = -2 pi sum_{i<k} (k - i) p_i`` with ``p_i = a_i^2 / sum a^2``.

    References
    ----------
    M. R. Schroeder, "Synthesis of low-peak-factor signals and binary
    sequences with low autocorrelation", IEEE Trans. Inf. Theory 16(1), 1970.

    Examples
    --------
    >>> from hdtorque.ident.experiment import DEFAULT_ACTUATOR_MULTISINE, shaped_multisine
    >>> ex = shaped_multisine(DEFAULT_ACTUATOR_MULTISINE)
    >>> ex.lines.size, float(abs(ex.u).max())
    (48, 20.0)
    """
    from .excitation import multisine

    if not isinstance(params, MultisineParams):
        raise ParameterError(f"params must be a MultisineParams, got {type(params).__name__}")
    boost = finite("boost", boost)
    if boost < 1.0:
        raise ParameterError(f"boost must be >= 1, got {boost!r}")
    if boost == 1.0:
        return multisine(params)
    n = params.period_samples
    lines = params.lines
    freq = lines * params.resolution_hz
    g = _gain(reference, freq)
    if not np.all(np.isfinite(g) & (g > 0)):
        raise ParameterError("reference must have a finite, non-zero gain on every excited line")
    a = np.clip(g[0] / g, 1.0, boost)
    p = a**2 / np.sum(a**2)
    k = np.arange(1, lines.size + 1)
    # phi_k = -2 pi sum_{i<k} (k - i) p_i = -2 pi (k C_{k-1} - S_{k-1})
    c = np.concatenate([[0.0], np.cumsum(p)[:-1]])
    m = np.concatenate([[0.0], np.cumsum(k * p)[:-1]])
    phases = -2 * np.pi * (k * c - m)
    spectrum = np.zeros(n // 2 + 1, complex)
    spectrum[lines] = 0.5 * n * a * np.exp(1j * phases)
    one = np.fft.irfft(spectrum, n)
    one *= params.amplitude / np.max(np.abs(one))
    u = np.tile(one, params.periods)
    return Excitation(kind="multisine", t=np.arange(u.size) * params.dt, u=u, dt=params.dt,
                      freq_hz=freq, amplitude=params.amplitude, lines=lines, period_samples=n,
                      periods=params.periods)


@dataclasses.dataclass(frozen=True, eq=False)
class Identification:
    """One identification experiment and its fit (:func:`identify_actuator`).

    Attributes
    ----------
    excitation : Excitation
        The multisine (without the offset).
    data : TimeData
        Command (excitation + offset) and measured torque, Nm.
    offset_nm : float
        Constant command added to the excitation, Nm.
    frf : FrfData
        Periodic estimate at every excited line (D/A hold removed as asked).
    coherent : ndarray of bool
        Per line of ``frf``: kept (coherence >= ``min_coherence``).
    min_coherence : float or None
        Threshold used (None: every line kept).
    drop_periods : int
        Leading periods dropped as the transient.
    fit : RationalFit
        The model fitted to the coherent lines.
    """

    excitation: Excitation
    data: TimeData
    offset_nm: float
    frf: FrfData
    coherent: np.ndarray
    min_coherence: float | None
    drop_periods: int
    fit: RationalFit

    @property
    def used(self) -> FrfData:
        """The coherent lines, the data the model is fitted to."""
        c = self.frf.coherence
        s = self.frf.std
        k = self.coherent
        return FrfData(self.frf.freq_hz[k], self.frf.response[k],
                       coherence=None if c is None else c[k], std=None if s is None else s[k],
                       method=self.frf.method, n_averages=self.frf.n_averages)

    @property
    def excluded_freq_hz(self) -> np.ndarray:
        """Frequencies of the excluded (non-coherent) lines, Hz."""
        return self.frf.freq_hz[~self.coherent]

    @property
    def output_range_nm(self) -> tuple[float, float]:
        """Smallest and largest measured torque after the dropped periods, Nm."""
        y = self.data.y[self.drop_periods * self.excitation.period_samples:]
        return float(np.min(y)), float(np.max(y))

    def error_db(self, f_lo_hz: float | None = None, f_hi_hz: float | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
        """``(freq_hz, 20 log10 |G/H|)``: the fit against the coherent lines in a band, dB."""
        f = self.fit.freq_hz
        keep = np.ones(f.size, bool)
        if f_lo_hz is not None:
            keep &= f >= f_lo_hz
        if f_hi_hz is not None:
            keep &= f <= f_hi_hz
        ratio = np.abs(self.fit.fitted[keep]) / np.abs(self.fit.response[keep])
        return f[keep], 20 * np.log10(ratio)

    def max_error_db(self, f_lo_hz: float = 2.0, f_hi_hz: float = 300.0) -> float:
        """Largest |20 log10 |G/H|| over the coherent lines in ``[f_lo_hz, f_hi_hz]``, dB."""
        f, e = self.error_db(f_lo_hz, f_hi_hz)
        if f.size == 0:
            raise DataError(f"no coherent line in [{f_lo_hz:g}, {f_hi_hz:g}] Hz")
        return float(np.max(np.abs(e)))

    def to_dict(self) -> dict:
        """Plain-JSON summary of the experiment (the fit is ``self.fit.to_dict()``)."""
        ex = self.excitation
        coh = self.frf.coherence
        lo, hi = self.output_range_nm
        band = self.error_db(2.0, 300.0)[1]
        return {
            "excitation": {"kind": ex.kind, "lines": int(ex.lines.size),
                           "f_lo_hz": float(ex.freq_hz[0]), "f_hi_hz": float(ex.freq_hz[-1]),
                           "resolution_hz": float(1.0 / (ex.period_samples * ex.dt)),
                           "period_samples": ex.period_samples, "periods": ex.periods,
                           "drop_periods": self.drop_periods, "peak_nm": ex.amplitude,
                           "crest_factor": ex.crest_factor, "dt": ex.dt},
            "offset_nm": self.offset_nm,
            "output_range_nm": [lo, hi],
            "min_coherence": self.min_coherence,
            "lines_used": int(np.sum(self.coherent)),
            "excluded": [{"freq_hz": float(f), "coherence": None if coh is None else float(c)}
                         for f, c in zip(self.frf.freq_hz[~self.coherent],
                                         [None] * int(np.sum(~self.coherent)) if coh is None
                                         else coh[~self.coherent], strict=True)],
            "max_error_db_2_300_hz": float(np.max(np.abs(band))) if band.size else None,
        }


def _drag_torque(actuator, excitation: Excitation) -> float:
    """Mean measured torque with a zero command over one period (second half), Nm."""
    if not hasattr(actuator, "sim_arrays"):
        return 0.0
    from ..sim.open_loop import open_loop_response

    n = excitation.period_samples
    y = open_loop_response(actuator, np.zeros(n), excitation.dt)
    return float(np.mean(y[n // 2:]))


def identify_actuator(actuator, params: MultisineParams = DEFAULT_ACTUATOR_MULTISINE, *,
                      order: int = 4, num_order: int | None = None,
                      boost: float = DEFAULT_BOOST, reference=None,
                      offset_nm: float | None = None,
                      min_coherence: float | None = DEFAULT_MIN_COHERENCE,
                      drop_periods: int = 2, hold: str = "zoh", noise_std: float = 0.0,
                      seed=None) -> Identification:
    """Identify u -> y of the actuator: shaped multisine, periodic FRF, coherent lines, fit.

    Parameters
    ----------
    actuator : PhysicalActuator, DiscreteLTI or control system
        The plant. A :class:`~hdtorque.plant.PhysicalActuator` should turn
        against a dynamometer (``load="constant-speed"``): the turning motor
        keeps Coulomb friction out of its sticking region, and the held output
        is the condition under which P_n of eq. (1) was measured.
    params : MultisineParams
        Band, grid, periods and peak of the multisine (default
        :data:`DEFAULT_ACTUATOR_MULTISINE`).
    order : int
        Poles of the fit (:func:`fit_rational`), >= 1.
    num_order : int, optional
        Numerator degree. Default: the lowest degree, 0 to ``order - 1``, whose
        fit is minimum phase (what IMC inverts) and whose noise-weighted error
        is within 25 % of the best degree's (:func:`select_num_order`).
    boost : float
        Amplitude shaping of :func:`shaped_multisine` (1: flat).
    reference : control system, optional
        The expected plant of the shaping (default P_n).
    offset_nm : float, optional
        Constant command added to the multisine, Nm. Default: minus the drag
        torque, measured first with a zero command over one period, so that
        the transmitted torque swings about zero, inside the gear's first
        (most compliant, linear) stiffness segment.
    min_coherence : float or None
        Lines whose coherence (over the kept periods) is below this are
        excluded from the fit (in [0, 1); None keeps every line).
    drop_periods : int
        Leading periods dropped as the transient (the 32.6 Hz mode decays with
        a time constant of about 0.45 s).
    hold : {"zoh", "none"}
        ``"zoh"`` removes the D/A's zero-order hold from the estimate.
    noise_std : float
        Extra white sensor noise, Nm (the actuator model has its own).
    seed : int or None
        Seed of the extra noise.

    Returns
    -------
    Identification
        ``.fit.sys`` is the model; ``.max_error_db()`` its worst deviation
        from the measured, coherent lines over 2-300 Hz.

    Raises
    ------
    ParameterError
        Bad parameters, or a command beyond the D/A converter's range.
    DataError
        Too few coherent lines to fit the model.

    Notes
    -----
    The kinematic error adds torque ripple at the orders of the motor speed
    (orders 1-4: about 11, 23, 35 and 46 Hz at the paper's 11.4 rps), about
    1.8 Nm at order 2 with the output held. It is not synchronous with the
    multisine's period, so its phase changes from period to period: on the
    lines next to it the per-period ratios scatter and the coherence
    ``|sum U* Y|^2 / (sum |U|^2 sum |Y|^2)`` drops.
    Those lines are excluded (at the paper's speed, the line next to the
    order-2 ripple, and the two lines above 400 Hz, where the plant's gain
    is down to about 1e-3 and the ripple's leakage and the sensor noise are
    of the size of the response); the rest are fitted with the weights
    1/std of the period-to-period scatter.

    Examples
    --------
    >>> from hdtorque.ident.experiment import identify_actuator
    >>> from hdtorque.plant import ActuatorParams, PhysicalActuator
    >>> act = PhysicalActuator(ActuatorParams(), initial_speed_rps=-11.4, load="constant-speed")
    >>> res = identify_actuator(act)
    >>> res.max_error_db() < 2.0, res.fit.num_order
    (True, 1)
    >>> res.excluded_freq_hz.round(1).tolist()  # next to the 22.8, 45.6 Hz ripple; gain ~1e-3
    [23.2, 45.9, 499.5]
    """
    from .fit import _order
    from .frf import _hold

    order = _order("order", order, 1)
    if num_order is not None:
        num_order = _order("num_order", num_order, 0)
    hold = _hold(hold)
    if min_coherence is not None:
        min_coherence = in_range("min_coherence", min_coherence, 0.0, 1.0, hi_open=True)
    if (isinstance(drop_periods, bool) or int(drop_periods) != drop_periods
            or not 0 <= drop_periods < params.periods - 1):
        raise ParameterError(f"drop_periods must be an integer in [0, {params.periods - 2}] "
                             f"(at least 2 periods kept of {params.periods}), got "
                             f"{drop_periods!r}")
    drop_periods = int(drop_periods)
    excitation = shaped_multisine(params, reference=reference, boost=boost)
    if offset_nm is None:
        offset_nm = -_drag_torque(actuator, excitation)
    offset_nm = finite("offset_nm", offset_nm, "Nm")
    dac = getattr(getattr(actuator, "params", None), "dac_range", None)
    peak = float(np.max(np.abs(excitation.u + offset_nm)))
    if dac is not None and peak > dac:
        raise ParameterError(f"the command's peak {peak:.4g} Nm (amplitude {params.amplitude:g} "
                             f"Nm, offset {offset_nm:.4g} Nm) exceeds the D/A range +-{dac:g} "
                             "Nm (plant.dac_range)")
    data = simulate_experiment(actuator, excitation, noise_std=noise_std, seed=seed,
                               offset_nm=offset_nm)
    frf = estimate_frf_periodic(data.u, data.y, dt=data.dt,
                                period_samples=excitation.period_samples, lines=excitation.lines,
                                drop_periods=drop_periods, hold=hold)
    if min_coherence is None:
        coherent = np.ones(len(frf), bool)
    else:
        coherent = frf.coherence >= min_coherence
    coherent.setflags(write=False)
    kept = int(np.sum(coherent))
    n_params = order + 1 + (order - 1 if num_order is None else num_order)
    if kept < n_params and min_coherence is not None:
        raise DataError(f"only {kept} of {len(frf)} lines have coherence >= {min_coherence:g}, "
                        f"fewer than the {n_params} parameters of the fit; raise the amplitude "
                        "or the number of periods, or lower min_coherence")
    result = Identification(excitation, data, offset_nm, frf, coherent, min_coherence,
                            drop_periods, None)
    if num_order is None:
        fit = select_num_order(result.used, order)
    else:
        fit = fit_rational(result.used, order, num_order=num_order)
    return dataclasses.replace(result, fit=fit)


#: Tolerance of :func:`select_num_order` on the noise-weighted error (25 % above the best).
NUM_ORDER_TOLERANCE = 1.25


def select_num_order(frf: FrfData, order: int) -> RationalFit:
    """Fit ``order`` poles with the lowest numerator degree that is good enough and minimum phase.

    Parameters
    ----------
    frf : FrfData
        Data to fit.
    order : int
        Number of poles.

    Returns
    -------
    RationalFit
        Of the fits with numerator degree 0 to ``order - 1``, the lowest degree
        whose zeros all lie in the open left half plane and whose
        ``weighted_rms`` is at most :data:`NUM_ORDER_TOLERANCE` times the best
        of all degrees (or below 1e-9: exact data); else the minimum-phase
        fit with the lowest error; else (no minimum-phase fit) degree
        ``order - 1``.

    Notes
    -----
    A strictly proper fit of degree ``order - 1`` puts its extra zeros where
    the data do not constrain them, often beyond the band and in the right
    half plane; IMC (eq. (3)) cannot invert such a model. P_n of eq. (1) has
    degree 0; the actuator model adds the structural-damping zero near 1.6
    kHz (degree 1).

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque import paper
    >>> from hdtorque.ident import FrfData
    >>> from hdtorque.ident.experiment import select_num_order
    >>> f = np.geomspace(1.0, 500.0, 100)
    >>> select_num_order(FrfData(f, paper.nominal_plant()(2j * np.pi * f)), 4).num_order
    0
    """
    check_orders(order)
    fits = [fit_rational(frf, order, num_order=m) for m in range(order)]
    good_enough = max(NUM_ORDER_TOLERANCE * min(f.weighted_rms for f in fits), 1e-9)
    minimum_phase = [f for f in fits if np.all(f.zeros.real < 0)]
    for f in minimum_phase:
        if f.weighted_rms <= good_enough:
            return f
    if minimum_phase:
        return min(minimum_phase, key=lambda f: f.weighted_rms)
    return fits[-1]
