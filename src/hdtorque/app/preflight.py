"""Checks of a configured scenario made before its design and simulation start.

* :func:`check_scenario_size`: the recording buffer the run needs (samples =
  revolutions / speed / dt, see :mod:`hdtorque.sim.limits`), refused before
  anything is designed or allocated;
* :func:`nyquist_warnings`: learned orders whose frequency at the scenario's
  speeds, m |v|, reaches the Nyquist frequency 1 / (2 dt): such an order
  aliases and cannot be learned (the memory forms likewise when a table cell
  is shorter than a sample).
"""

from __future__ import annotations

import math

import numpy as np

from ..controllers import registry
from ..sim.limits import buffer_samples, check_samples

__all__ = ["check_scenario_size", "nyquist_warnings", "scenario_speeds", "scenario_speeds_rps"]



def scenario_speeds(cfg) -> np.ndarray:
    """Speeds the learning meets, rev/s: the initial one, 11 up to twice it (variable-speed),
    or the steps' (speed-steps). The one source of the scenario's speed range."""
    if cfg.scenario.name == "speed-steps":
        return np.unique(np.asarray(cfg.scenario.step_speeds_rps, float))
    v0 = float(cfg.scenario.initial_speed_rps)
    return (np.linspace(v0, 2 * v0, 11) if cfg.scenario.name == "variable-speed"
            else np.array([v0]))


def scenario_speeds_rps(cfg) -> tuple[float, float]:
    """Lowest and highest |motor speed| of the scenario, rev/s (of :func:`scenario_speeds`)."""
    v = scenario_speeds(cfg)
    return float(v.min()), float(v.max())


def check_scenario_size(cfg) -> int:
    """Refuse a scenario whose simulation needs more than :data:`~.limits.MAX_SAMPLES`.

    Parameters
    ----------
    cfg : Config

    Returns
    -------
    int
        Samples of the recording buffer.

    Raises
    ------
    ParameterError
        Too many samples (``scenario.revolutions``, ``scenario.max_revolutions``,
        ``controller.dt``, ``scenario.initial_speed_rps``).

    Examples
    --------
    >>> from hdtorque.config import load_config
    >>> check_scenario_size(load_config(overrides=["scenario.revolutions=1e9"]))
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: scenario.revolutions = 1e+09 at controller.dt = ...
    """
    sc, dt = cfg.scenario, float(cfg.controller.dt)
    if sc.name == "speed-steps":  # each step at its own speed
        what = (f"scenario.step_revolutions = {sc.step_revolutions} over "
                f"{len(sc.step_speeds_rps)} steps at controller.dt = {dt:g} s")
        return check_samples(sum(buffer_samples(float(sc.step_revolutions), 2 * math.pi * v, dt)
                                 for v in sc.step_speeds_rps), what)
    speed = 2 * math.pi * float(sc.initial_speed_rps)
    if sc.name == "variable-speed":
        key, revs, speed = "scenario.max_revolutions", sc.max_revolutions, max(speed, 1e-3)
    else:
        key, revs = "scenario.revolutions", sc.revolutions
    if speed <= 0:
        return 0  # run_scenario refuses a speed that never completes a revolution
    what = (f"{key} = {float(revs):g} at controller.dt = {dt:g} s and "
            f"scenario.initial_speed_rps = {sc.initial_speed_rps:g}")
    return check_samples(buffer_samples(float(revs), speed, dt), what)


def nyquist_warnings(cfg) -> list[str]:
    """One message per learned order at or above the Nyquist frequency at the scenario's speed.

    Returns
    -------
    list of str

    Examples
    --------
    >>> from hdtorque.config import load_config
    >>> nyquist_warnings(load_config())
    []
    >>> nyquist_warnings(load_config(overrides=["controller.orders=[2, 500]"]))
    ... # doctest: +ELLIPSIS
    ['order 500 at 11.4 rps is 5700 Hz, above the Nyquist frequency 4883 Hz ...']
    """
    c = cfg.controller
    dt = float(c.dt)
    nyquist = 0.5 / dt
    _, v = scenario_speeds_rps(cfg)
    out = []
    if c.name in registry.fourier_learners():
        orders = c.pc_orders if c.name == "dob-rlc-pc" else c.orders
        for m in orders:
            f = float(m) * v
            if f >= nyquist:
                out.append(f"order {float(m):g} at {v:g} rps is {f:.4g} Hz, above the Nyquist "
                           f"frequency {nyquist:.4g} Hz of dt = {dt:g} s: it aliases and "
                           f"cannot be learned")
    elif c.name in registry.table_learners():
        cells = int(c.memory_cells)
        if cells * v * dt > 1.0:
            out.append(f"{cells} memory cells at {v:g} rps are shorter than a sample (dt = "
                       f"{dt:g} s): orders above {nyquist / v:.4g} alias and cells are "
                       f"skipped")
    return out
