"""Recorded winch heave as it comes off a ship (motion-reference-unit logs): a CSV or Parquet file read,
resampled onto the record step and scaled to metres, with its rate (docs/recorded_heave.md).

`load_heave_file` is the entry point, configured by `HeaveFileConfig` (the ``heave=file`` keys). File
layouts: heave_table; resampling and gaps: heave_grid.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
import torch
from ahc.config_keys import is_number, refuse_unknown, to_dict
from ahc.ocean.heave_grid import GAP_MODES, heave_on_grid
from ahc.ocean.heave_table import read_heave_columns
from ahc.ocean.ship_motion import HeaveHistory

RATE_METHODS = ("gradient", "spectral")


@dataclass(frozen=True)
class HeaveFileConfig:
    """The ``heave=file`` keys (conf/heave/file.yaml).

    path: CSV or Parquet file (.parquet, .pq); dt: record step [s]; rate: `heave_rate`'s method; name: the
    history's name in the results; column: the heave column's name (None: the single column besides
    time_column); time_column: the times' column, numbers [s] or ISO 8601 (None: rows dt apart); scale:
    file units to metres (0.001 for mm; negative flips the sign); gaps: 'error' or 'interpolate' (fill
    gaps up to max_gap_s [s] long, see heave_grid).
    """

    path: str | Path
    dt: float = 0.1
    rate: str = "gradient"
    name: str = "recorded"
    column: str | None = None
    time_column: str | None = None
    scale: float = 1.0
    gaps: str = "error"
    max_gap_s: float = 0.5

    def __post_init__(self) -> None:
        if not isinstance(self.path, (str, Path)) or str(self.path) in ("", "???"):
            raise ValueError(f"heave.path is required: a CSV or Parquet file, e.g. heave.path=/data/mru.csv; "
                             f"got {self.path!r}")
        for key in ("dt", "scale", "max_gap_s"):
            value = getattr(self, key)
            if not (is_number(value) and math.isfinite(value)):
                raise ValueError(f"heave.{key} must be a finite number, got {value!r}")
            object.__setattr__(self, key, float(value))
        if self.dt <= 0:
            raise ValueError(f"heave.dt must be a finite number > 0 s, got {self.dt!r}")
        if self.max_gap_s <= 0:
            raise ValueError(f"heave.max_gap_s must be a finite number > 0 s, got {self.max_gap_s!r}")
        if self.scale == 0:
            raise ValueError("heave.scale must be a finite number other than 0 (file units to m: 1 for m, "
                             "0.001 for mm)")
        if self.rate not in RATE_METHODS:
            raise ValueError(f"heave.rate must be one of {RATE_METHODS}, got {self.rate!r}")
        if self.gaps not in GAP_MODES:
            raise ValueError(f"heave.gaps must be one of {GAP_MODES}, got {self.gaps!r}")
        if not isinstance(self.name, str):
            raise ValueError(f"heave.name must be a string, got {self.name!r}")
        for key in ("column", "time_column"):
            value = getattr(self, key)
            if value is not None and not (isinstance(value, str) and value):
                raise ValueError(f"heave.{key} must be a column name (a string) or null, got {value!r}")

    @classmethod
    def from_node(cls, node: Any) -> HeaveFileConfig:
        """From the ``heave`` group (a DictConfig or mapping): its ``source``, if given, must be 'file';
        unknown keys are refused with the allowed ones named."""
        values = to_dict(node)
        refuse_unknown(values, ["source", *(f.name for f in fields(cls))], "heave")
        source = values.pop("source", "file")
        if source != "file":
            raise ValueError(f"heave.source must be 'file' to read a recorded history, got {source!r}")
        return cls(**values)


@dataclass(frozen=True)
class HeaveFileReport:
    """What `load_heave_file` did: the file's rows, the samples of the history, and the samples it
    filled by linear interpolation across `gaps` gaps (heave.gaps=interpolate; 0 otherwise)."""

    path: str | Path
    rows: int
    samples: int
    filled: int
    gaps: int

    def __str__(self) -> str:
        return (f"heave.path {self.path!r}: {self.rows} rows -> {self.samples} samples; filled {self.filled} "
                f"samples in {self.gaps} gap(s) by linear interpolation (heave.gaps=interpolate)")


def load_heave_file(source: HeaveFileConfig | Mapping) -> tuple[HeaveHistory, HeaveFileReport]:
    """The recorded history of a `HeaveFileConfig` or of the ``heave`` group's node: z [m] and its rate
    [m/s] (rate method after resampling) as a (1, K) HeaveHistory in float64 on t_k = k dt, and the report."""
    cfg = source if isinstance(source, HeaveFileConfig) else HeaveFileConfig.from_node(source)
    cols = read_heave_columns(Path(cfg.path), cfg.column, cfg.time_column)
    z, filled, gaps = heave_on_grid(cols, cfg.dt, cfg.gaps, cfg.max_gap_s)
    z = z * cfg.scale
    zdot = heave_rate(z, cfg.dt, cfg.rate)
    report = HeaveFileReport(str(cfg.path), cols.z.size, z.size, filled, gaps)
    return HeaveHistory(torch.as_tensor(z)[None], torch.as_tensor(zdot)[None], cfg.dt), report


def heave_rate(z: np.ndarray, dt: float, method: str = "gradient") -> np.ndarray:
    """Rate [m/s] of samples z [m] at interval dt [s].

    'gradient' (default): numpy.gradient, second-order central differences (amplitude error
    (omega dt)^2/6 at frequency omega, 0.1 % at 0.8 rad/s and 0.1 s), robust everywhere.
    'spectral': the exact derivative of the band-limited (trigonometric) interpolant of the even
    extension of z (FFT, times i omega, inverse FFT): more accurate in the interior, but the rate
    rings near the record's ends (the extension's derivative jumps there), so maxima over the
    whole record are not to be trusted with it.
    """
    if method not in RATE_METHODS:
        raise ValueError(f"heave.rate must be one of {RATE_METHODS}, got {method!r}")
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"heave.dt must be a finite number > 0 s, got {dt!r}")
    if method == "gradient":
        return np.gradient(z, dt, edge_order=2)
    ext = np.concatenate([z, z[-2:0:-1]])  # even extension, period 2 (K - 1) samples
    omega = 2 * np.pi * np.fft.rfftfreq(ext.size, dt)
    spectrum = 1j * omega * np.fft.rfft(ext)
    if ext.size % 2 == 0:
        spectrum[-1] = 0.0  # the Nyquist bin has no defined derivative for a real signal
    return np.fft.irfft(spectrum, n=ext.size)[: z.size]


def load_heave_csv(path: str | Path, dt: float, rate: str = "gradient") -> HeaveHistory:
    """The history of a gap-free file of samples dt [s] apart: `load_heave_file` with its other keys' defaults."""
    return load_heave_file(HeaveFileConfig(str(path), dt, rate))[0]
