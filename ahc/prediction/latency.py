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
                      predictor: ARConfig = ARConfig(), rate: np.ndarray | None = None) -> np.ndarray:
    """(B, K, horizon + 1) estimates of x(t_k + j dt), j = 0..horizon, from seen (B, K) = x(t_k - latency_s)
    at dt [s]. Before the predictor's first fit (it holds the last sample then) the held value is
    seen + latency_s * rate, with rate (B, K) the reported rate of x, when it is given."""
    seen = np.asarray(seen, dtype=np.float64)
    q = latency_s / dt
    lo = math.floor(q + 1e-9)
    frac = q - lo if q - lo > 1e-9 else 0.0
    need = lo + horizon + (frac > 0)  # steps ahead of the last reported sample
    full = seen[..., None]  # full[..., m]: x(t_k - latency_s + m dt)
    if need:
        ar = ARPredictor(predictor, need, dt)
        full = np.concatenate([full, ar.predict(seen)], axis=-1)
    idx = lo + np.arange(horizon + 1)
    out = full[..., idx] if frac == 0.0 else (1 - frac) * full[..., idx] + frac * full[..., idx + 1]
    if need and rate is not None:
        hold = min(seen.shape[1], ar.first_prediction_index)
        out[:, :hold] = (seen[:, :hold] + latency_s * np.asarray(rate, dtype=np.float64)[:, :hold])[..., None]
    return out


def compensate_latency(seen: np.ndarray, latency_s: float, dt: float, predictor: ARConfig = ARConfig(),
                       rate: np.ndarray | None = None) -> np.ndarray:
    """(B, K) estimates of x(t_k) from seen (B, K) = x(t_k - latency_s) at dt [s] (`predict_from_late`, j = 0);
    seen itself when latency_s is 0."""
    return predict_from_late(seen, latency_s, dt, 0, predictor, rate)[..., 0]
