"""IMC torque controller of section 2.2 (Fig. 2, eqs. (3)-(4))."""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

from .. import paper
from ..errors import DesignError
from ..lti.realize import METHODS, DiscreteLTI, as_zpk, discretize, zpk_inverse, zpk_product
from .params import BelowNyquist, IfGiven, OneOf, Positive, param, validate
from .program import Controller, ControllerProgram, build_program

if TYPE_CHECKING:
    import control

__all__ = ["DEFAULT_WC", "ImcParams", "ImcDesign", "design_imc", "check_invertible",
           "DT_RULES", "WC_RULES"]

#: Default closed-loop pole of Q_im, rad/s (2 pi x 40 Hz). Chosen for the
#: paper's actuator: above the 32.6 Hz resonance, so IMC damps it and tracks
#: the 0.18 Hz gravity reference with negligible lag, yet low enough that the
#: loop stays stable with the physical model's mismatch (lighter load,
#: stiffening gear) and that the order-2 ripple (23 Hz at 11.4 rps) is only
#: partly rejected, which is what the paper's Figs. 5-7 show for IMC alone.
DEFAULT_WC = 2 * math.pi * 40.0
#: Constraints of the sample period (shared by every parameter record holding one).
DT_RULES = (Positive(),)
#: Constraints of the IMC pole: > 0 and wc / (2 pi) below the Nyquist frequency.
WC_RULES = (Positive(), BelowNyquist(1 / (2 * math.pi), "wc/(2 pi)"))


@dataclasses.dataclass(frozen=True, kw_only=True)
class ImcParams:
    """Parameters of the IMC torque controller.

    Parameters
    ----------
    wc : float
        Pole of Q_im(s) = wc^4/(s+wc)^4, eq. (4), rad/s (> 0, below Nyquist).
    method : {"tustin", "zoh", "matched"}
        Discretization of Q_im P_n^-1 and of the internal model P_n.
    prewarp_hz : float, optional
        Tustin prewarp frequency, Hz.
    dt : float
        Sample period, s (default 0.1024 ms, section 2.1).

    Examples
    --------
    >>> ImcParams(wc=-3.0)
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: wc must be > 0 rad/s, got -3.0
    """

    dt: float = param(paper.TS, "s", "sample period", *DT_RULES)
    wc: float = param(DEFAULT_WC, "rad/s", "pole of Q_im, eq. (4)", *WC_RULES)
    method: str = param("tustin", "-", "discretization", OneOf(METHODS + ("bilinear",)))
    prewarp_hz: float | None = param(None, "Hz", "Tustin prewarp frequency",
                                     IfGiven(BelowNyquist()))

    __post_init__ = validate


def check_invertible(plant, *, name: str = "nominal plant", max_relative_degree: int = 4):
    """Zeros, poles, gain of ``plant`` if IMC can invert it; else a :class:`DesignError`.

    IMC needs Q_im P_n^-1 stable and proper: P_n stable, minimum phase, and of
    relative degree at most Q_im's order (4).
    """
    z, p, k = as_zpk(plant, name=name)
    if k == 0:
        raise DesignError(f"{name} has zero gain and cannot be inverted")
    if np.any(p.real >= 0):
        bad = ", ".join(f"{x:.4g}" for x in p[p.real >= 0])
        raise DesignError(f"{name} is unstable (poles {bad} rad/s): IMC cannot invert it")
    if np.any(z.real >= 0):
        bad = ", ".join(f"{x:.4g}" for x in z[z.real >= 0])
        raise DesignError(f"{name} is non-minimum-phase (zeros {bad} rad/s): "
                          "IMC cannot invert it")
    if len(p) - len(z) > max_relative_degree:
        raise DesignError(f"{name} has relative degree {len(p) - len(z)} > "
                          f"{max_relative_degree}: Q_im P_n^-1 would be improper")
    return z, p, k


@dataclasses.dataclass(frozen=True, eq=False)
class ImcDesign:
    """A designed IMC controller: numbers only.

    Attributes
    ----------
    params : ImcParams
    nominal : tuple
        Zeros, poles, gain of P_n.
    controller_zpk : tuple
        Zeros, poles, gain of Q_im P_n^-1.
    k : DiscreteLTI
        Discrete Q_im P_n^-1.
    model : DiscreteLTI
        Discrete internal model P_n.
    """

    params: ImcParams
    nominal: tuple
    controller_zpk: tuple
    k: DiscreteLTI
    model: DiscreteLTI

    @property
    def dt(self) -> float:
        """Sample period, s."""
        return self.params.dt

    @property
    def q_im(self) -> control.TransferFunction:
        """Continuous Q_im(s), eq. (4)."""
        return paper.q_im(self.params.wc)

    def q_im_zpk(self):
        """Zeros, poles and gain of Q_im."""
        return paper.q_im_zpk(self.params.wc)

    def program(self) -> ControllerProgram:
        """Kernel program of IMC alone."""
        return build_program("imc", [self.k, self.model], self.dt)

    def controller(self) -> Controller:
        """A runtime controller with ``step(r, y, q_m)``."""
        return Controller(self.program())


def design_imc(params: ImcParams = ImcParams(), nominal=None) -> ImcDesign:
    """Design the IMC torque controller of Fig. 2 on a nominal plant.

    Parameters
    ----------
    params : ImcParams
        wc, discretization, dt.
    nominal : control system or (zeros, poles, gain), optional
        Nominal plant P_n; default the paper's eq. (1).

    Returns
    -------
    ImcDesign

    Raises
    ------
    DesignError
        If P_n is unstable, non-minimum-phase or of relative degree > 4.

    Notes
    -----
    ``u_fb = Q_im P_n^-1 [r - (y - P_n u_fb)]``; with P = P_n the loop gives
    ``y = Q_im r``, eq. (3). The feedback ``(1 - Q_im)^-1 Q_im P_n^-1`` has an
    integrator, so constant input disturbances leave no steady-state error.

    Examples
    --------
    >>> d = design_imc(ImcParams(wc=500.0))
    >>> d.k.order, d.model.order
    (4, 4)
    """
    pn = check_invertible(paper.nominal_plant_zpk() if nominal is None else nominal)
    kz = zpk_product(paper.q_im_zpk(params.wc), zpk_inverse(pn))
    m = "tustin" if params.method == "bilinear" else params.method
    k = discretize(kz, params.dt, method=m, prewarp_hz=params.prewarp_hz, name="Q_im P_n^-1")
    model = discretize(pn, params.dt, method=m, prewarp_hz=params.prewarp_hz, name="P_n")
    return ImcDesign(params, pn, kz, k, model)
