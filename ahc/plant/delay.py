"""Delays at the plant's sub-step resolution."""

from __future__ import annotations

import math

from ahc.config_keys import is_number


def check_latency(latency_s, key: str) -> None:
    """Refuse a latency [s] that is not a finite number >= 0, naming ``key``."""
    if not (is_number(latency_s) and math.isfinite(latency_s) and latency_s >= 0):
        raise ValueError(f"{key} must be a finite number >= 0 s, got {latency_s!r}")


def delay_substeps(latency_s: float, h: float, key: str) -> int:
    """latency_s [s] as a whole number of sub-steps of h [s], or a ValueError naming ``key``, the
    sub-step and the nearest allowed values."""
    d = latency_s / h
    n = round(d)
    if not math.isclose(d, n, rel_tol=0.0, abs_tol=1e-6):
        lo, hi = math.floor(d) * h, math.ceil(d) * h
        raise ValueError(f"{key} = {latency_s!r} s is not a multiple of the plant sub-step {h:g} s "
                         f"(the control step / n_substeps): use {lo:g} or {hi:g}, or more sub-steps")
    return int(n)
