"""The numerator degree of a rational fit: the lowest good enough and minimum phase."""

from __future__ import annotations

import numpy as np

from .fit import RationalFit, check_orders, fit_rational
from .frf import FrfData

__all__ = ["NUM_ORDER_TOLERANCE", "select_num_order"]

#: Tolerance of :func:`select_num_order` on the noise-weighted error (25 % above the best).
NUM_ORDER_TOLERANCE = 1.25


def select_num_order(frf: FrfData, order: int) -> RationalFit:
    """Fit ``order`` poles with the lowest numerator degree that is good enough and minimum phase.

    Parameters
    ----------
    frf : FrfData
        Data to fit.
    order : int
        Number of poles.

    Returns
    -------
    RationalFit
        Of the fits with numerator degree 0 to ``order - 1``, the lowest degree
        whose zeros all lie in the open left half plane and whose
        ``weighted_rms`` is at most :data:`NUM_ORDER_TOLERANCE` times the best
        of all degrees (or below 1e-9: exact data); else the minimum-phase
        fit with the lowest error; else (no minimum-phase fit) degree
        ``order - 1``.

    Notes
    -----
    A strictly proper fit of degree ``order - 1`` puts its extra zeros where
    the data do not constrain them, often beyond the band and in the right
    half plane; IMC (eq. (3)) cannot invert such a model. P_n of eq. (1) has
    degree 0; the actuator model adds the structural-damping zero near 1.6
    kHz (degree 1).

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque import paper
    >>> from hdtorque.ident import FrfData
    >>> from hdtorque.ident import select_num_order
    >>> f = np.geomspace(1.0, 500.0, 100)
    >>> select_num_order(FrfData(f, paper.nominal_plant()(2j * np.pi * f)), 4).num_order
    0
    """
    check_orders(order)
    fits = [fit_rational(frf, order, num_order=m) for m in range(order)]
    good_enough = max(NUM_ORDER_TOLERANCE * min(f.weighted_rms for f in fits), 1e-9)
    minimum_phase = [f for f in fits if np.all(f.zeros.real < 0)]
    for f in minimum_phase:
        if f.weighted_rms <= good_enough:
            return f
    if minimum_phase:
        return min(minimum_phase, key=lambda f: f.weighted_rms)
    return fits[-1]
