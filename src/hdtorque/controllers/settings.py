"""Every controller's parameters in one frozen record: the ``[controller]`` section.

Each controller reads the fields it needs; one configuration file therefore
describes every controller of the paper and its baselines side by side.
"""

from __future__ import annotations

import dataclasses
import math

from .. import paper
from .._fields import Documented
from .._fields import documented as _f
from .._validate import below_nyquist, in_range, nonnegative, positive
from ..errors import ParameterError
from ..lti.realize import METHODS
from .imc import DEFAULT_WC
from .layout import KIND_NAMES

__all__ = ["ControllerSettings", "CONTROLLER_NAMES"]

CONTROLLER_NAMES = tuple(KIND_NAMES)



@dataclasses.dataclass(frozen=True, kw_only=True)
class ControllerSettings(Documented):
    """Parameters of IMC, DOB-RLC (both forms) and the baselines (SI units).

    Examples
    --------
    >>> ControllerSettings(q_do_cutoff_hz=6000.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: q_do_cutoff_hz must be below the Nyquist frequency ...
    """

    name: str = _f("dob-rlc", "-", "controller: " + ", ".join(KIND_NAMES))
    dt: float = _f(paper.TS, "s", "sample period (paper: 0.1024 ms)")
    wc: float = _f(DEFAULT_WC, "rad/s", "IMC pole of Q_im = wc^4/(s+wc)^4, eq. (4)")
    method: str = _f("tustin", "-", "discretization of the controller: tustin, zoh, matched")
    q_do_order: int = _f(paper.Q_DO_ORDER, "-", "order of the Butterworth Q_do (paper: 4)")
    q_do_cutoff_hz: float = _f(paper.Q_DO_CUTOFF_HZ, "Hz", "cutoff of Q_do (paper: 180 Hz)")
    orders: tuple = _f((2.0,), "cycles/rev", "learned orders of the Fourier forms (paper: [2])")
    memory_cells: int = _f(64, "-", "memory forms: table cells per motor revolution")
    memory_alpha: float = _f(0.0, "-", "memory form: alpha's [a, 1-2a, a] smoothing along the "
                                       "cycle, a in [0, 0.25] (0: none)")
    memory_alpha_order: float = _f(8.0, "cycles/rev",
                                   "memory form: cutoff of alpha, 1/(1+(m/m_c)^4) over order m "
                                   "(0: no cutoff; with memory_alpha = 0 that is alpha = 1)")
    leak: float = _f(0.0, "-", "leakage of the learned state per revolution (0: none)")
    max_feedforward_nm: float = _f(40.0, "Nm", "bound of each learned component (anti-windup "
                                               "for a stuck sensor or a broken loop)")
    rlc_gain: float = _f(0.1, "-", "rlc-error: learning gain on the tracking error (tuned "
                                     "for 11.4 rps: rho = 0.76 at order 2)")
    rlc_lead_cells: int = _f(2, "cells", "rlc-error: phase lead along the rotation, memory "
                                                "cells")
    rlc_alpha_order: float = _f(4.0, "cycles/rev", "rlc-error: cutoff of its alpha low-pass "
                                                   "(as memory_alpha_order)")
    afc_gain: float = _f(40.0, "1/s", "dob-afc: adaptation gain of the cos/sin weights")
    dob_feedback_cutoff_hz: float = _f(180.0, "Hz", "dob-feedback: cutoff of the feedback DOB's "
                                                    "Butterworth Q (default: the paper's Q_do)")
    pc_gamma: float = _f(1.0, "-", "dob-rlc-pc: fraction gamma of the (robust) inverse "
                                   "learning gain, in (0, 1]")
    pc_resonance_uncertainty: float = _f(0.0, "-", "dob-rlc-pc: relative uncertainty of P_n's "
                                                   "resonance frequency the gains are made "
                                                   "robust to (0: nominal inverse)")
    pc_robust_stiffness: float = _f(0.0, "-", "dob-rlc-pc: relative stiffness uncertainty of "
                                    "the actuator model the gains are made robust to (0: none)")
    pc_robust_inertia: float = _f(0.0, "-", "dob-rlc-pc: relative inertia uncertainty of the "
                                  "actuator model the gains are made robust to (0: none)")
    pc_robust_points: int = _f(3, "-", "dob-rlc-pc: plants per uncertain parameter in the "
                               "robust design's grid")
    pc_orders: tuple = _f((1.0, 2.0, 4.0), "cycles/rev", "dob-rlc-pc: learned orders")
    pc_speed_min_rps: float = _f(1.0, "rev/s", "dob-rlc-pc: lowest speed of the gain table/map")
    pc_speed_max_rps: float = _f(80.0, "rev/s", "dob-rlc-pc: highest speed of the gain table/map")
    pc_speed_points: int = _f(80, "-", "dob-rlc-pc: speed points of the gain table")
    pc_map_bins: int = _f(40, "-", "dob-rlc-pc: speed bins of the learned-weight map (0: off)")
    pc_schedule_forgetting: float = _f(0.8, "-", "dob-rlc-pc: forgetting factor per revolution "
                                       "of the speed/torque slopes' least squares (0: weights "
                                       "not scheduled)")
    pc_schedule_ridge: float = _f(3e-4, "-", "dob-rlc-pc: ridge of the slopes' least squares "
                                  "(feature units squared)")
    pc_schedule_speed_rps: float = _f(10.0, "rev/s", "dob-rlc-pc: speed that is one unit of "
                                      "the speed feature (0: no speed slope)")
    pc_schedule_torque_nm: float = _f(10.0, "Nm", "dob-rlc-pc: torque that is one unit of "
                                      "the torque feature (0: no torque slope)")
    pc_speed_filter_ms: float = _f(5.0, "ms", "dob-rlc-pc: time constant of the low-passed "
                                   "speed the schedule reads")

    def __post_init__(self):
        if self.name not in KIND_NAMES:
            raise ParameterError(f"controller name must be one of {', '.join(KIND_NAMES)}, "
                                 f"got {self.name!r}")
        positive("dt", self.dt, "s")
        positive("wc", self.wc, "rad/s")
        below_nyquist("wc/(2 pi)", self.wc / (2 * math.pi), self.dt)
        if self.method not in METHODS:
            raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {self.method!r}")
        _integer("q_do_order", self.q_do_order, 1, 12)
        below_nyquist("q_do_cutoff_hz", self.q_do_cutoff_hz, self.dt)
        below_nyquist("dob_feedback_cutoff_hz", self.dob_feedback_cutoff_hz, self.dt)
        for name in ("orders", "pc_orders"):
            v = getattr(self, name)
            if not isinstance(v, tuple | list) or len(v) == 0:
                raise ParameterError(f"{name} must be a non-empty list of orders, got {v!r}")
            vals = tuple(positive(name, x, "cycles/rev") for x in v)
            object.__setattr__(self, name, vals)
        _integer("memory_cells", self.memory_cells, 8, 1 << 16)
        in_range("memory_alpha", self.memory_alpha, 0.0, 0.25)
        nonnegative("memory_alpha_order", self.memory_alpha_order, "cycles/rev")
        nonnegative("rlc_alpha_order", self.rlc_alpha_order, "cycles/rev")
        in_range("leak", self.leak, 0.0, 1.0, hi_open=True)
        positive("rlc_gain", self.rlc_gain)
        positive("max_feedforward_nm", self.max_feedforward_nm, "Nm")
        _integer("rlc_lead_cells", self.rlc_lead_cells, 0, self.memory_cells - 1)
        nonnegative("afc_gain", self.afc_gain, "1/s")
        in_range("pc_gamma", self.pc_gamma, 0.0, 1.0, "", lo_open=True)
        in_range("pc_resonance_uncertainty", self.pc_resonance_uncertainty, 0.0, 2.0)
        in_range("pc_robust_stiffness", self.pc_robust_stiffness, 0.0, 0.9)
        in_range("pc_robust_inertia", self.pc_robust_inertia, 0.0, 0.9)
        _integer("pc_robust_points", self.pc_robust_points, 2, 15)
        positive("pc_speed_min_rps", self.pc_speed_min_rps, "rev/s")
        positive("pc_speed_max_rps", self.pc_speed_max_rps, "rev/s")
        if self.pc_speed_max_rps <= self.pc_speed_min_rps:
            raise ParameterError(f"pc_speed_max_rps must be > pc_speed_min_rps = "
                                 f"{self.pc_speed_min_rps} rev/s, got {self.pc_speed_max_rps}")
        _integer("pc_speed_points", self.pc_speed_points, 2, 10000)
        _integer("pc_map_bins", self.pc_map_bins, 0, 10000)
        in_range("pc_schedule_forgetting", self.pc_schedule_forgetting, 0.0, 1.0)
        positive("pc_schedule_ridge", self.pc_schedule_ridge)
        nonnegative("pc_schedule_speed_rps", self.pc_schedule_speed_rps, "rev/s")
        nonnegative("pc_schedule_torque_nm", self.pc_schedule_torque_nm, "Nm")
        nonnegative("pc_speed_filter_ms", self.pc_speed_filter_ms, "ms")



def _integer(name, value, lo, hi):
    if isinstance(value, bool) or not float(value).is_integer():
        raise ParameterError(f"{name} must be an integer, got {value!r}")
    if not lo <= value <= hi:
        raise ParameterError(f"{name} must be in [{lo}, {hi}], got {value!r}")
