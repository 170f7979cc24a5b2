"""Heave preview for controllers: what a controller at t_k is told about z_winch(t_k+j), j = 1..H.

Kinds: ``perfect`` (the true future: an explicit oracle input, the paper's "already known from
predictions"), ``predicted`` (`ARPredictor` on the measured heave up to t_k only) and ``none``
(the measured heave at t_k held: no knowledge of the future). Past the end of a history the
perfect preview holds the last sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from ahc.config_keys import check_count
from ahc.prediction.autoregressive import ARConfig, ARPredictor

PREVIEW_KINDS = ("perfect", "predicted", "none")


def heave_preview(
    kind: str, z_true: np.ndarray, z_measured: np.ndarray, horizon: int, dt: float,
    predictor: ARConfig = ARConfig(),
) -> np.ndarray:
    """(B, K, H) preview of z_winch [m] at t_(k+1)..t_(k+H) for every step k of (B, K) histories at dt [s]."""
    if kind not in PREVIEW_KINDS:
        raise ValueError(f"preview must be one of {PREVIEW_KINDS}, got {kind!r}")
    z_true, z_measured = np.asarray(z_true, dtype=np.float64), np.asarray(z_measured, dtype=np.float64)
    b, k = z_true.shape
    if kind == "none":
        return np.repeat(z_measured[..., None], horizon, axis=-1)
    if kind == "predicted":
        return ARPredictor(predictor, horizon, dt).predict(z_measured)
    padded = np.concatenate([z_true[:, 1:], np.repeat(z_true[:, -1:], horizon, axis=1)], axis=1)
    return sliding_window_view(padded, horizon, axis=1)[:, :k]


@dataclass(frozen=True)
class PreviewConfig:
    """The heave preview a policy observes: `steps` samples z_winch(t_k + j stride dt), j = 1..steps
    (0: none), of kind perfect or predicted (`heave_preview`), with the predictor of ``predicted``."""

    steps: int = 0
    stride: int = 1
    kind: str = "perfect"
    predictor: ARConfig = field(default_factory=ARConfig)

    def __post_init__(self) -> None:
        for key, low in (("steps", 0), ("stride", 1)):
            check_count(getattr(self, key), f"preview.{key}", low)
        if self.kind not in ("perfect", "predicted"):
            raise ValueError(f"preview.kind must be one of ('perfect', 'predicted'), got {self.kind!r}")

    def channels(self, z_true: np.ndarray, z_measured: np.ndarray, dt: float) -> np.ndarray:
        """(B, K, steps) previewed heave [m] at every step of (B, K) histories at dt [s]."""
        if not self.steps:
            return np.zeros((*np.shape(z_true), 0))
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"preview: dt must be a finite number > 0 s, got {dt!r}")
        full = heave_preview(self.kind, z_true, z_measured, self.steps * self.stride, dt, self.predictor)
        return np.ascontiguousarray(full[..., self.stride - 1::self.stride])

    def to_dict(self) -> dict:
        """Plain values (for policy.json): steps, stride, kind and the predictor's settings."""
        return {"steps": self.steps, "stride": self.stride, "kind": self.kind,
                "predictor": {f.name: getattr(self.predictor, f.name) for f in fields(self.predictor)}}
