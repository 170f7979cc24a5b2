"""The drive's command delay: u_k, issued at t_k, reaches the swash plate latency_s later."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import torch

from ahc.plant.delay import check_latency


@dataclass(frozen=True)
class ActuatorConfig:
    """latency_s [s] >= 0: from the controller's command to the swash plate (drive electronics and field
    bus), a multiple of the plant sub-step. Until the first command arrives the swash is commanded to 0."""

    latency_s: float = 0.0

    def __post_init__(self) -> None:
        check_latency(self.latency_s, "actuator.latency_s")


def arriving_command(k: int, j: int, n_substeps: int, delay: int) -> int:
    """The index of the command the swash follows over sub-step j of step k (delay sub-steps late), or
    -1 before the first one arrives."""
    m = k * n_substeps + j - delay
    return m // n_substeps if m >= 0 else -1


class CommandQueue:
    """The swash commands of each control step for commands sent `delay` sub-steps late (a torch executor's
    view of `arriving_command`)."""

    def __init__(self, delay: int, n_substeps: int) -> None:
        self.delay, self.n = int(delay), int(n_substeps)
        self._sent: deque[torch.Tensor] = deque(maxlen=self.delay // self.n + 2)
        self._k = 0

    def __call__(self, u: torch.Tensor) -> torch.Tensor:
        """Send u_k (B,); returns what the swash follows over [t_k, t_k+1): (B,) held over the step, or
        (B, n_substeps) per sub-step when the delay is not a whole number of steps."""
        if self.delay == 0:
            return u
        self._sent.append(u)
        k, self._k = self._k, self._k + 1
        idx = [arriving_command(k, j, self.n, self.delay) for j in range(self.n)]
        cols = [self._sent[i - k - 1] if i >= 0 else torch.zeros_like(u) for i in idx]
        return cols[0] if self.delay % self.n == 0 else torch.stack(cols, dim=-1)
