"""Continuous design -> discrete realization -> runtime filter kernels."""

from .. import _numba_cache  # noqa: F401  (first: drops a stale kernel cache, see there)
from .filter import DiscreteFilter
from .realize import (
           METHODS,
           ContinuousLTI,
           DiscreteLTI,
           as_zpk,
           continuous_ss,
           discretize,
           zpk_inverse,
           zpk_product,
)

__all__ = ["METHODS", "ContinuousLTI", "DiscreteLTI", "DiscreteFilter", "as_zpk", "continuous_ss",
           "discretize", "zpk_inverse", "zpk_product"]
