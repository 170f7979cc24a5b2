"""The commanded payload offset of the offset-tracking case (paper section 5.2, Fig. 7).

The paper tracks "an offset for a period of 200 s" without giving its profile; ours is: r = 0 until
``start``, a raised-cosine ramp of ``ramp`` s to ``amplitude``, held for ``hold`` s, and a ramp back:

    r(t) = A (1 - cos(pi tau / ramp)) / 2 on a ramp (tau the time into it), rdot its exact derivative.

Defaults: 1 m (positive up) from 100 s, 10 s ramps (peak rate pi A / (2 ramp) = 0.157 m/s, well
inside the winch's 1.125 m/s), 200 s held: the case ends at 320 s, inside any evaluation record.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch


@dataclass(frozen=True)
class OffsetProfile:
    """amplitude [m] (positive up), start, ramp, hold [s]."""

    amplitude: float = 1.0
    start: float = 100.0
    ramp: float = 10.0
    hold: float = 200.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.amplitude):
            raise ValueError(f"scenario.reference.amplitude must be finite [m], got {self.amplitude!r}")
        for key in ("start", "hold"):
            v = getattr(self, key)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"scenario.reference.{key} must be a finite number >= 0 s, got {v!r}")
        if not (math.isfinite(self.ramp) and self.ramp > 0):
            raise ValueError(f"scenario.reference.ramp must be a finite number > 0 s, got {self.ramp!r}")

    @property
    def end(self) -> float:
        """Time the offset is back to zero [s]."""
        return self.start + 2 * self.ramp + self.hold

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """r(t) [m] and rdot(t) [m/s] at times t [s]."""
        t = np.asarray(t, dtype=np.float64)
        A, T = self.amplitude, self.ramp
        up = np.clip((t - self.start) / T, 0.0, 1.0)
        down = np.clip((t - self.start - T - self.hold) / T, 0.0, 1.0)
        r = A * 0.5 * ((1 - np.cos(np.pi * up)) - (1 - np.cos(np.pi * down)))
        on_up = (up > 0) & (up < 1)
        on_down = (down > 0) & (down < 1)
        rdot = A * np.pi / (2 * T) * (
            np.where(on_up, np.sin(np.pi * up), 0.0) - np.where(on_down, np.sin(np.pi * down), 0.0)
        )
        return r, rdot


class OffsetReference:
    """A ``SignalSource`` (channels r [m], rdot [m/s]): the same profile for every environment."""

    channels = 2

    def __init__(self, profile: OffsetProfile, dt: float):
        self.profile, self.dt = profile, dt

    def sample(self, env_ids: torch.Tensor, n_samples: int, generator: torch.Generator) -> torch.Tensor:
        r, rdot = self.profile.evaluate(np.arange(n_samples) * self.dt)
        one = torch.as_tensor(np.stack([r, rdot], axis=-1))
        return one.expand(len(env_ids), n_samples, 2)
