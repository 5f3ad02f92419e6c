"""The disturbance observer's filters, eq. (6): Q_do and Q_do P_n^-1."""

from __future__ import annotations

import dataclasses

from .. import paper
from ..lti.realize import DiscreteLTI, discretize, zpk_inverse, zpk_product

__all__ = ["DobDesign", "design_dob"]


@dataclasses.dataclass(frozen=True, eq=False)
class DobDesign:
    """Discrete Q_do and Q_do P_n^-1 of the DOB estimate d_hat = Q_do u_fb - Q_do P_n^-1 y.

    Attributes
    ----------
    q_do_zpk, q_do_pinv_zpk : tuple
        Continuous zeros, poles, gains.
    q_do, q_do_pinv : DiscreteLTI
        Their realizations at ``dt``.
    """

    q_do_zpk: tuple
    q_do_pinv_zpk: tuple
    q_do: DiscreteLTI
    q_do_pinv: DiscreteLTI


def design_dob(nominal, *, cutoff_hz: float = paper.Q_DO_CUTOFF_HZ,
               order: int = paper.Q_DO_ORDER, dt: float = paper.TS,
               method: str = "tustin") -> DobDesign:
    """Realize the DOB filters of eq. (6) for a nominal plant (zeros, poles, gain).

    Parameters
    ----------
    nominal : tuple
        P_n as (zeros, poles, gain); must be invertible (see ``check_invertible``).
    cutoff_hz, order : float, int
        Butterworth Q_do (section 3.3: 180 Hz, 4th order). ``order`` must be at
        least P_n's relative degree for Q_do P_n^-1 to be proper.
    dt : float
        Sample period, s.
    method : str
        Discretization method.

    Examples
    --------
    >>> from hdtorque import paper
    >>> d = design_dob(paper.nominal_plant_zpk())
    >>> round(d.q_do.dcgain(), 12), round(d.q_do_pinv.dcgain() * 4.8371e10 / 4.8480e10, 12)
    (1.0, 1.0)
    """
    q = paper.q_do_zpk(cutoff_hz, order, dt=dt)
    qp = zpk_product(q, zpk_inverse(nominal))
    if len(qp[0]) > len(qp[1]):
        from ..errors import DesignError

        raise DesignError(f"q_do_order {order} is below the nominal plant's relative degree "
                          f"{len(nominal[1]) - len(nominal[0])}: Q_do P_n^-1 would be improper")
    return DobDesign(q, qp, discretize(q, dt, method=method, name="Q_do"),
                     discretize(qp, dt, method=method, name="Q_do P_n^-1"))
