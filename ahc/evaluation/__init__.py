"""Evaluation of heave compensation runs: metrics (paper section 5) and Rerun traces."""

from ahc.evaluation.metrics import (
    gain_and_timing_error,
    heave_compensation_pct,
    max_abs,
    psd,
    rms,
    rms_control_effort,
    saturation_fraction,
    snr_db,
    tracking_rms_error,
)
from ahc.evaluation.traces import SIGNALS, UNITS, read_traces, write_traces

__all__ = [
    "gain_and_timing_error",
    "SIGNALS",
    "UNITS",
    "heave_compensation_pct",
    "max_abs",
    "psd",
    "rms",
    "rms_control_effort",
    "saturation_fraction",
    "snr_db",
    "read_traces",
    "tracking_rms_error",
    "write_traces",
]
