"""Stability conditions, steady-state predictions, order spectra and metrics."""

from .orders import (
    OrderSpectrum,
    RevolutionMetrics,
    mean_order_amplitude,
    order_amplitudes,
    order_spectrum,
    revolution_bounds,
    revolution_metrics,
    time_spectrum,
)

__all__ = ["OrderSpectrum", "RevolutionMetrics", "mean_order_amplitude", "order_amplitudes",
           "order_spectrum", "revolution_bounds", "revolution_metrics", "time_spectrum"]
