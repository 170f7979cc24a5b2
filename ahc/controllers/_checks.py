"""Validation shared by the controllers' tuning configs."""

from __future__ import annotations

import math


def check_tuning(cfg, positive: tuple[str, ...], non_negative: tuple[str, ...] = ()) -> None:
    """Raise naming ``controller.<key>`` unless each key is a finite number (> 0 or >= 0)."""
    for key in positive + non_negative:
        v = getattr(cfg, key)
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        bound = "> 0" if key in positive else ">= 0"
        if not ok or (v <= 0 if key in positive else v < 0):
            raise ValueError(f"controller.{key} must be a finite number {bound}, got {v!r}")
