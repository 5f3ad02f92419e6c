"""One case of a sweep, on a worker: every controller's ``hdtorque simulate`` run and its row.

A run is exactly the command's: the configuration comes from
:func:`hdtorque.config.load_config` with the same ``--set`` items
(:meth:`SweepSpec.set_items`) and is simulated by
:func:`hdtorque.app.scenario.run_scenario` (without a trace), as the command
does. The design (from the nominal model, never from the perturbed plant) is
built once per worker and controller settings and passed to
``build_scenario``, which would build the same one.
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["ROW_FIELDS", "run_chunk", "run_chunk_packed", "run_case", "row_metrics"]

#: Columns of every row, after ``case``, ``controller`` and the swept keys.
ROW_FIELDS = ("diverged", "diverged_at_revolution", "order1_nm", "order2_nm", "order4_nm",
              "imc_order2_nm", "reduction_db", "rho_15", "converged", "wall_s", "error")

_DESIGNS: dict = {}  # per worker process: (controller settings, nominal settings) -> design


def _design(cfg):
    """The configured design (``build_design``), built once per worker and settings."""
    from ..app.scenario import build_design

    key = (cfg.controller, cfg.nominal)
    if key not in _DESIGNS:
        if len(_DESIGNS) > 64:
            _DESIGNS.clear()
        _DESIGNS[key] = build_design(cfg)
    return _DESIGNS[key]


def _config_path(spec):
    """The ``--config`` file, or (on a worker that cannot read it) a copy of its text."""
    import os
    import tempfile
    from pathlib import Path

    if not spec.config_file or os.access(spec.config_file, os.R_OK):
        return spec.config_file
    key = ("config", spec.config_text)
    if key not in _DESIGNS:
        fd, path = tempfile.mkstemp(suffix=".toml", prefix="hdtorque-sweep-")
        os.close(fd)
        Path(path).write_text(spec.config_text)
        _DESIGNS[key] = path
    return _DESIGNS[key]


def row_metrics(revolutions, last: int) -> dict:
    """Mean order-1, -2 and -4 amplitudes (Nm) over the last ``last`` complete revolutions."""
    sel = revolutions[-last:]
    if not sel:
        return {f"order{m}_nm": math.nan for m in (1, 2, 4)}
    return {f"order{m}_nm": float(np.mean([r.order_amplitude_nm[m] for r in sel]))
            for m in (1, 2, 4)}


def _rho_15(design, plant, speed_rps: float) -> float:
    """Condition (15)'s rho at order 2 and the scenario's speed (discrete); NaN if n/a."""
    from ..analysis import condition_15
    from ..errors import HdtorqueError

    if 2.0 not in tuple(float(m) for m in (design.orders or ())):
        return math.nan
    try:
        return float(condition_15(design, plant, speeds_rps=[speed_rps], orders=[2.0]).rho[0, 0])
    except HdtorqueError:
        return math.nan


def _error_row(exc: BaseException) -> dict:
    msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return {"diverged": None, "diverged_at_revolution": None, "order1_nm": math.nan,
            "order2_nm": math.nan, "order4_nm": math.nan, "rho_15": math.nan,
            "converged": False, "error": f"{type(exc).__name__}: {msg}"}


def _time_left(spec, spent, name):
    """Seconds of simulation the case has left (None: no timeout); raises once it has none."""
    from ..errors import SimulationTimeout

    if spec.case_timeout is None:
        return None
    left = spec.case_timeout - spent
    if left <= 0:
        raise SimulationTimeout(f"case ran longer than --case-timeout = {spec.case_timeout:g} s "
                                f"before {name} ran")
    return left


def run_case(spec, case) -> list[dict]:
    """The rows of one case: IMC first, then each learning controller.

    With ``spec.case_timeout`` the case's simulations (the compiled loops of all
    its controllers, one after the other) have that many seconds of wall time:
    each runs with the time the ones before it left (:func:`hdtorque.simulate`'s
    ``time_limit_s``: the loop runs in chunks and the clock is read between
    them). A worker's one-time costs (loading the compiled kernels, building a
    design) do not count. A controller not done in time gets an error row
    (``SimulationTimeout: ...``), as do the ones after it; the rows that
    finished keep their numbers.
    """
    from ..analysis.loop_models import FOURIER_KINDS
    from ..app.preflight import check_scenario_size
    from ..app.scenario import build_scenario, run_scenario, scenario_plant
    from ..config import load_config
    from ..errors import SimulationTimeout

    rows = []
    plant = None  # linearized once per case (the plant is the same for every controller)
    spent = 0.0  # wall time of the case's simulation loops so far, s
    for name in spec.controllers:
        t0 = time.perf_counter()
        row = {"case": case.index, "controller": name, **dict(case.values)}
        try:
            cfg = load_config(_config_path(spec), spec.set_items(case, name))
            check_scenario_size(cfg)  # as `hdtorque simulate` refuses an oversized run
            built = build_scenario(cfg, design=_design(cfg))
            left = _time_left(spec, spent, name)
            try:
                run = run_scenario(built, trace=False, time_limit_s=left)
            except SimulationTimeout as exc:
                spent = math.inf
                raise SimulationTimeout(f"case ran longer than --case-timeout = "
                                        f"{spec.case_timeout:g} s ({name}: {exc})") from None
            res = run.result
            spent += res.wall_s
            resets = int(getattr(res, "supervisor_resets", 0) or 0)  # when the runtime has one
            row.update(row_metrics(run.revolutions, spec.last))
            row.update(diverged=bool(res.diverged),
                       diverged_at_revolution=run.diverged_at_revolution,
                       converged=not res.diverged and resets == 0, error=None)
            row["rho_15"] = math.nan
            if name in FOURIER_KINDS:
                if plant is None:
                    plant = scenario_plant(cfg, built.actuator)
                row["rho_15"] = _rho_15(built.design, plant, cfg.scenario.initial_speed_rps)
        except Exception as exc:  # noqa: BLE001 - a case's failure is its row, the sweep goes on
            row.update(_error_row(exc))
        row["wall_s"] = time.perf_counter() - t0
        rows.append(row)
    imc = rows[0].get("order2_nm", math.nan)
    for row in rows:
        row["imc_order2_nm"] = imc
        o2 = row.get("order2_nm", math.nan)
        with np.errstate(divide="ignore", invalid="ignore"):
            row["reduction_db"] = (float(20.0 * np.log10(o2 / imc))
                                   if o2 == o2 and imc == imc and imc > 0 and o2 > 0
                                   else math.nan)
    return rows


def run_chunk(spec, indices) -> list[dict]:
    """Run the cases ``indices`` of ``spec`` in this process (a Dask task)."""
    import warnings

    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a run's numerical warnings are not a sweep's output
        for case in spec.cases(indices):
            rows.extend(run_case(spec, case))
    return rows


def run_chunk_packed(spec, indices) -> bytes:
    """:func:`run_chunk`'s rows as one pickle (the Dask task of the sweep engine).

    Dask serializes and sizes a returned list of dicts value by value, about
    0.2 ms of CPU per row on the worker and again on the client; one
    ``bytes`` object is one frame.
    """
    import pickle

    return pickle.dumps(run_chunk(spec, indices), protocol=pickle.HIGHEST_PROTOCOL)
