"""Robust training's plants in the env: each env's own winch, sensor and drive delay, drawn from a
`ahc.plant.distribution.PlantDistribution` at each of its resets, and stepped with its own exact
`WinchStepper` (one small step per env: the compiled kernel holds one winch for the batch)."""

from __future__ import annotations

import torch

from ahc.plant import ActuatorConfig, delay_substeps
from ahc.plant.distribution import PlantDistribution, PlantDraw
from ahc.sensor import SensorConfig
from ahc.winch import WinchParams, WinchStepper


class PlantBank:
    """The B envs' plants around the ``design`` model and the ``sensor`` / ``actuator`` groups, at the env's
    step dt [s] of n_substeps."""

    def __init__(self, distribution: PlantDistribution, design: WinchParams, sensor: SensorConfig,
                 actuator: ActuatorConfig, dt: float, n_substeps: int, batch: int, dtype: torch.dtype, device=None):
        self.distribution, self.design, self.sensor, self.actuator = distribution, design, sensor, actuator
        self.dt, self.n, self.dtype, self.device = dt, n_substeps, dtype, device
        self.substep_s = dt / n_substeps
        longest = distribution.max_drive_delay_s
        self.max_drive_delay = delay_substeps(actuator.latency_s if longest is None else longest, self.substep_s,
                                              "train_plant.actuator_latency_s")
        self.steppers: list[WinchStepper | None] = [None] * batch
        self.draws: list[PlantDraw | None] = [None] * batch

    @property
    def draws_sensor(self) -> bool:
        """Whether the envs' sensors can differ from an ideal one."""
        return not self.sensor.is_ideal or bool({"sensor_latency_s", "sensor_scale"} & set(self.distribution.ranges))

    def restart(self, ids: torch.Tensor, generator: torch.Generator) -> list[PlantDraw]:
        """Draw envs ``ids``' plants for their next episode."""
        draws = self.distribution.draw(len(ids), self.design, self.sensor, self.actuator, self.substep_s, generator)
        for i, draw in zip(ids.tolist(), draws):
            self.steppers[i] = WinchStepper(draw.params, self.dt, self.n, dtype=self.dtype, device=self.device,
                                            check_finite=False)
            self.draws[i] = draw
        return draws

    def step(self, x: torch.Tensor, u: torch.Tensor, d: torch.Tensor | None) -> torch.Tensor:
        """x (B, 4) a step on, each env on its own plant; u (B,) or (B, n_substeps); d (B,) or None."""
        return torch.cat([s.step(x[i:i + 1], u[i:i + 1], None if d is None else d[i:i + 1])
                          for i, s in enumerate(self.steppers)])
