"""Design every controller of the CLI from :class:`ControllerSettings`.

* ``imc``: IMC alone (section 2.2).
* ``dob-rlc``: the paper's DOB-based repetitive learning, Fourier form,
  eqs. (6), (12)-(17).
* ``dob-rlc-memory``: the same learning law in memory form, eqs. (5)-(6).
* ``rlc-error``: conventional repetitive control learning from the tracking
  error with a gain and a phase lead (refs. [18, 20-24]).
* ``dob-feedback``: a classical DOB in the real-time loop (refs. [6-9]).
* ``dob-afc``: Lu and Lin's DOB-based adaptive feedforward cancellation
  (ref. [5]): cos/sin weights adapted continuously from the DOB output.
* ``dob-rlc-pc``: phase-compensated, speed-scheduled learning over several
  orders (beyond the paper).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import paper
from .dob import DobDesign, design_dob
from .imc import ImcDesign, ImcParams, check_invertible, design_imc
from .program import Controller, ControllerProgram, Schedule, build_program
from .settings import ControllerSettings

__all__ = ["ControllerDesign", "design_controller", "actuator_family", "phase_compensating_gain"]


@dataclasses.dataclass(frozen=True, eq=False)
class ControllerDesign:
    """A designed controller: settings, IMC and DOB realizations, learning-gain table.

    Attributes
    ----------
    settings : ControllerSettings
    imc : ImcDesign
    dob : DobDesign
        Q_do (or, for ``dob-feedback``, the feedback DOB filter) and Q_do P_n^-1.
    gain_speeds : ndarray
        |motor speed| grid of the learning-gain table, rad/s.
    gain : ndarray
        Complex learning gain per (speed, order); 1 for the paper's eq. (14).
    """

    settings: ControllerSettings
    imc: ImcDesign
    dob: DobDesign
    gain_speeds: np.ndarray
    gain: np.ndarray

    @property
    def name(self) -> str:
        """Controller name."""
        return self.settings.name

    @property
    def dt(self) -> float:
        """Sample period, s."""
        return self.settings.dt

    @property
    def orders(self) -> tuple:
        """Learned orders (cycles per motor revolution); empty for non-Fourier kinds."""
        if self.name in ("dob-rlc", "dob-afc"):
            return self.settings.orders
        if self.name == "dob-rlc-pc":
            return self.settings.pc_orders
        return ()

    def program(self) -> ControllerProgram:
        """Kernel program (see :mod:`hdtorque.controllers.layout`)."""
        s = self.settings
        name = s.name
        reals = [self.imc.k, self.imc.model, self.dob.q_do, self.dob.q_do_pinv]
        if name == "imc":
            return build_program(name, reals[:2], s.dt)
        common = {"bound": s.max_feedforward_nm, "leak": s.leak}
        if name in ("dob-rlc", "dob-rlc-pc"):
            map_bins = s.pc_map_bins if name == "dob-rlc-pc" else 0
            lo, hi = (2 * math.pi * s.pc_speed_min_rps, 2 * math.pi * s.pc_speed_max_rps)
            kw = {"orders": self.orders, "gain_speeds": self.gain_speeds,
                  "gain_re": self.gain.real, "gain_im": self.gain.imag,
                  "map_bins": map_bins, "map_range": (lo, hi)}
            if name == "dob-rlc-pc" and s.pc_schedule_forgetting > 0:
                kw["schedule"] = Schedule(forgetting=s.pc_schedule_forgetting,
                                          ridge=s.pc_schedule_ridge,
                                          speed_scale=2 * math.pi * s.pc_schedule_speed_rps,
                                          torque_scale=s.pc_schedule_torque_nm,
                                          speed_filter_s=s.pc_speed_filter_ms * 1e-3)
        elif name == "dob-afc":
            kw = {"orders": self.orders, "gain": s.afc_gain}
        elif name == "dob-rlc-memory":
            kw = {"n_grid": s.memory_cells,
                  "alpha_kernel": alpha_kernel(s.memory_cells, s.memory_alpha,
                                               s.memory_alpha_order)}
        elif name == "rlc-error":
            kw = {"n_grid": s.memory_cells, "gain": s.rlc_gain, "lead_cells": s.rlc_lead_cells,
                  "alpha_kernel": alpha_kernel(s.memory_cells, 0.0, s.rlc_alpha_order)}
        else:  # dob-feedback
            kw = {}
        return build_program(name, reals, s.dt, **common, **kw)

    def controller(self) -> Controller:
        """Runtime controller: ``u = ctrl.step(r, y, q_m)`` once per sample."""
        return Controller(self.program())

    def alpha_response(self, orders) -> np.ndarray:
        """alpha at the given orders (cycles per revolution) for the memory forms; 1 otherwise.

        alpha acts along the stored cycle, so at motor speed v it is the
        frequency response alpha(omega = m v) of eq. (6) (condition (9)).
        """
        s = self.settings
        m = np.asarray(orders, float)
        if s.name == "dob-rlc-memory":
            return alpha_of_order(m, s.memory_cells, s.memory_alpha, s.memory_alpha_order)
        if s.name == "rlc-error":
            return alpha_of_order(m, s.memory_cells, 0.0, s.rlc_alpha_order)
        return np.ones_like(m)


def design_controller(settings: ControllerSettings | None = None, nominal=None,
                      actuator=None) -> ControllerDesign:
    """Design the controller named in ``settings`` on a nominal plant.

    Parameters
    ----------
    settings : ControllerSettings, optional
        All controller parameters; ``settings.name`` selects the controller
        (default: the paper's DOB-RLC).
    nominal : control system or (zeros, poles, gain), optional
        Nominal plant P_n (default eq. (1)), e.g. a model fitted by
        :mod:`hdtorque.ident`.
    actuator : ActuatorParams, optional
        Centre of the uncertainty box of ``dob-rlc-pc``'s robust gains
        (``pc_robust_stiffness``, ``pc_robust_inertia``): the actuator model
        the design assumes; default the built-in actuator, the one P_n of
        eq. (1) describes. The simulated plant may lie anywhere in the box.

    Returns
    -------
    ControllerDesign

    Examples
    --------
    >>> d = design_controller(ControllerSettings(name="dob-rlc"))
    >>> d.orders, d.program().name
    ((2.0,), 'dob-rlc')
    """
    s = settings or ControllerSettings()
    pn = check_invertible(paper.nominal_plant_zpk() if nominal is None else nominal)
    imc = design_imc(ImcParams(wc=s.wc, method=s.method, dt=s.dt), pn)
    cutoff = s.dob_feedback_cutoff_hz if s.name == "dob-feedback" else s.q_do_cutoff_hz
    dob = design_dob(pn, cutoff_hz=cutoff, order=s.q_do_order, dt=s.dt, method=s.method)
    speeds = np.zeros(1)
    nord = len(s.pc_orders if s.name == "dob-rlc-pc" else s.orders)
    gain = np.ones((1, nord), complex)
    design = ControllerDesign(s, imc, dob, speeds, gain)
    if s.name == "dob-rlc-pc":
        speeds = 2 * math.pi * np.linspace(s.pc_speed_min_rps, s.pc_speed_max_rps,
                                           s.pc_speed_points)
        family = None
        if s.pc_robust_stiffness > 0 or s.pc_robust_inertia > 0:
            family = actuator_family(actuator, s.pc_robust_stiffness, s.pc_robust_inertia,
                                     s.pc_robust_points)
        gain = phase_compensating_gain(design, speeds, s.pc_orders, s.pc_gamma,
                                       s.pc_resonance_uncertainty, plants=family)
        design = dataclasses.replace(design, gain_speeds=speeds, gain=gain)
    return design


def alpha_of_order(m, n_cells: int, a: float, m_c: float) -> np.ndarray:
    """Zero-phase alpha of the memory forms at order ``m`` (cycles per revolution).

    ``alpha(m) = [1 - 2a (1 - cos(2 pi m / n))] / (1 + (m / m_c)^4)``; the
    second factor is 1 when ``m_c = 0``. Orders above n/2 alias as on the grid.
    """
    m = np.abs(np.asarray(m, float))
    smooth = 1.0 - 2.0 * a * (1.0 - np.cos(2 * math.pi * m / n_cells))
    if m_c > 0:
        folded = np.minimum(np.mod(m, n_cells), n_cells - np.mod(m, n_cells))
        smooth = smooth / (1.0 + (folded / m_c) ** 4)
    return smooth


def alpha_kernel(n_cells: int, a: float, m_c: float) -> np.ndarray:
    """Circular convolution kernel (length n_cells) whose DFT is :func:`alpha_of_order`."""
    m = np.arange(n_cells)
    return np.real(np.fft.ifft(alpha_of_order(m, n_cells, a, m_c)))


def actuator_family(actuator, stiffness: float, inertia: float, points: int = 3) -> list:
    """Linearized actuators over a box of stiffness and inertia factors.

    Every stiffness (gear and sensor) is scaled by a factor in
    [1 - stiffness, 1 + stiffness] and both inertias by one in
    [1 - inertia, 1 + inertia], ``points`` values each; every plant is
    linearized with the load clamped (the dynamometer) and free (the
    pendulum), since the learning runs on either.

    Returns
    -------
    list of control.StateSpace
    """
    from ..plant.physical import ActuatorParams, PhysicalActuator

    base = actuator or ActuatorParams()
    out = []
    for ks in np.linspace(1 - stiffness, 1 + stiffness, points if stiffness > 0 else 1):
        for js in np.linspace(1 - inertia, 1 + inertia, points if inertia > 0 else 1):
            act = PhysicalActuator(base.scaled(ks, js), load="pendulum")
            out += [act.linearize(load="clamped"), act.linearize(load="pendulum")]
    return out


def phase_compensating_gain(design: ControllerDesign, speeds, orders, gamma,
                            uncertainty: float = 0.0, points: int = 9,
                            plants=None) -> np.ndarray:
    """Learning gain K_m per (speed, order) for the phase-compensated update.

    Without uncertainty, K_m = gamma / G_d,n(j omega_m), G_d,n the discrete
    learning gain of eq. (35) on the nominal plant P_n: the update then
    converges at rate |1 - gamma| per revolution on P_n.

    With ``uncertainty`` u > 0 the natural frequency of P_n's lightly damped
    pair is taken anywhere in [w_r / (1 + u), w_r (1 + u)] (stiffness and
    inertias unknown to within that); K_m then minimises the worst-case
    contraction max_p |1 - K_m G_d,p| over ``points`` plants of that set, and
    gamma scales the result. Where no K_m contracts for the whole set (the
    candidates' phases spread over more than 180 degrees, near the
    resonance), K_m is 0: that order is not learned at that speed rather than
    risk divergence.

    Parameters
    ----------
    speeds : array_like
        Motor speeds, rad/s; omega_m = m x speed.
    orders : sequence of float
        Learned orders.
    gamma : float
        Fraction of the (robust) gain, in (0, 1].
    uncertainty : float
        Relative uncertainty u of the resonance frequency (0: nominal design).
    points : int
        Plants sampled in the uncertainty set.
    plants : list of control systems, optional
        A plant set to be robust to instead (or, with ``uncertainty``, as
        well), e.g. :func:`actuator_family`; the same minimax applies.
    """
    from ..analysis.loops import learning_gain_discrete

    speeds = np.asarray(speeds, float)
    out = np.empty((len(speeds), len(orders)), complex)
    robust = list(plants or [])
    if uncertainty > 0:
        robust += [_scale_resonance(design.imc.nominal, f)
                   for f in np.geomspace(1 / (1 + uncertainty), 1 + uncertainty, points)]
    for j, m in enumerate(orders):
        g_nom = learning_gain_discrete(design, design.imc.nominal, m * speeds)
        if not robust:
            out[:, j] = gamma / g_nom
            continue
        g = np.array([learning_gain_discrete(design, p, m * speeds) for p in robust])
        out[:, j] = gamma * _minimax_gain(g, g_nom)
    return out


def _scale_resonance(nominal, factor: float):
    """P_n with its lightly damped pole pair's natural frequency times ``factor``, same DC gain."""
    z, p, k = nominal
    p = np.asarray(p, complex).copy()
    pairs = np.nonzero(p.imag != 0)[0]
    damping = -p.real / np.abs(p)
    i = pairs[np.argmin(damping[pairs])]
    dc = k * np.prod(-np.asarray(z)) / np.prod(-p) if len(z) else k / np.prod(-p)
    for idx in np.nonzero(np.isclose(p, p[i]) | np.isclose(p, np.conj(p[i])))[0]:
        p[idx] = p[idx] * factor
    k_new = dc * np.prod(-p) / (np.prod(-np.asarray(z)) if len(z) else 1.0)
    return z, p, float(np.real(k_new))


def _minimax_gain(g, g_nom):
    """Per column: K minimising max_p |1 - K g[p]| (grid over phase and magnitude of K g_nom).

    Returns 0 where even the best K does not contract (worst case >= 1).
    """
    phases = np.linspace(-np.pi, np.pi, 181)
    mags = np.geomspace(0.002, 2.0, 100)
    cand = (mags[:, None] * np.exp(1j * phases)[None, :]).ravel()  # K * g_nom
    out = np.zeros(g.shape[1], complex)
    for i in range(g.shape[1]):
        ratio = g[:, i] / g_nom[i]                      # G_p / G_n
        worst = np.max(np.abs(1 - cand[:, None] * ratio[None, :]), axis=1)
        best = int(np.argmin(worst))
        if worst[best] < 1.0:
            out[i] = cand[best] / g_nom[i]
    return out
