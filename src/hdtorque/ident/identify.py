"""``identify``: recorded data or an experiment in, an :class:`Identification` out.

The pipeline of ``hdtorque identify`` as one function: read the data (a CSV
file, time data or a frequency response), estimate the FRF, keep a band,
leave out the lines of low coherence, fit with the numerator degree chosen
as :func:`~hdtorque.ident.num_order.select_num_order` does, and compare the
fit with known models (:meth:`Identification.compare`). Given a plant
instead of data, it runs the experiment on it
(:func:`~hdtorque.ident.identification.identify_actuator`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._validate import in_range
from ..errors import DataError
from .csv_data import read_csv
from .fit import fit_rational
from .frf import FrfData, TimeData, estimate_frf_h1, estimate_frf_periodic
from .identification import DEFAULT_ACTUATOR_MULTISINE, Identification, identify_actuator
from .num_order import select_num_order

__all__ = ["identify", "coherent_lines"]


def coherent_lines(frf: FrfData, min_coherence: float) -> np.ndarray:
    """Mask of the lines of ``frf`` with coherence >= ``min_coherence`` (read-only).

    Raises
    ------
    DataError
        Data without a coherence (a frequency response), or no line coherent enough.
    """
    min_coherence = in_range("min_coherence", min_coherence, 0.0, 1.0, hi_open=True)
    if frf.coherence is None:
        raise DataError("--min-coherence needs data with a coherence (time data), the file "
                        "holds a frequency response")
    keep = frf.coherence >= min_coherence
    if not keep.any():
        raise DataError(f"no line has coherence >= {min_coherence:g}")
    keep.setflags(write=False)
    return keep


def identify(data, *, order: int = 4, num_order: int | None = None,
             min_coherence: float | None = None, f_lo_hz: float | None = None,
             f_hi_hz: float | None = None, period_samples: int | None = None,
             hold: str = "zoh", experiment=DEFAULT_ACTUATOR_MULTISINE,
             **experiment_options) -> Identification:
    """Identify P(s) = y(s)/u(s) (eq. (1)) by a weighted rational fit with stable poles.

    Parameters
    ----------
    data : str, Path, TimeData, FrfData, or a plant
        A CSV file (header ``t,u,y``, ``freq_hz,re,im`` or
        ``freq_hz,mag_db,phase_deg``), its contents, or a plant to run the
        experiment on (a :class:`~hdtorque.plant.PhysicalActuator`, a
        :class:`~hdtorque.lti.DiscreteLTI` or a continuous system).
    order : int
        Poles of the fit.
    num_order : int, optional
        Numerator degree; default :func:`select_num_order`'s choice.
    min_coherence : float, optional
        Leave out the lines of lower coherence (time data only; None keeps
        every line). For an experiment, None keeps every line too.
    f_lo_hz, f_hi_hz : float, optional
        Band identified, Hz (recorded data; for an experiment, set it in
        ``experiment``).
    period_samples : int, optional
        Time data from a periodic input: samples per period (per-line
        estimate, first period dropped); default the H1 estimator with Welch
        averaging.
    hold : {"zoh", "none"}
        ``"zoh"`` removes the D/A's zero-order hold from a time-data estimate.
    experiment : MultisineParams
        The experiment's multisine (a plant only).
    **experiment_options
        Further keywords of :func:`identify_actuator` (``boost``, ``offset_nm``,
        ``drop_periods``, ``noise_std``, ``seed``, ``reference``), a plant only.

    Returns
    -------
    Identification
        ``.fit`` the model, ``.used`` the lines fitted, ``.excluded`` the lines
        left out, ``.compare(reference)`` the fit against a known model.

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque import paper
    >>> from hdtorque.ident import FrfData, identify
    >>> f = np.geomspace(1.0, 500.0, 100)
    >>> res = identify(FrfData(f, paper.nominal_plant()(2j * np.pi * f)))
    >>> res.fit.num_order, res.compare(paper.nominal_plant())["max_pole_error_pct"] < 1e-6
    (0, True)
    """
    if not isinstance(data, str | Path | TimeData | FrfData):
        return identify_actuator(data, experiment, order=order, num_order=num_order,
                                 min_coherence=min_coherence, hold=hold, **experiment_options)
    if experiment_options:
        raise TypeError(f"identify() of recorded data takes no experiment options, got "
                        f"{', '.join(sorted(experiment_options))}")
    if isinstance(data, str | Path):
        n_params = order + 1 + (order - 1 if num_order is None else num_order)
        data = read_csv(data, min_points=n_params)
    time_data = data if isinstance(data, TimeData) else None
    if time_data is not None:
        if period_samples is not None:
            frf = estimate_frf_periodic(data.u, data.y, dt=data.dt,
                                        period_samples=period_samples, hold=hold)
        else:
            frf = estimate_frf_h1(data.u, data.y, dt=data.dt, hold=hold)
    else:
        frf = data
    if f_lo_hz is not None or f_hi_hz is not None:
        frf = frf.select(f_lo_hz, f_hi_hz)
    if min_coherence is None:
        keep = np.ones(len(frf), bool)
        keep.setflags(write=False)
    else:
        keep = coherent_lines(frf, min_coherence)
    result = Identification(None, time_data, 0.0, frf, keep, min_coherence, 0, None)
    used = result.used
    fit = (select_num_order(used, order) if num_order is None
           else fit_rational(used, order, num_order=num_order))
    return Identification(None, time_data, 0.0, frf, keep, min_coherence, 0, fit)
