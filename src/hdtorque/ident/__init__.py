"""Identification of the nominal plant P(s) = y(s)/u(s) of eq. (1) from frequency responses.

The pipeline, each step a pure function over frozen objects:

1. excite: :func:`multisine` (Schroeder phases, periodic) or :func:`log_chirp`;
2. measure: on the actuator, or :func:`simulate_experiment` on a simulated plant;
   or read a CSV of time data or of a frequency response (:func:`read_csv`);
3. estimate the FRF: :func:`estimate_frf_periodic` (multisine) or
   :func:`estimate_frf_h1` (H1 with Welch averaging, any broadband input);
4. fit: :func:`fit_rational` (Sanathanan-Koerner, stable poles), giving a
   python-control transfer function;
5. store: :func:`save_model` / :func:`load_model` (TOML).

The same pipeline is :func:`identify` (and the ``hdtorque identify`` command).

Examples
--------
>>> import numpy as np
>>> from hdtorque import ident, paper
>>> ex = ident.multisine(ident.MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0,
...                                            period_samples=8192, amplitude=5.0))
>>> data = ident.simulate_experiment(ident.nominal_realization(), ex, noise_std=0.01, seed=0)
>>> frf = ident.estimate_frf_periodic(data.u, data.y, dt=data.dt,
...                                   period_samples=ex.period_samples, lines=ex.lines)
>>> fit = ident.fit_rational(frf, 4)
>>> bool(abs(fit.dc_gain / paper.nominal_plant().dcgain() - 1) < 0.01)
True
"""

from .csv_data import HEADERS, read_csv, write_csv
from .excitation import ChirpParams, Excitation, MultisineParams, log_chirp, multisine
from .experiment import (
    DEFAULT_MULTISINE,
    DEFAULT_NOISE_STD,
    nominal_realization,
    simulate_experiment,
)
from .fit import WEIGHTINGS, RationalFit, check_orders, fit_rational
from .frf import HOLDS, FrfData, TimeData, estimate_frf_h1, estimate_frf_periodic, hold_response
from .identification import (
    DEFAULT_ACTUATOR_MULTISINE,
    DEFAULT_MIN_COHERENCE,
    Identification,
    compare_models,
    identify_actuator,
)
from .identify import coherent_lines, identify
from .model_file import FORMAT, StoredModel, load_model, read_model, save_model
from .num_order import select_num_order
from .shaped import shaped_multisine

__all__ = [
    "identify", "coherent_lines", "compare_models",
    "DEFAULT_ACTUATOR_MULTISINE", "DEFAULT_MIN_COHERENCE", "Identification", "identify_actuator",
    "select_num_order", "shaped_multisine",
    "MultisineParams", "ChirpParams", "Excitation", "multisine", "log_chirp",
    "TimeData", "FrfData", "HOLDS", "estimate_frf_h1", "estimate_frf_periodic", "hold_response",
    "WEIGHTINGS", "RationalFit", "check_orders", "fit_rational",
    "FORMAT", "StoredModel", "save_model", "read_model", "load_model",
    "HEADERS", "read_csv", "write_csv",
    "DEFAULT_MULTISINE", "DEFAULT_NOISE_STD", "nominal_realization", "simulate_experiment",
]
