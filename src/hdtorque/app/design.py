"""``hdtorque design imc`` as a function: the robust IMC bandwidth of a configured plant set."""

from __future__ import annotations

from ..analysis.robust_imc import DEFAULT_MARGIN, RobustBandwidth, robust_imc_bandwidth
from ..config import Config
from ..plant.physical import PhysicalActuator
from .scenario import nominal_model

__all__ = ["robust_imc", "clamped_actuator"]


def clamped_actuator(config: Config) -> PhysicalActuator:
    """The configured actuator with its output held by the dynamometer at
    ``scenario.initial_speed_rps`` (the clamped plant on which the torque loop is judged;
    friction linearized at that speed)."""
    return PhysicalActuator(config.plant, initial_speed_rps=-config.scenario.initial_speed_rps,
                            load="constant-speed")


def robust_imc(config: Config, *, vary: dict | None = None,
               margin: float = DEFAULT_MARGIN) -> RobustBandwidth:
    """The largest wc for which condition (8) holds on every plant of ``vary`` (clamped load).

    Parameters
    ----------
    config : Config
        ``[plant]`` is the centre of the plant set, ``[nominal]`` the model the IMC is
        designed on, ``controller.dt`` / ``controller.method`` its realization.
    vary : dict, optional
        ActuatorParams ranges ``{field: (lo, hi, n)}`` (``hdtorque stability --vary``'s);
        default the configured actuator alone.
    margin : float
        Every discrete closed-loop pole radius at most ``1 - margin``.

    Returns
    -------
    RobustBandwidth
        ``.to_dict(config.controller.wc)`` is the command's JSON.
    """
    c = config.controller
    return robust_imc_bandwidth(vary or None, nominal=nominal_model(config),
                                actuator=clamped_actuator(config), dt=c.dt,
                                method=c.method, margin=margin)
