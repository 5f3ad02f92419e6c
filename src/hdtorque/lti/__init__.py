"""Continuous design -> discrete realization -> runtime filter kernels."""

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
