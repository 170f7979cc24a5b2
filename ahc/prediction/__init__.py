"""Causal preview of the winch heave from its past measurements (direct multi-step AR)."""

from ahc.prediction.autoregressive import ARConfig, ARPredictor, prediction_error

__all__ = ["ARConfig", "ARPredictor", "prediction_error"]
