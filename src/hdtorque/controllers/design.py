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
from .program import Controller, ControllerProgram, build_program
from .settings import ControllerSettings

__all__ = ["ControllerDesign", "design_controller"]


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
                  "map_bins": map_bins, "map_range": (lo, hi),
                  "trend": s.pc_trend if name == "dob-rlc-pc" else 0.0,
                  "speed_model": (_ripple_damping(self.imc.nominal)
                                  if name == "dob-rlc-pc" and s.pc_speed_model else -1.0)}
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


def design_controller(settings: ControllerSettings | None = None, nominal=None
                      ) -> ControllerDesign:
    """Design the controller named in ``settings`` on a nominal plant.

    Parameters
    ----------
    settings : ControllerSettings, optional
        All controller parameters; ``settings.name`` selects the controller
        (default: the paper's DOB-RLC).
    nominal : control system or (zeros, poles, gain), optional
        Nominal plant P_n (default eq. (1)), e.g. a model fitted by
        :mod:`hdtorque.ident`.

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
        gain = phase_compensating_gain(design, speeds, s.pc_orders, s.pc_gamma)
        design = dataclasses.replace(design, gain_speeds=speeds, gain=gain)
    return design


def _ripple_damping(nominal) -> float:
    """2 zeta w_r of the nominal plant's most lightly damped pole pair, rad/s."""
    poles = np.asarray(nominal[1])
    pairs = poles[poles.imag > 0]
    if pairs.size == 0:
        return 0.0
    p = pairs[np.argmin(-pairs.real / np.abs(pairs))]
    return float(-2.0 * p.real)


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


def phase_compensating_gain(design: ControllerDesign, speeds, orders, gamma) -> np.ndarray:
    """K_m = gamma / G_d,n(j omega_m), G_d,n the discrete learning gain on P = P_n.

    ``speeds`` are motor speeds, rad/s; omega_m = m x speed.
    """
    from ..analysis.loops import learning_gain_discrete

    out = np.empty((len(speeds), len(orders)), complex)
    for j, m in enumerate(orders):
        g = learning_gain_discrete(design, design.imc.nominal, m * np.asarray(speeds))
        out[:, j] = gamma / g
    return out



