"""Design every registered controller kind from :class:`ControllerSettings`.

The steps every kind shares (IMC, eqs. (3)-(4); the DOB filters, eq. (6))
are here; what a kind adds (orders, gain table, program) comes from its
module in :mod:`hdtorque.controllers.kinds` through the registry
(``registry.kind(name).summary`` says what each is).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import paper
from . import registry
from .dob import DobDesign, design_dob
from .imc import ImcDesign, ImcParams, check_invertible, design_imc
from .kinds.base import alpha_kernel, alpha_of_order
from .kinds.dob_rlc_pc import actuator_family, phase_compensating_gain
from .program import Controller, ControllerProgram
from .settings import ControllerSettings

__all__ = ["ControllerDesign", "design_controller", "actuator_family", "phase_compensating_gain",
           "alpha_of_order", "alpha_kernel"]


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
    actuator : ActuatorParams or None
        The actuator model the design assumes (``design_controller(actuator=...)``); None:
        the built-in one, which P_n of eq. (1) describes.
    nominal_given : bool
        Whether P_n is the caller's (an identified model) rather than eq. (1). Without an
        ``actuator`` to go with it, nothing describes that actuator's kinematic-error path,
        so the reversal model (:mod:`.reversal_model`) is left out: the mirror.
    """

    settings: ControllerSettings
    imc: ImcDesign
    dob: DobDesign
    gain_speeds: np.ndarray
    gain: np.ndarray
    actuator: object = None
    nominal_given: bool = False

    @property
    def name(self) -> str:
        """Controller name."""
        return self.settings.name

    @property
    def dt(self) -> float:
        """Sample period, s."""
        return self.settings.dt

    @property
    def kind(self):
        """The registered kind (:class:`~hdtorque.controllers.kinds.base.ControllerKind`)."""
        return registry.kind(self.settings.name)

    @property
    def orders(self) -> tuple:
        """Learned orders (cycles per motor revolution); empty for non-Fourier kinds."""
        return self.kind.orders(self.settings)

    def program(self) -> ControllerProgram:
        """Kernel program (layout: :mod:`hdtorque.controllers.schema`)."""
        return self.kind.program(self)

    def controller(self) -> Controller:
        """Runtime controller: ``u = ctrl.step(r, y, q_m)`` once per sample."""
        return Controller(self.program())

    def alpha_response(self, orders) -> np.ndarray:
        """alpha at the given orders (cycles per revolution) for the memory forms; 1 otherwise.

        alpha acts along the stored cycle, so at motor speed v it is the
        frequency response alpha(omega = m v) of eq. (6) (condition (9)).
        """
        m = np.asarray(orders, float)
        hook = self.kind.alpha_response
        return np.ones_like(m) if hook is None else hook(self.settings, m)


def design_controller(settings: ControllerSettings | None = None, nominal=None,
                      actuator=None, load=None) -> ControllerDesign:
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
    load : LoadOperatingPoints, optional
        The scenario's load (clamped or the free pendulum) and the operating
        points the run meets (:func:`.pc_loop_gain.operating_points`):
        ``dob-rlc-pc``'s gains are then the minimax over the linearizations of
        ``actuator`` on that load (:func:`.pc_loop_gain.design_on_load`); orders
        that would not contract are left out with a
        :class:`~hdtorque.errors.LearningWarning`. Default: P_n of eq. (1).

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
    kind = registry.kind(s.name)
    pn = check_invertible(paper.nominal_plant_zpk() if nominal is None else nominal)
    imc = design_imc(ImcParams(wc=s.wc, method=s.method, dt=s.dt), pn)
    dob = design_dob(pn, cutoff_hz=kind.dob_cutoff_hz(s), order=s.q_do_order, dt=s.dt,
                     method=s.method)
    speeds = np.zeros(1)
    gain = np.ones((1, len(kind.orders(s))), complex)
    design = ControllerDesign(s, imc, dob, speeds, gain, actuator=actuator,
                              nominal_given=nominal is not None)
    if kind.gain_table is not None and load is not None and s.name == "dob-rlc-pc":
        from .pc_loop_gain import design_on_load

        return design_on_load(design, actuator, load)
    if kind.gain_table is not None:
        speeds, gain = kind.gain_table(design, actuator)
        design = dataclasses.replace(design, gain_speeds=speeds, gain=gain)
    return design
