"""The identification experiment on the actuator and its result, :class:`Identification`.

:func:`identify_actuator` is the whole experiment on the actuator (section
2.1 of the paper: the output held, here by a dynamometer at a constant
speed): a log-spaced multisine shaped against the expected gain
(:func:`~hdtorque.ident.shaped.shaped_multisine`), a command offset that
cancels the drag torque, the periodic FRF estimate, the exclusion of the
lines where the kinematic-error ripple makes the measurement non-coherent,
and the rational fit. It returns an :class:`Identification`, as
:func:`hdtorque.ident.identify` does for recorded data.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import paper
from .._validate import finite, in_range
from ..errors import DataError, ParameterError
from ..lti.realize import as_zpk
from .excitation import Excitation, MultisineParams
from .experiment import simulate_experiment
from .fit import RationalFit, fit_rational
from .frf import FrfData, TimeData, estimate_frf_periodic
from .num_order import select_num_order
from .shaped import DEFAULT_BOOST, shaped_multisine

__all__ = ["DEFAULT_ACTUATOR_MULTISINE", "DEFAULT_MIN_COHERENCE", "Identification",
           "identify_actuator", "compare_models"]

#: The default experiment on the actuator (:func:`identify_actuator`): 20 log-spaced lines per
#: decade from 1 to 500 Hz on a 0.6 Hz grid (48 lines), 18 periods of 1.68 s (the first two
#: dropped as the transient, 16 averaged), 20 Nm peak. Few lines carry much power each, which
#: lifts them above the leakage of the kinematic-error ripple (about 1.8 Nm at order 2).
DEFAULT_ACTUATOR_MULTISINE = MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, dt=paper.TS,
                                             period_samples=16384, periods=18, amplitude=20.0,
                                             lines_per_decade=20)

#: Default coherence below which a line of the actuator's FRF is excluded. Coherence 0.8 is a
#: per-period signal-to-noise ratio of 2 (6 dB); averaged over 16 periods such a line is still
#: known to about 1 dB, so every line kept is far more precise than the +-2 dB a model needs.
DEFAULT_MIN_COHERENCE = 0.8


@dataclasses.dataclass(frozen=True, eq=False)
class Identification:
    """One identification and its fit: an experiment (:func:`identify_actuator`) or data.

    Attributes
    ----------
    excitation : Excitation or None
        The multisine (without the offset); None for recorded data
        (:func:`hdtorque.ident.identify`).
    data : TimeData or None
        Command (excitation + offset) and measured torque, Nm; None when the
        data were a frequency response.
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

    excitation: Excitation | None
    data: TimeData | None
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
    def excluded(self) -> list[dict]:
        """The excluded (non-coherent) lines: ``freq_hz`` and ``coherence`` of each."""
        coh = self.frf.coherence
        return [{"freq_hz": float(f), "coherence": None if coh is None else float(c)}
                for f, c in zip(self.frf.freq_hz[~self.coherent],
                                [None] * int(np.sum(~self.coherent)) if coh is None
                                else coh[~self.coherent], strict=True)]

    @property
    def data_noise_rms(self) -> float | None:
        """RMS over the fitted lines of std/|response|: the data's own relative noise."""
        used = self.used
        if used.std is None:
            return None
        noise = used.std / abs(used.response)
        return float(math.sqrt(sum(noise**2) / noise.size))

    def compare(self, reference) -> dict:
        """The fit against a known model: its poles and DC gain, and the fit's errors, %.

        Parameters
        ----------
        reference : control system
            E.g. P_n of eq. (1), or the actuator's linearization.

        Returns
        -------
        dict
            ``poles`` and ``dc_gain`` of the reference; ``pole_error_pct`` (per
            reference pole, the distance to the nearest fitted pole relative to
            its magnitude; empty when the orders differ), its max, and
            ``dc_gain_error_pct``.
        """
        return compare_models(self.fit, reference)

    @property
    def output_range_nm(self) -> tuple[float, float]:
        """Smallest and largest measured torque after the dropped periods, Nm."""
        if self.data is None:
            raise DataError("a frequency response has no measured torque")
        n = 0 if self.excitation is None else self.excitation.period_samples
        y = self.data.y[self.drop_periods * n:]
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
        """Plain-JSON summary of the experiment (the fit is ``self.fit.to_dict()``).

        Raises
        ------
        DataError
            For recorded data (no excitation): there was no experiment.
        """
        if self.excitation is None:
            raise DataError("identification from recorded data has no experiment to summarize")
        ex = self.excitation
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
            "excluded": self.excluded,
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
    >>> from hdtorque.ident import identify_actuator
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


def compare_models(fit: RationalFit, reference) -> dict:
    """Relative errors of the fitted poles and DC gain against a known model, % (see
    :meth:`Identification.compare`)."""
    _, p_ref, _ = as_zpk(reference)
    pole_err = []
    if len(p_ref) == len(fit.poles):
        pole_err = [float(100 * np.min(np.abs(fit.poles - p)) / abs(p)) for p in p_ref]
    dc_ref = float(np.real(reference.dcgain()))
    return {"poles": [[float(p.real), float(p.imag)] for p in np.sort_complex(p_ref)],
            "dc_gain": dc_ref,
            "pole_error_pct": pole_err,
            "max_pole_error_pct": max(pole_err) if pole_err else None,
            "dc_gain_error_pct": float(100 * abs(fit.dc_gain / dc_ref - 1))
            if math.isfinite(fit.dc_gain) else None}
