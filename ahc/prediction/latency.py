"""Latency compensation: the heave now, predicted from a sensor that reports it late.

A sensor latency_s late reports x(t_k - latency_s) at t_k. `compensate_latency` runs the causal AR
predictor (`ARPredictor`, from the reported samples up to t_k only) latency_s / dt steps ahead, linearly
between the two whole steps around it when latency_s is not a whole number of steps.
"""

from __future__ import annotations

import math

import numpy as np

from ahc.prediction.autoregressive import ARConfig, ARPredictor

LATENCY_COMPENSATION = ("none", "predict")


def compensate_latency(seen: np.ndarray, latency_s: float, dt: float, predictor: ARConfig = ARConfig()) -> np.ndarray:
    """(B, K) estimates of x(t_k) from seen (B, K) = x(t_k - latency_s) at dt [s]; seen itself when
    latency_s is 0."""
    q = latency_s / dt
    lo = math.floor(q + 1e-9)
    frac = q - lo if q - lo > 1e-9 else 0.0
    if lo == 0 and frac == 0.0:
        return np.asarray(seen, dtype=np.float64)
    pred = ARPredictor(predictor, lo + (frac > 0), dt).predict(seen)

    def ahead(h: int) -> np.ndarray:
        return np.asarray(seen, dtype=np.float64) if h == 0 else pred[..., h - 1]

    return ahead(lo) if frac == 0.0 else (1 - frac) * ahead(lo) + frac * ahead(lo + 1)
