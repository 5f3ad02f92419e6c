"""The paper's numbers and models, each citing its equation or section.

All quantities are SI and referred to the load side of the gear, as in the
paper: torque in Nm, angles in rad, angular frequencies in rad/s.

Examples
--------
>>> from hdtorque import paper
>>> round(float(paper.nominal_plant().dcgain()), 5)
0.99775
>>> paper.TS
0.0001024
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ._validate import below_nyquist, positive
from .lti.transforms import butterworth_zpk

if TYPE_CHECKING:  # the python-control forms below import it when called
    import control

__all__ = [
    "TS",
    "PN_NUM",
    "PN_DEN",
    "RIPPLE_AMPLITUDE_REFERENCE_NM",
    "VARIABLE_SPEED_OFFSET_NM",
    "VARIABLE_SPEED_SWITCH_RAD",
    "INITIAL_SPEED_RPS",
    "GEAR_RATIO",
    "Q_DO_ORDER",
    "Q_DO_CUTOFF_HZ",
    "nominal_plant",
    "nominal_plant_zpk",
    "q_im",
    "q_im_zpk",
    "q_do",
    "q_do_zpk",
    "reference_quasi_constant",
    "reference_variable_speed",
]

#: Sample period of the DSP, s (section 2.1).
TS = 0.1024e-3

#: Numerator of the nominal plant P_n(s) of eq. (1), descending powers of s.
PN_NUM = (4.8371e10,)
#: Denominator of the nominal plant P_n(s) of eq. (1), descending powers of s.
PN_DEN = (1.0, 998.95, 1.2272e6, 7.2805e7, 4.8480e10)

#: Peak of the gravity-compensating reference torque, Nm (section 3.3).
RIPPLE_AMPLITUDE_REFERENCE_NM = 35.4
#: Offset of the variable-speed reference of eq. (18), Nm.
VARIABLE_SPEED_OFFSET_NM = 1.2
#: Motor angle at which eq. (18) switches its offset, rad.
VARIABLE_SPEED_SWITCH_RAD = -10.0 * math.pi
#: Initial motor speed of the experiments, revolutions per second (section 3.3).
INITIAL_SPEED_RPS = 11.4
#: Gear ratio N. **Assumption**: the paper does not give it; 100 is a common
#: ratio of size-25 harmonic drives (SHD/CSD-25-100) and the SD-25B's.
GEAR_RATIO = 100.0
#: Order of the DOB's Butterworth low-pass Q_do (section 3.3).
Q_DO_ORDER = 4
#: Cutoff of Q_do, Hz (section 3.3).
Q_DO_CUTOFF_HZ = 180.0


def nominal_plant_zpk() -> tuple[np.ndarray, np.ndarray, float]:
    """Zeros, poles (rad/s) and gain of the nominal plant P_n(s) of eq. (1).

    Returns
    -------
    zeros, poles : ndarray of complex
    gain : float
        ``P_n(s) = gain * prod(s - zeros) / prod(s - poles)``.
    """
    poles = np.roots(PN_DEN)
    return np.zeros(0, complex), np.sort_complex(poles), float(PN_NUM[0])


def nominal_plant() -> control.TransferFunction:
    """The nominal plant P_n(s) = y(s)/u(s) of eq. (1), motor-torque command to output torque.

    Returns
    -------
    control.TransferFunction
        Fourth order, no finite zeros: a lightly damped mechanical pair at
        32.6 Hz (damping 0.068) and the drive electronics' pair at 171 Hz
        (damping 0.45). DC gain 4.8371e10/4.8480e10.
    """
    import control

    return control.tf(list(PN_NUM), list(PN_DEN), name="P_n", inputs="u", outputs="y")


def q_im_zpk(wc: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Zeros, poles and gain of Q_im(s) = wc^4/(s+wc)^4, eq. (4)."""
    wc = positive("wc", wc, "rad/s")
    return np.zeros(0, complex), np.full(4, -wc, dtype=complex), wc**4


def q_im(wc: float) -> control.TransferFunction:
    """The IMC filter Q_im(s) = wc^4/(s+wc)^4 of eq. (4).

    Parameters
    ----------
    wc : float
        Closed-loop pole location, rad/s (> 0).

    Examples
    --------
    >>> from hdtorque.paper import q_im
    >>> float(q_im(1000.0).dcgain())
    1.0
    """
    import control

    z, p, k = q_im_zpk(wc)
    return control.zpk(z, p, k, name="Q_im")


def q_do_zpk(cutoff_hz: float = Q_DO_CUTOFF_HZ, order: int = Q_DO_ORDER, *, dt: float = TS
             ) -> tuple[np.ndarray, np.ndarray, float]:
    """Zeros, poles and gain of the analog Butterworth low-pass Q_do (section 3.3).

    Parameters
    ----------
    cutoff_hz : float
        -3 dB cutoff, Hz; must lie below the Nyquist frequency of ``dt``.
    order : int
        Filter order (>= 1).
    dt : float
        Sample period the filter will run at, s (only used to check the cutoff).
    """
    positive("dt", dt, "s")
    below_nyquist("q_do_cutoff_hz", cutoff_hz, dt)
    if int(order) != order or order < 1:
        from .errors import ParameterError

        raise ParameterError(f"q_do_order must be an integer >= 1, got {order!r}")
    z, p, k = butterworth_zpk(int(order), 2 * math.pi * cutoff_hz)
    return np.asarray(z, complex), np.asarray(p, complex), float(k)


def q_do(cutoff_hz: float = Q_DO_CUTOFF_HZ, order: int = Q_DO_ORDER, *, dt: float = TS
         ) -> control.TransferFunction:
    """The DOB filter Q_do(s): Butterworth low-pass, 4th order at 180 Hz by default (section 3.3).

    Examples
    --------
    >>> from hdtorque.paper import q_do
    >>> round(float(abs(q_do()(2j * 3.141592653589793 * 180.0))), 4)
    0.7071
    """
    import control

    z, p, k = q_do_zpk(cutoff_hz, order, dt=dt)
    return control.zpk(z, p, k, name="Q_do")


def reference_quasi_constant(q_m, gear_ratio: float = GEAR_RATIO):
    """Reference of the quasi-constant speed experiment, r = -35.4 sin(q_m/N), Nm (section 3.3).

    Parameters
    ----------
    q_m : float or array_like
        Motor angle, rad.
    gear_ratio : float
        N (assumed 100, see :data:`GEAR_RATIO`).
    """
    return -RIPPLE_AMPLITUDE_REFERENCE_NM * np.sin(np.asarray(q_m) / gear_ratio)


def reference_variable_speed(q_m, gear_ratio: float = GEAR_RATIO):
    """Reference of eq. (18): offset -1.2 Nm while q_m >= -10 pi rad, +1.2 Nm after.

    Followed exactly, it accelerates the load during the first five motor
    revolutions (in the negative direction) and decelerates it afterwards.
    """
    q = np.asarray(q_m)
    offset = np.where(q >= VARIABLE_SPEED_SWITCH_RAD, -VARIABLE_SPEED_OFFSET_NM,
                      VARIABLE_SPEED_OFFSET_NM)
    return reference_quasi_constant(q, gear_ratio) + offset
