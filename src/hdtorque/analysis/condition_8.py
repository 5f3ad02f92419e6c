"""Condition (8) of the paper: stability of the IMC loop on the actual plant.

See :mod:`hdtorque.analysis.stability` for the overview; the plants and the
loop's frequency responses are in :mod:`hdtorque.analysis.loop_models`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import DesignError, ParameterError
from ..lti.realize import continuous_ss, is_state_space
from .formatting import complex_pairs, format_complex
from .loop_models import discrete_plant, imc_of, plant_cases, plant_zpk

__all__ = ["Condition8Result", "condition_8", "condition_8_realized", "plant_realizations",
           "imc_feedback_ss"]


@dataclasses.dataclass(frozen=True, eq=False)
class Condition8Result:
    """Condition (8): stability of the IMC loop on the actual plant.

    Attributes
    ----------
    roots : ndarray of complex
        Roots of ``1 + Q_im (P P_n^-1 - 1) = 0`` after clearing denominators
        (the closed-loop poles of the IMC loop), rad/s.
    holds : bool
        All roots in the open left half-plane.
    discrete_poles : ndarray of complex
        Poles of the runtime's discrete loop (K, internal model, ZOH-sampled P).
    holds_discrete : bool
        All discrete poles strictly inside the unit circle.
    max_real_part : float
        Largest real part of ``roots``, rad/s.
    max_pole_radius : float
        Largest ``|z|`` of ``discrete_poles``.
    max_root_shift : float
        Largest distance, rad/s, between a continuous root s and the nearest
        discrete pole mapped back by ``log(z)/dt``: how much the runtime's loop
        differs from the continuous one. Multiple roots are ill-conditioned:
        with P = P_n, Q_im's four-fold pole at -wc splits by ~80 rad/s between
        the Tustin controller and the ZOH plant while both loops stay stable.
    plant : str
        Plant label.
    """

    roots: np.ndarray
    holds: bool
    discrete_poles: np.ndarray
    holds_discrete: bool
    max_real_part: float
    max_pole_radius: float
    max_root_shift: float
    plant: str = "P"

    @property
    def offending_roots(self) -> np.ndarray:
        """Roots with real part >= 0, rad/s."""
        return self.roots[self.roots.real >= 0]

    def message(self) -> str:
        """One-line verdict."""
        if self.holds and self.holds_discrete:
            return (f"condition (8) holds on {self.plant}: IMC loop stable (largest real part "
                    f"{self.max_real_part:.4g} rad/s, discrete radius {self.max_pole_radius:.6f})")
        bad = ", ".join(format_complex(r) for r in self.offending_roots) or "none"
        return (f"condition (8) FAILS on {self.plant}: roots {bad} rad/s in the closed right "
                f"half-plane; discrete pole radius {self.max_pole_radius:.6f}")

    def to_dict(self) -> dict:
        """JSON form; complex numbers as [re, im] pairs."""
        return {"holds": bool(self.holds), "roots": complex_pairs(self.roots),
                "offending_roots": complex_pairs(self.offending_roots),
                "max_real_part": self.max_real_part,
                "holds_discrete": bool(self.holds_discrete),
                "discrete_poles": complex_pairs(self.discrete_poles),
                "max_pole_radius": self.max_pole_radius,
                "max_root_shift": self.max_root_shift, "plant": self.plant}


def _imc_feedback_zpk(design):
    """C = Q_im P_n^-1 / (1 - Q_im) as zeros, poles, gain (minimal: IMC as unity feedback)."""
    qz, qp, qk = imc_of(design).q_im_zpk()
    qss = continuous_ss((qz, qp, qk), name="Q_im")
    dq = float(qss.D[0, 0])
    if abs(1.0 - dq) < 1e-12:
        raise DesignError("Q_im(inf) = 1: 1 - Q_im is strictly proper and IMC is not a "
                          "proper feedback")
    zeros_1mq = np.linalg.eigvals(qss.A + qss.B @ qss.C / (1.0 - dq))
    nz, npol, nk = imc_of(design).nominal
    zeros = np.concatenate([np.asarray(qz, complex), np.asarray(npol, complex)])
    poles = np.concatenate([zeros_1mq, np.asarray(nz, complex)])
    return zeros, poles, qk / (nk * (1.0 - dq))


def _feedback_a(a1, b1, c1, d1, a2, b2, c2, d2):
    """A of the loop u1 = y2 + r, u2 = -y1 (system 1 forward, system 2 in feedback)."""
    n1, n2 = a1.shape[0], a2.shape[0]
    b1 = b1.reshape(n1, 1)
    b2 = b2.reshape(n2, 1)
    c1 = c1.reshape(1, n1)
    c2 = c2.reshape(1, n2)
    g = 1.0 / (1.0 + float(d1) * float(d2))
    # u1 = g (c2 x2 - d2 c1 x1); y1 = c1 x1 + d1 u1
    u1 = g * np.hstack([-float(d2) * c1, c2])
    y1 = np.hstack([c1, np.zeros((1, n2))]) + float(d1) * u1
    a = np.zeros((n1 + n2, n1 + n2))
    a[:n1, :n1] = a1
    a[n1:, n1:] = a2
    a[:n1, :] += b1 @ u1
    a[n1:, :] += b2 @ (-y1)
    return a


def _runtime_loop_a(design, pd):
    """A of the runtime's discrete IMC loop: K, internal model M, sampled plant P_d."""
    k, m = imc_of(design).k, imc_of(design).model
    nk, nm, npl = k.order, m.order, pd.order
    n = nk + nm + npl
    ck = np.zeros(n)
    ck[:nk] = k.C
    cm = np.zeros(n)
    cm[nk:nk + nm] = m.C
    cp = np.zeros(n)
    cp[nk + nm:] = pd.C
    # e_in = r - y + y_m, y = cp x + Dp u_fb, y_m = cm x + Dm u_fb, u_fb = ck x + Dk e_in
    g = 1.0 / (1.0 + k.D * pd.D - k.D * m.D)
    u_fb = g * (ck + k.D * (cm - cp))
    e_in = -cp - pd.D * u_fb + cm + m.D * u_fb
    a = np.zeros((n, n))
    a[:nk, :nk] = k.A
    a[nk:nk + nm, nk:nk + nm] = m.A
    a[nk + nm:, nk + nm:] = pd.A
    a[:nk, :] += np.outer(k.B, e_in)
    a[nk:nk + nm, :] += np.outer(m.B, u_fb)
    a[nk + nm:, :] += np.outer(pd.B, u_fb)
    return a


def condition_8(design, plant=None, *, actuator=None, plant_method: str = "zoh"
                ) -> Condition8Result:
    """Condition (8): roots of ``1 + Q_im (P P_n^-1 - 1) = 0``, continuous and discrete.

    Parameters
    ----------
    design : ControllerDesign or ImcDesign
        Gives Q_im, P_n and the runtime's IMC realizations.
    plant : control system or (zeros, poles, gain), optional
        Actual plant P (default: the linearization of ``actuator``, :func:`linearized_plant`).
    actuator : PhysicalActuator, optional
        Actuator (parameters, load, initial speed) whose linearization is the
        default plant and the base of ActuatorParams plants (default: the paper's
        actuator on the pendulum at its initial speed).
    plant_method : str
        Sampling of P for the discrete loop (``"zoh"``: a D/A-driven plant).

    Returns
    -------
    Condition8Result

    Notes
    -----
    Eq. (8) times ``(1 - Q_im) P`` is ``1 + Q_im (P P_n^-1 - 1) = 0``, the
    characteristic equation of the IMC loop of eq. (3). Its roots are computed
    as the eigenvalues of the unity-feedback loop of balanced realizations of P
    and ``C = Q_im P_n^-1 / (1 - Q_im)`` (never from the raw polynomial, whose
    coefficients reach 1e20). Clearing denominators keeps a pole of P that C
    cancels as a root, as it must: a cancelled unstable pole is an unstable
    loop. The discrete loop is the runtime's: ``design.imc.k``,
    ``design.imc.model`` and P sampled with ``plant_method``; its poles include
    the internal model's own (stable) modes.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> c8 = condition_8(design_controller(), 1.5 * paper.nominal_plant())
    >>> c8.holds, c8.holds_discrete, len(c8.roots)
    (True, True, 8)
    """
    case = plant_cases(plant, actuator=actuator)
    if len(case) != 1:
        raise ParameterError("condition_8 takes one plant; use stability_report for a set")
    case = case[0]
    pss, pd = plant_realizations(case.sys, design.dt, plant_method)
    return condition_8_realized(design, pss, pd, case.label)


def plant_realizations(plant, dt: float, plant_method: str = "zoh"):
    """The continuous and the sampled realization of P that :func:`condition_8` uses.

    Computed once per plant, they serve many designs (:mod:`.robust_imc`'s search over wc).
    """
    pz = plant_zpk(plant)
    pss = continuous_ss(plant if is_state_space(plant) else pz, name="P")
    return pss, discrete_plant(pz, dt, plant_method)


def condition_8_realized(design, pss, pd, label: str = "P", css=None) -> Condition8Result:
    """:func:`condition_8` on the realizations of :func:`plant_realizations`.

    ``css`` is the continuous feedback C = Q_im P_n^-1 / (1 - Q_im) of ``design``
    (computed when not given; :func:`imc_feedback_ss`).
    """
    dt = design.dt
    css = imc_feedback_ss(design) if css is None else css
    a = _feedback_a(pss.A, pss.B, pss.C, pss.D[0, 0], css.A, css.B, css.C, css.D[0, 0])
    roots = np.sort_complex(np.linalg.eigvals(a))
    zpoles = np.linalg.eigvals(_runtime_loop_a(design, pd))
    zpoles = zpoles[np.argsort(-np.abs(zpoles))]
    with np.errstate(divide="ignore"):
        s_eq = np.log(zpoles.astype(complex)) / dt
    shift = float(max((np.min(np.abs(s_eq - r)) for r in roots), default=0.0))
    max_re = float(np.max(roots.real)) if roots.size else -math.inf
    radius = float(np.max(np.abs(zpoles))) if zpoles.size else 0.0
    return Condition8Result(roots, bool(max_re < 0), zpoles, bool(radius < 1.0), max_re, radius,
                            shift, label)


def imc_feedback_ss(design):
    """C = Q_im P_n^-1 / (1 - Q_im) of a design, balanced continuous state space."""
    return continuous_ss(_imc_feedback_zpk(design), name="C")
