"""The identification experiment on a simulated plant: excite, sample, add sensor noise.

:func:`simulate_experiment` drives a plant with an excitation held by the
D/A converter (one sample period ``dt``) and returns what the torque sensor
would record. The plant is a linear discrete realization (such as the
zero-order-hold discretization of P_n of eq. (1)) or the physical actuator
model, run open loop with its own sensor and D/A converter.

The whole experiment on the actuator, with its fit, is
:func:`hdtorque.ident.identification.identify_actuator`; the shaped
multisine is in :mod:`hdtorque.ident.shaped`, the choice of the numerator
degree in :mod:`hdtorque.ident.num_order`.
"""

from __future__ import annotations

import control
import numpy as np

from .. import paper
from .._validate import finite, nonnegative
from ..errors import ParameterError
from ..lti import DiscreteFilter, DiscreteLTI, discretize
from .excitation import Excitation, MultisineParams
from .frf import TimeData

__all__ = ["DEFAULT_MULTISINE", "DEFAULT_NOISE_STD", "nominal_realization",
           "simulate_experiment"]

#: The default experiment: every line from 1 to 500 Hz at 0.6 Hz spacing (1.68 s periods at
#: the paper's 0.1024 ms), five periods (the first dropped as the transient), 5 Nm peak.
DEFAULT_MULTISINE = MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, dt=paper.TS,
                                    period_samples=16384, periods=5, amplitude=5.0)
#: Default standard deviation of the torque sensor's noise, Nm (an assumption: a few
#: 1e-3 of the sensor's range is typical of strain-gauge torque sensors).
DEFAULT_NOISE_STD = 0.01

def nominal_realization(dt: float = paper.TS) -> DiscreteLTI:
    """Zero-order-hold realization of P_n of eq. (1) at the sample period ``dt``, s.

    Examples
    --------
    >>> from hdtorque.ident import nominal_realization
    >>> round(nominal_realization().dcgain(), 5)
    0.99775
    """
    return discretize(paper.nominal_plant(), dt, method="zoh", name="P_n")


def simulate_experiment(plant_realization, excitation: Excitation, *, noise_std: float = 0.0,
                        seed=None, offset_nm: float = 0.0) -> TimeData:
    """Run the open-loop identification experiment on a simulated plant.

    Parameters
    ----------
    plant_realization : DiscreteLTI, control system or PhysicalActuator
        The plant from command u (Nm) to transmitted torque y (Nm). A
        :class:`~hdtorque.plant.PhysicalActuator` runs open loop at the
        excitation's ``dt`` with its own sensor noise, resolution and D/A
        converter (``noise_std`` is then added on top). A
        :class:`~hdtorque.lti.DiscreteLTI` must have the excitation's ``dt``;
        a continuous python-control system is discretized with a zero-order
        hold at that ``dt`` (exact for a command held by the D/A).
    excitation : Excitation
        The command, e.g. :func:`~hdtorque.ident.multisine`.
    noise_std : float
        Standard deviation of white, Gaussian sensor noise added to y, Nm (>= 0).
    seed : int, numpy.random.Generator or None
        Seed of the noise.
    offset_nm : float
        Constant command added to the excitation, Nm (e.g. to cancel the drag
        torque of a turning motor, see :func:`identify_actuator`).

    Returns
    -------
    TimeData
        ``t`` of the excitation, ``u`` the command (excitation + offset), ``y``
        as measured. The plant starts at rest, so the first samples hold the
        transient.

    Examples
    --------
    >>> from hdtorque.ident import (MultisineParams, multisine, nominal_realization,
    ...                             simulate_experiment)
    >>> ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=4096))
    >>> data = simulate_experiment(nominal_realization(), ex, noise_std=0.01, seed=1)
    >>> data.y.shape == ex.u.shape
    True
    """
    if not isinstance(excitation, Excitation):
        raise ParameterError(f"excitation must be an Excitation, got {type(excitation).__name__}")
    noise_std = nonnegative("noise_std", noise_std, "Nm")
    offset_nm = finite("offset_nm", offset_nm, "Nm")
    dt = excitation.dt
    u = excitation.u + offset_nm if offset_nm else excitation.u
    if hasattr(plant_realization, "sim_arrays"):
        from ..sim.open_loop import open_loop_response

        y = open_loop_response(plant_realization, u, dt)
        if noise_std > 0:
            y = y + noise_std * np.random.default_rng(seed).standard_normal(y.size)
        return TimeData(excitation.t, u, y, dt)
    if isinstance(plant_realization, control.TransferFunction | control.StateSpace):
        plant_realization = discretize(plant_realization, dt, method="zoh")
    if not isinstance(plant_realization, DiscreteLTI):
        raise ParameterError("plant_realization must be a DiscreteLTI or a continuous "
                             f"python-control system, got {type(plant_realization).__name__}")
    if not np.isclose(plant_realization.dt, dt, rtol=1e-12, atol=0.0):
        raise ParameterError(f"plant_realization.dt must equal the excitation's dt = {dt:g} s, "
                             f"got {plant_realization.dt:g} s")
    y = DiscreteFilter(plant_realization).run(u)
    if noise_std > 0:
        y = y + noise_std * np.random.default_rng(seed).standard_normal(y.size)
    return TimeData(excitation.t, u, y, dt)

