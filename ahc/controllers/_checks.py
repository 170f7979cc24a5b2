"""Validation shared by the tuning configs of the controllers (and of the optimal bound)."""

from __future__ import annotations

import math


def check_tuning(
    cfg, positive: tuple[str, ...], non_negative: tuple[str, ...] = (), prefix: str = "controller"
) -> None:
    """Raise naming ``<prefix>.<key>`` unless each key is a finite number (> 0 or >= 0)."""
    for key in positive + non_negative:
        v = getattr(cfg, key)
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        bound = "> 0" if key in positive else ">= 0"
        if not ok or (v <= 0 if key in positive else v < 0):
            raise ValueError(f"{prefix}.{key} must be a finite number {bound}, got {v!r}")
