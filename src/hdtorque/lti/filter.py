"""Runtime object around one discrete realization: step, run, reset."""

import numpy as np

from .kernels import bank_step, filter_run, make_bank
from .realize import DiscreteLTI

__all__ = ["DiscreteFilter"]


class DiscreteFilter:
    """A discrete filter that steps one sample at a time or runs whole arrays.

    Both paths call the same compiled kernel, so a signal cut into chunks and
    stepped gives exactly what one batch run gives.

    Parameters
    ----------
    realization : DiscreteLTI
        The frozen design to run.

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque import paper
    >>> from hdtorque.lti import DiscreteFilter, discretize
    >>> f = DiscreteFilter(discretize(paper.q_do(), paper.TS))
    >>> y = f.run(np.ones(2000))
    >>> bool(abs(y[-1] - 1.0) < 1e-6)
    True
    """

    def __init__(self, realization: DiscreteLTI):
        self.realization = realization
        self._A, self._B, self._C, self._D, self._order = make_bank([realization])
        self._X = np.zeros_like(self._B)
        self._tmp = np.zeros(self._B.shape[1])

    @property
    def state(self) -> np.ndarray:
        """Copy of the current state vector."""
        return self._X[0, : self.realization.order].copy()

    def reset(self) -> None:
        """Return to the zero initial state."""
        self._X[:] = 0.0

    def step(self, u: float) -> float:
        """Filter one sample ``u`` and return the output of this sample."""
        return bank_step(self._A, self._B, self._C, self._D, self._order, self._X, 0, float(u),
                         self._tmp)

    def run(self, u) -> np.ndarray:
        """Filter a whole array, continuing from the current state."""
        u = np.ascontiguousarray(u, float)
        y = np.empty_like(u)
        filter_run(self._A, self._B, self._C, self._D, self._order, self._X, 0, u, y, self._tmp)
        return y
