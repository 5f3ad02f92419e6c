"""The largest IMC bandwidth for which condition (8) holds on every plant of a set.

The paper's ``wc = 2 pi 40`` rad/s (eq. (4)) is chosen for its actuator; on a
box of actuators (stiffness and inertia tolerances, payloads) the IMC loop
of one of them can be unstable with it (eq. (8) fails on the clamped plant
with stiffness -20 % and inertias +30 %). :func:`robust_imc_bandwidth`
returns the largest ``wc`` for which, on every plant of the set, the
continuous roots of eq. (8) lie in the open left half-plane and every pole
of the runtime's discrete loop (:func:`~hdtorque.analysis.condition_8.condition_8`)
has a radius of at most ``1 - margin``.

Nothing here reads a configuration: :mod:`hdtorque.app.design` maps one to
the plant set.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import paper
from .._validate import in_range, positive
from ..controllers.imc import ImcParams, design_imc
from ..errors import DesignError, ParameterError
from .condition_8 import (
    Condition8Result,
    condition_8_realized,
    imc_feedback_ss,
    plant_realizations,
)
from .loop_models import PlantCase, plant_cases, plant_zpk

__all__ = ["RobustBandwidth", "robust_imc_bandwidth", "DEFAULT_MARGIN"]

#: Default stability margin of the discrete poles: every radius at most 1 - 0.001.
DEFAULT_MARGIN = 0.001


@dataclasses.dataclass(frozen=True, eq=False)
class RobustBandwidth:
    """The robust IMC bandwidth over a plant set.

    Attributes
    ----------
    wc : float
        Largest wc found, rad/s, for which eq. (8) holds with the margin on every plant
        (the top of the lowest passing band, see :func:`robust_imc_bandwidth`).
    margin : float
        Every discrete closed-loop pole radius is at most ``1 - margin`` at ``wc``.
    plant : PlantCase
        The binding plant: the one that fails first just above ``wc`` (at the top
        of the range, the plant with the largest pole radius at ``wc``).
    at_wc : Condition8Result
        Condition (8) of the binding plant at ``wc``.
    above : Condition8Result or None
        Condition (8) of the binding plant at ``wc_fail`` (None at the top of the range).
    wc_fail : float or None
        Smallest wc above ``wc`` found to fail, rad/s (bisection bracket: ``wc_fail / wc - 1``
        below the tolerance); None when ``wc`` is the top of the searched range.
    plants : tuple of PlantCase
        The plant set.
    wc_range : (float, float)
        Searched range, rad/s.
    """

    wc: float
    margin: float
    plant: PlantCase
    at_wc: Condition8Result
    above: Condition8Result | None
    wc_fail: float | None
    plants: tuple
    wc_range: tuple

    @property
    def wc_hz(self) -> float:
        """wc / (2 pi), Hz."""
        return self.wc / (2 * math.pi)

    def to_dict(self, nominal_wc: float) -> dict:
        """The JSON of ``hdtorque design imc --json``.

        Parameters
        ----------
        nominal_wc : float
            The configured (default: the paper's) wc, rad/s.
        """
        return {"wc_rad_s": float(self.wc), "wc_hz": float(self.wc_hz),
                "nominal_wc_rad_s": float(nominal_wc),
                "worst_plant": {f"plant.{k}": float(v) for k, v in self.plant.varied.items()},
                "margin": float(self.margin)}


def _verdicts(design, parts, margin):
    """Condition (8) on every plant (realized once) and whether it holds with the margin."""
    css = imc_feedback_ss(design)
    out = [condition_8_realized(design, pss, pd, label, css) for label, pss, pd in parts]
    ok = [r.holds and r.max_pole_radius <= 1.0 - margin for r in out]
    return out, ok


def _badness(res: Condition8Result):
    """Order of 'least stable' among plants: continuous failure first, then the radius."""
    return (not res.holds, res.max_pole_radius, res.max_real_part)


def robust_imc_bandwidth(plants=None, *, nominal=None, actuator=None, dt: float = paper.TS,
                         method: str = "tustin", margin: float = DEFAULT_MARGIN,
                         wc_range=None, points: int = 64, rtol: float = 1e-4
                         ) -> RobustBandwidth:
    """Largest wc of Q_im (eq. (4)) for which condition (8) holds on every plant of a set.

    Parameters
    ----------
    plants : see :func:`~hdtorque.analysis.loop_models.plant_cases`
        One plant, a list, or ActuatorParams ranges ``{field: (lo, hi, n)}``
        around ``actuator`` (``stiffness_scale`` and ``inertia_scale`` scale
        every stiffness and both inertias); default the linearization of ``actuator``.
    nominal : control system or (zeros, poles, gain), optional
        P_n the IMC is designed on (default eq. (1)).
    actuator : PhysicalActuator, optional
        Load, speed and base parameters of the plants (use ``load="constant-speed"``
        for the clamped plant the torque loop is judged on).
    dt : float
        Sample period, s.
    method : str
        Discretization of Q_im P_n^-1 and P_n (as :class:`~hdtorque.controllers.imc.ImcParams`).
    margin : float
        Every discrete closed-loop pole radius must be at most ``1 - margin``, in [0, 1).
    wc_range : (float, float), optional
        Searched range, rad/s; default 2 pi x 1 Hz to 0.999 x the Nyquist bound pi / dt.
    points : int
        Points of the geometric scan over the range (>= 2).
    rtol : float
        Relative width of the final bisection bracket.

    Returns
    -------
    RobustBandwidth

    Raises
    ------
    DesignError
        When no wc of the range meets the condition on every plant.

    Notes
    -----
    The search scans wc upwards over ``points`` geometric values of the range,
    stops at the first value that fails after one that passed, and bisects
    between the two: the result is the top of the *lowest* band of wc in
    which every plant passes, so every wc from the bottom of that band up to
    the result passes (to the scan's resolution). On the paper's actuator a
    second band can pass again near the Nyquist frequency (on the stiffness
    / inertia box: 1.5e4 rad/s, an IMC that inverts P_n's 171 Hz electronics
    exactly); it is not returned, since nothing between it and the lowest
    band is stable. The margin is on the runtime's discrete loop (Tustin IMC,
    ZOH-sampled plant): a pole radius 1 - margin is a continuous decay rate of
    ``-ln(1 - margin) / dt`` (9.8 rad/s for the defaults), so very low wc fail
    it too (Q_im's own poles at -wc).

    Examples
    --------
    >>> from hdtorque.plant.physical import PhysicalActuator
    >>> corner = {"stiffness_scale": (0.8, 0.8, 1), "inertia_scale": (1.3, 1.3, 1)}
    >>> rb = robust_imc_bandwidth(corner, actuator=PhysicalActuator(load="constant-speed"),
    ...                           rtol=1e-3)
    >>> round(rb.wc_hz, 1), rb.at_wc.max_pole_radius <= 1 - rb.margin
    (25.9, True)
    """
    margin = in_range("margin", margin, 0.0, 1.0, hi_open=True)
    positive("dt", dt, "s")
    if isinstance(points, bool) or int(points) != points or points < 2:
        raise ParameterError(f"points must be an integer >= 2, got {points!r}")
    positive("rtol", rtol)
    top = 0.999 * math.pi / dt
    lo, hi = wc_range if wc_range is not None else (2 * math.pi * 1.0, top)
    lo, hi = positive("wc_range low", lo, "rad/s"), positive("wc_range high", hi, "rad/s")
    if not lo < hi <= math.pi / dt:
        raise ParameterError(f"wc_range must be lo < hi <= pi / dt = {math.pi / dt:.6g} rad/s, "
                             f"got ({lo!r}, {hi!r})")
    cases = tuple(dataclasses.replace(c, sys=plant_zpk(c.sys))
                  for c in plant_cases(plants, actuator=actuator))
    parts = [(c.label, *plant_realizations(c.sys, dt)) for c in cases]

    def design(wc):
        return design_imc(ImcParams(wc=float(wc), method=method, dt=dt), nominal)

    grid = np.geomspace(lo, hi, int(points))
    first = None  # condition (8) at the scan's first point (the message when nothing passes)
    i = None  # last passing point of the lowest passing band
    res_b = None
    for j, wc in enumerate(grid):
        res, ok = _verdicts(design(wc), parts, margin)
        first = res if first is None else first
        if all(ok):
            i = j
        elif i is not None:
            res_b = res
            break
    if i is None:
        worst = max(range(len(cases)), key=lambda k: _badness(first[k]))
        raise DesignError(
            f"no wc in {lo:.4g}-{hi:.4g} rad/s gives condition (8) with every discrete pole "
            f"radius <= 1 - {margin:g} on all {len(cases)} plants (e.g. {cases[worst].label}: "
            f"radius {first[worst].max_pole_radius:.6f} at {lo:.4g} rad/s)")
    if res_b is None:  # passes up to the top of the range
        res, _ = _verdicts(design(grid[i]), parts, margin)
        k = max(range(len(cases)), key=lambda j: _badness(res[j]))
        return RobustBandwidth(float(grid[i]), margin, cases[k], res[k], None, None, cases,
                               (lo, hi))
    a, b = float(grid[i]), float(grid[i + 1])
    while b / a - 1.0 > rtol:
        mid = math.sqrt(a * b)
        res, ok = _verdicts(design(mid), parts, margin)
        if all(ok):
            a = mid
        else:
            b, res_b = mid, res
    k = max(range(len(cases)), key=lambda j: _badness(res_b[j]))
    at_a = condition_8_realized(design(a), *parts[k][1:], parts[k][0])
    return RobustBandwidth(a, margin, cases[k], at_a, res_b[k], b, cases, (lo, hi))
