"""Random wave components of an irregular long-crested sea (paper eqs. 2-4).

omega_n = n d_omega with d_omega = 2 pi / T_rep (n = 1..N), amplitude A_n = sqrt(2 S(omega_n) d_omega)
evaluated at the grid frequency (eq. 3), phase U(-pi, pi), and frequency jitter
omega_n <- omega_n + X d_omega with X ~ U(-0.5, 0.5) (eq. 4) so the record does not repeat.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
import torch

from ahc.config_keys import is_number
from ahc.ocean.spectra import SeaState
from ahc.ocean.synthesis import sum_of_cosines


@dataclass(frozen=True)
class WavesConfig:
    """The ``waves`` group: records of ``duration`` s sampled every ``dt`` s, synthesised from components
    on the grid d_omega = 2 pi / ``repeat_period`` s (null: the duration), ``n_components`` of them (null:
    repeat_period / dt + 1), those outside [``omega_min``, ``omega_max``] rad/s dropped, ``jitter``: eq. 4's
    frequency jitter."""

    duration: float = 10000.0
    dt: float = 0.1
    repeat_period: float | None = None
    n_components: int | None = None
    omega_min: float = 0.0
    omega_max: float = math.inf
    jitter: bool = True

    def __post_init__(self) -> None:
        for key in ("duration", "dt"):
            _require_positive(getattr(self, key), f"waves.{key}", "a finite number > 0 s")
        if self.dt > self.duration:
            raise ValueError(f"waves.dt ({self.dt} s) must not exceed waves.duration ({self.duration} s)")
        if self.repeat_period is not None:
            _require_positive(self.repeat_period, "waves.repeat_period", "null or a finite number > 0 s")
        period_key = "waves.duration" if self.repeat_period is None else "waves.repeat_period"
        steps = (self.repeat_period or self.duration) / self.dt
        if abs(steps - round(steps)) > 1e-6 * steps:
            raise ValueError(f"{period_key} ({self.repeat_period or self.duration} s, the repeat period) must be "
                             f"a whole number of waves.dt = {self.dt} s")
        n = self.n_components
        if n is not None and not (isinstance(n, int) and not isinstance(n, bool) and n >= 1):
            raise ValueError(f"waves.n_components must be null or an integer >= 1, got {n!r}")
        lo, hi = self.omega_min, self.omega_max
        if not (is_number(lo) and is_number(hi) and math.isfinite(lo) and 0 <= lo < hi):
            raise ValueError(
                f"waves.omega_min and waves.omega_max [rad/s] must satisfy 0 <= omega_min < omega_max "
                f"(omega_min finite, omega_max may be .inf), got {lo!r}, {hi!r}"
            )
        if not isinstance(self.jitter, bool):
            raise ValueError(f"waves.jitter must be true or false, got {self.jitter!r}")

    def synthesis(self) -> dict:
        """The keys that shape the components (`WinchHeaveModel`'s), without duration and dt."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name not in ("duration", "dt")}


def _require_positive(v, key: str, allowed: str) -> None:
    if not (is_number(v) and math.isfinite(v) and v > 0):
        raise ValueError(f"{key} must be {allowed}, got {v!r}")


@dataclass(frozen=True)
class WaveComponents:
    """B independent realisations of N components on the grid d_omega (rad/s)."""

    d_omega: float
    index: torch.Tensor  # (N,) int64 grid index n
    amplitude: torch.Tensor  # (N,) m, float64
    phase: torch.Tensor  # (B, N) rad
    jitter: torch.Tensor  # (B, N) X in [-0.5, 0.5]

    @property
    def omega(self) -> torch.Tensor:
        """(B, N) jittered frequencies, rad/s."""
        return (self.index.to(self.jitter.dtype) + self.jitter) * self.d_omega

    def complex_amplitude(self) -> torch.Tensor:
        """(B, N) A_n exp(i phi_n): the elevation at the origin is Re sum c_n exp(i omega_n t)."""
        return self.amplitude * torch.exp(1j * self.phase)

    def synthesize(self, coeff: torch.Tensor, dt: float, n_samples: int) -> torch.Tensor:
        """Re sum_n coeff[b, n] exp(i omega[b, n] t_k) at t_k = k dt -> (B, n_samples)."""
        return sum_of_cosines(coeff, self.index, self.jitter, self.d_omega, dt, n_samples)


def sample_components(
    sea_state: SeaState,
    batch: int,
    repeat_period: float,
    n_components: int,
    generator: torch.Generator | Sequence[int],
    omega_min: float = 0.0,
    omega_max: float = math.inf,
    jitter: bool = True,
    device: torch.device | str | None = None,
) -> WaveComponents:
    """Draw B realisations: independent phases and jitters from one ``generator``, or from one
    seed per realisation (a sequence of B ints: realisation i then does not depend on the others).

    repeat_period T_rep [s] sets d_omega = 2 pi/T_rep; components n = 1..n_components are kept
    where omega_min <= n d_omega <= omega_max [rad/s].
    """
    if not (repeat_period > 0 and math.isfinite(repeat_period)):
        raise ValueError(f"waves.repeat_period must be a finite number > 0 s, got {repeat_period!r}")
    if n_components < 1:
        raise ValueError(f"waves.n_components must be >= 1, got {n_components!r}")
    if not (0 <= omega_min < omega_max):
        raise ValueError(
            f"waves.omega_min/omega_max must satisfy 0 <= omega_min < omega_max, "
            f"got {omega_min!r}, {omega_max!r}"
        )
    if batch < 1:
        raise ValueError(f"batch must be >= 1, got {batch!r}")
    d_omega = 2 * math.pi / repeat_period
    n = np.arange(1, n_components + 1)
    n = n[(n * d_omega >= omega_min) & (n * d_omega <= omega_max)]
    if n.size == 0:
        raise ValueError(
            f"no wave component between omega_min={omega_min} and omega_max={omega_max} rad/s "
            f"with d_omega={d_omega:.4g} rad/s and n_components={n_components}"
        )
    amplitude = np.sqrt(2 * sea_state.density(n * d_omega) * d_omega)
    if isinstance(generator, torch.Generator):
        u = torch.rand(2, batch, n.size, generator=generator, dtype=torch.float64)
    else:
        if len(generator) != batch:
            raise ValueError(f"got {len(generator)} seeds for {batch} realisations")
        u = torch.stack([
            torch.rand(2, n.size, generator=torch.Generator().manual_seed(int(s)), dtype=torch.float64)
            for s in generator
        ], dim=1)
    phase, x = (u[0] * 2 - 1) * math.pi, u[1] - 0.5
    if not jitter:
        x = torch.zeros_like(x)
    return WaveComponents(
        d_omega=d_omega,
        index=torch.as_tensor(n, dtype=torch.int64, device=device),
        amplitude=torch.as_tensor(amplitude, device=device),
        phase=phase.to(device),
        jitter=x.to(device),
    )
