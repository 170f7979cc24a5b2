"""Robust training's plants in the env: each env's own winch, sensor and drive delay, drawn from a
`ahc.plant.distribution.PlantDistribution` at each of its resets, and stepped with its own exact
`WinchStepper`'s exact maps, stacked: one batched step for all the envs' plants (the compiled kernel holds
one winch for the batch)."""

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
        self.draws: list[PlantDraw | None] = [None] * batch
        kw = dict(dtype=dtype, device=device)
        # (B, len(ranges)): each env's drawn values on [-1, 1] (`PlantDistribution.context`), replaced, not
        # written into, at a restart: earlier outputs hold it
        self.context = torch.zeros(batch, len(distribution.ranges), **kw)
        # per env: the swash's sub-step law (a, b, bound), PG (n, 2) of its held-command step, and the held
        # step's feature-major maps x' = c + W_x x + W_p p + W_d d (`WinchStepper.held_maps`)
        self._a, self._b, self._lim = (torch.zeros(batch, **kw) for _ in range(3))
        self._PG = torch.zeros(batch, n_substeps, 2, **kw)
        self._W_x, self._W_p = torch.zeros(batch, 4, 4, **kw), torch.zeros(batch, 4, n_substeps, **kw)
        self._W_d, self._c = torch.zeros(batch, 4, **kw), torch.zeros(batch, 4, **kw)

    @property
    def draws_sensor(self) -> bool:
        """Whether the envs' sensors can differ from an ideal one."""
        return not self.sensor.is_ideal or bool({"sensor_latency_s", "sensor_scale"} & set(self.distribution.ranges))

    def restart(self, ids: torch.Tensor, generator: torch.Generator) -> list[PlantDraw]:
        """Draw envs ``ids``' plants for their next episode."""
        draws = self.distribution.draw(len(ids), self.design, self.sensor, self.actuator, self.substep_s, generator)
        values = [self.distribution.context(draw, self.substep_s) for draw in draws]
        self.context = self.context.index_put((ids.to(self.context.device),),
                                              torch.tensor(values, dtype=self.dtype, device=self.device))
        for i, draw in zip(ids.tolist(), draws):
            stepper = WinchStepper(draw.params, self.dt, self.n, dtype=self.dtype, device=self.device,
                                   check_finite=False)
            PG, W_x, W_p, W_d, c = stepper.held_maps()
            law = stepper.substep_matrices()
            self._a[i], self._b[i], self._lim[i] = law["a"], law["b"], law["x_p_max"]
            self._PG[i], self._W_x[i], self._W_p[i], self._W_d[i], self._c[i] = PG, W_x, W_p, W_d[:, 0], c[:, 0]
            self.draws[i] = draw
        return draws

    def step(self, x: torch.Tensor, u: torch.Tensor, d: torch.Tensor | None) -> torch.Tensor:
        """x (B, 4) a step on, each env on its own plant (`WinchStepper.step`'s arithmetic, batched over the
        plants); u (B,) held or (B, n_substeps) one command per sub-step; d (B,) held or None."""
        lim = self._lim[:, None]
        p0 = x[:, :1].clamp(-lim, lim)
        if u.dim() == 1:  # p_j = clamp(a^j p0 + (1 - a^j) u): exact, x_p is monotone within a step
            p = self._PG[..., 0] * p0 + self._PG[..., 1] * u[:, None]
        else:
            ps, pj, a, b = [], x[:, 0], self._a, self._b  # as WinchStepper: the recursion clamps each p_j
            for j in range(self.n):
                pj = (a * pj + b * u[:, j]).clamp(-self._lim, self._lim)
                ps.append(pj)
            p = torch.stack(ps, dim=1)
        p = p.clamp(-lim, lim)
        out = self._c + torch.bmm(self._W_x, x[:, :, None])[..., 0] + torch.bmm(self._W_p, p[:, :, None])[..., 0]
        return out if d is None else out + self._W_d * d[:, None]
