"""The motion sensor (MRU) and its bus: the controller sees the winch heave and rate late and scaled.

At t_k the controller is told scale * z_winch(t_k - latency_s) and scale * zdot_winch(t_k - latency_s).
The winch's own sensors (drum encoder, swash angle, pressure) are local and undelayed. A synthetic sea
is delayed exactly (each component's phase, `ahc.ocean.ship_motion`); a recorded history is interpolated
linearly at t - latency_s and its first sample held before it starts.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ahc.config_keys import is_number
from ahc.plant.delay import check_latency

SENSOR_KINDS = ("ideal",)


@dataclass(frozen=True)
class SensorConfig:
    """kind: ``ideal`` (the heave itself, with the keys below); latency_s [s] >= 0: from the motion to the
    controller (MRU processing and bus, typically 0-0.3 s), a multiple of the plant sub-step; scale [-] > 0:
    the reported over the true heave (an MRU is specified to 5 % of heave: 0.95-1.05); rate_hz [Hz]: the
    sensor's output rate, a whole multiple of the control rate (an MRU gives 10-100 Hz); null: the control
    rate. A faster sensor feeds the estimator (``estimator``) every sample; the controller reads the latest."""

    kind: str = "ideal"
    latency_s: float = 0.0
    scale: float = 1.0
    rate_hz: float | None = None

    def __post_init__(self) -> None:
        if self.kind not in SENSOR_KINDS:
            raise ValueError(f"sensor.kind must be one of {SENSOR_KINDS}, got {self.kind!r}")
        check_latency(self.latency_s, "sensor.latency_s")
        if not (is_number(self.scale) and math.isfinite(self.scale) and self.scale > 0):
            raise ValueError(f"sensor.scale must be a finite number > 0, got {self.scale!r}")
        if self.rate_hz is not None and not (is_number(self.rate_hz) and math.isfinite(self.rate_hz)
                                             and self.rate_hz > 0):
            raise ValueError(f"sensor.rate_hz must be null or a finite number > 0 [Hz], got {self.rate_hz!r}")

    def samples_per_step(self, dt: float) -> int:
        """Sensor samples per control step dt [s]: rate_hz dt, a whole number >= 1 (1 when rate_hz is null)."""
        if self.rate_hz is None:
            return 1
        n = round(self.rate_hz * dt)
        if n < 1 or not math.isclose(n, self.rate_hz * dt, rel_tol=1e-9):
            control = 1.0 / dt
            raise ValueError(f"sensor.rate_hz = {self.rate_hz:g} Hz does not divide the control step {dt:g} s: "
                             f"allowed are whole multiples of the control rate {control:g} Hz "
                             f"({control:g}, {2 * control:g}, {3 * control:g}, ...)")
        return n

    @property
    def is_ideal(self) -> bool:
        """No delay and no scale error: the controller sees the heave itself."""
        return self.latency_s == 0 and self.scale == 1


def delayed_record(x: np.ndarray, dt: float, latency_s: float) -> np.ndarray:
    """(B, K) samples at dt [s] read latency_s [s] late, x(t_k - latency_s), by linear interpolation;
    before the record starts its first sample is held."""
    t = np.arange(x.shape[1]) * dt
    return np.stack([np.interp(t - latency_s, t, row) for row in x])


def sensed_heave(
    sensor: SensorConfig, z: np.ndarray, zdot: np.ndarray, dt: float,
    resynthesize: Callable[[float], tuple[np.ndarray, np.ndarray]] | None = None,
) -> tuple[np.ndarray | None, np.ndarray | None]:
    """What the sensor reports of the heave z [m] and rate zdot [m/s] (B, K) at dt [s]: scale times their
    values latency_s late, or (None, None) for an ideal sensor. resynthesize(delay) gives the same sea
    ``delay`` s late exactly (a synthetic source); without it the record is interpolated (`delayed_record`)."""
    if sensor.is_ideal:
        return None, None
    if sensor.latency_s == 0:
        late = (z, zdot)
    elif resynthesize is not None:
        late = resynthesize(sensor.latency_s)
    else:
        late = tuple(delayed_record(x, dt, sensor.latency_s) for x in (z, zdot))
    return sensor.scale * late[0], sensor.scale * late[1]
