"""Latency compensation: the heave now (and ahead), predicted from a sensor that reports it late.

A sensor latency_s late reports x(t_k - latency_s) at t_k. `predict_from_late` runs the causal AR
predictor (`ARPredictor`, on the reported samples up to t_k only) latency_s / dt + j steps ahead for
x(t_k + j dt), linearly between the two whole steps around it when latency_s is not a whole number of
steps; `compensate_latency` is its j = 0.
"""

from __future__ import annotations

import math

import numpy as np

from ahc.prediction.autoregressive import ARConfig, ARPredictor

LATENCY_COMPENSATION = ("none", "predict")


def predict_from_late(seen: np.ndarray, latency_s: float, dt: float, horizon: int = 0,
                      predictor: ARConfig = ARConfig()) -> np.ndarray:
    """(B, K, horizon + 1) estimates of x(t_k + j dt), j = 0..horizon, from seen (B, K) = x(t_k - latency_s)
    at dt [s]."""
    seen = np.asarray(seen, dtype=np.float64)
    q = latency_s / dt
    lo = math.floor(q + 1e-9)
    frac = q - lo if q - lo > 1e-9 else 0.0
    need = lo + horizon + (frac > 0)  # steps ahead of the last reported sample
    full = seen[..., None]  # full[..., m]: x(t_k - latency_s + m dt)
    if need:
        full = np.concatenate([full, ARPredictor(predictor, need, dt).predict(seen)], axis=-1)
    idx = lo + np.arange(horizon + 1)
    return full[..., idx] if frac == 0.0 else (1 - frac) * full[..., idx] + frac * full[..., idx + 1]


def compensate_latency(seen: np.ndarray, latency_s: float, dt: float, predictor: ARConfig = ARConfig()) -> np.ndarray:
    """(B, K) estimates of x(t_k) from seen (B, K) = x(t_k - latency_s) at dt [s]; seen itself when
    latency_s is 0."""
    return predict_from_late(seen, latency_s, dt, 0, predictor)[..., 0]
