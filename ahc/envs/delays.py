"""The env's sensor and drive delays, per env (the ``sensor`` and ``actuator`` groups in the TorchRL env).

The sensor: at t_k an env observes scale * z_winch(t_k - latency) and its rate likewise, read off the
episode's own heave record by linear interpolation (exact when the latency is a whole number of steps), its
first sample held before the record starts (`ahc.sensor.delayed_record`'s rule). The drive: the command sent
at t_k reaches the swash plate ``delay`` sub-steps later; over sub-step j of a step the swash follows the
command sent back_j = ceil((delay - j) / n) steps earlier (`ahc.plant.arriving_command`), 0 before an env's
first command arrives.
"""

from __future__ import annotations

import math

import numpy as np
import torch

from ahc.plant import ActuatorConfig, delay_substeps
from ahc.sensor import SensorConfig, delayed_record


def env_sensor_and_drive(sensor: SensorConfig | None, actuator: ActuatorConfig | None, dt: float,
                         n_substeps: int) -> tuple[SensorConfig, int]:
    """(the sensor, the drive's delay in sub-steps) the env can run, or a ValueError naming the key: an
    ideal-kind sensor sampled at the env's step, latencies whole numbers of sub-steps of dt / n_substeps."""
    sensor, actuator = sensor or SensorConfig(), actuator or ActuatorConfig()
    if sensor.kind != "ideal":
        raise ValueError(f"sensor={sensor.kind}: the env's sensor is sensor=ideal (latency_s, scale); "
                         "the MRU runs in ahc-evaluate only")
    if sensor.samples_per_step(dt) != 1:
        raise ValueError(f"sensor.rate_hz = {sensor.rate_hz!r}: the env samples its sensor at its step "
                         f"({1 / dt:g} Hz); leave sensor.rate_hz null")
    h = dt / n_substeps
    delay_substeps(sensor.latency_s, h, "sensor.latency_s")
    return sensor, delay_substeps(actuator.latency_s, h, "actuator.latency_s")


def sensed_record(values: torch.Tensor, sensor: SensorConfig, dt: float) -> torch.Tensor:
    """values (..., K, channels) on t_k = k dt [s] -> scale * values(t_k - latency_s) (`delayed_record`:
    interpolated, the first sample held before t_0)."""
    if sensor.latency_s == 0:
        return sensor.scale * values
    k, channels = values.shape[-2:]
    flat = values.reshape(-1, k, channels).double().cpu().numpy()
    late = np.stack([delayed_record(flat[..., c], dt, sensor.latency_s) for c in range(channels)], axis=-1)
    return sensor.scale * torch.as_tensor(late.reshape(values.shape), dtype=values.dtype, device=values.device)


class CommandBuffer:
    """Each env's last commands (steps, B): the swash's command per sub-step under each env's drive delay
    (``delays`` (B,) sub-steps of ``n_substeps`` per step; `set_delays` changes an env's), up to
    ``max_delay`` sub-steps."""

    def __init__(self, delays: torch.Tensor, n_substeps: int, max_delay: int, dtype: torch.dtype, device=None):
        self.n, self.device = n_substeps, device
        self.sent = torch.zeros(math.ceil(max_delay / n_substeps) + 1, len(delays), dtype=dtype, device=device)
        self.back = torch.zeros(n_substeps, len(delays), dtype=torch.int64, device=device)
        self.set_delays(torch.arange(len(delays)), delays)

    def set_delays(self, ids: torch.Tensor, delays: torch.Tensor) -> None:
        """Envs ``ids`` get drive delays ``delays`` [sub-steps] and have sent nothing yet."""
        j = torch.arange(self.n, device=self.device)[:, None]
        self.back[:, ids] = -torch.div(j - delays.to(self.device)[None], self.n, rounding_mode="floor")
        self.sent[:, ids] = 0.0

    @property
    def held(self) -> bool:
        """One command over each whole step for every env (whole-step delays, the same for all)."""
        return bool((self.back == self.back[0, 0]).all())

    def __call__(self, u: torch.Tensor) -> torch.Tensor:
        """Send u (B,); the swash's commands over this step: (B,) if held, else (B, n_substeps)."""
        self.sent = torch.cat([u[None], self.sent[:-1]])
        if self.held:
            return self.sent[self.back[0, 0]]
        return self.sent.gather(0, self.back).T
