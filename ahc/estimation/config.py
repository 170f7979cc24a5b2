"""The ``estimator`` group: what stands between the motion sensor's noisy heave and the controller."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from ahc.config_keys import check_count, is_number

ESTIMATOR_KINDS = ("none", "kalman", "wiener", "lowpass")


def _positive(value: Any) -> bool:
    return is_number(value) and math.isfinite(value) and value > 0


@dataclass(frozen=True)
class EstimatorConfig:
    """kind: ``none`` (the controller acts on the raw measurement), ``kalman`` (`ahc.estimation.kalman`),
    ``wiener`` (`ahc.estimation.wiener`) or ``lowpass`` (a Butterworth low-pass, for comparison).

    kalman, the wave model: ``modes`` damped oscillators log-spaced on [omega_min, omega_max] [rad/s] with
    damping ratio ``damping``, their sum through a Butterworth low-pass of ``rolloff_order`` at omega_max;
    their intensities are fitted to the measured heave's spectrum at ``first_fit_s`` [s], twice as late
    each time until ``fit_window_s`` [s], then every ``refit_s`` [s], on the latest fit_window_s of
    samples (Welch, segments of up to ``segment_s`` [s]); before the first fit the model holds
    ``prior_rms`` [m] spread evenly over its modes.
    kalman, the noise model: a flat density ``noise_density`` [m^2 s/rad on the heave, (m/s)^2 s/rad on its
    rate] on ``noise_band`` [lo, hi] [rad/s], as a Butterworth high-pass of ``noise_order`` at lo and a
    first-order low-pass at hi; null: the ``noise`` group's (the sensor's data sheet); 0: no noise model.
    wiener: the best causal filter (`ahc.estimation.floor.wiener_weights`) over the last ``memory_s`` [s]
    of samples ``tap_step_s`` [s] apart, on the measured spectrum (the same fits, the same noise keys and
    prior as kalman's, the noise with its sharp edges).
    lowpass: ``cutoff`` [rad/s] and ``order`` of a Butterworth low-pass on the heave and its rate.
    """

    kind: str = "none"
    modes: int = 8
    omega_min: float = 0.25
    omega_max: float = 1.5
    damping: float = 0.1
    rolloff_order: int = 6
    noise_density: float | None = None
    noise_band: tuple[float, float] | None = None
    noise_order: int = 6
    first_fit_s: float = 20.0
    fit_window_s: float = 600.0
    refit_s: float = 1800.0
    segment_s: float = 100.0
    prior_rms: float = 0.1
    memory_s: float = 30.0
    tap_step_s: float = 0.05
    cutoff: float = 1.5
    order: int = 2

    def __post_init__(self) -> None:
        if self.kind not in ESTIMATOR_KINDS:
            raise ValueError(f"estimator.kind must be one of {ESTIMATOR_KINDS}, got {self.kind!r}")
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("modes", "rolloff_order", "noise_order", "order"):
                least = 2 if f.name == "rolloff_order" else 1  # the rate is read off the low-pass's state
                check_count(value, f"estimator.{f.name}", least)
            elif f.name == "noise_density":
                if value is not None and not (is_number(value) and math.isfinite(value) and value >= 0):
                    raise ValueError(f"estimator.noise_density must be null or a finite number >= 0 "
                                     f"[m^2 s/rad], got {value!r}")
            elif f.name == "noise_band":
                if value is not None:
                    band = list(value) if isinstance(value, (list, tuple)) else None
                    if not (band and len(band) == 2 and all(_positive(v) for v in band) and band[0] < band[1]):
                        raise ValueError(f"estimator.noise_band must be null or [lo, hi] with 0 < lo < hi "
                                         f"[rad/s], got {value!r}")
                    object.__setattr__(self, "noise_band", (float(band[0]), float(band[1])))
            elif f.name != "kind" and not _positive(value):
                unit = "" if f.name == "damping" else " [rad/s]" if "omega" in f.name or f.name == "cutoff" \
                    else " [m]" if f.name == "prior_rms" else " [s]"
                raise ValueError(f"estimator.{f.name} must be a finite number > 0{unit}, got {value!r}")
        if self.omega_min >= self.omega_max:
            raise ValueError(f"estimator.omega_min = {self.omega_min} must be below estimator.omega_max = "
                             f"{self.omega_max} [rad/s]")
        if self.first_fit_s > self.fit_window_s:
            raise ValueError(f"estimator.first_fit_s = {self.first_fit_s} s must be <= estimator.fit_window_s "
                             f"= {self.fit_window_s} s")

    def fit_indices(self, dt: float, n_samples: int) -> list[int]:
        """Sample indices (at dt [s]) of the spectrum's fits: first_fit_s, twice as late each time up to
        fit_window_s, then every refit_s."""
        times, t = [], self.first_fit_s
        while t < self.fit_window_s:
            times.append(t)
            t *= 2
        t = self.fit_window_s
        while t < (n_samples - 1) * dt + 1e-9:
            times.append(t)
            t += self.refit_s
        return [k for k in dict.fromkeys(round(t / dt) for t in times) if k < n_samples]

    def fit_spans(self, dt: float, n_samples: int) -> list[tuple[int, int]]:
        """[k0, k1) spans of samples (at dt [s]) that each run on one fit: the prior's up to the first fit,
        then each fit's up to the next (`fit_indices`)."""
        fits = self.fit_indices(dt, n_samples)
        return list(zip([0, *fits], [*fits, n_samples]))
