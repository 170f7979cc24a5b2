"""A classical law beside the policy: the transform that gives a residual policy its base command.

A residual policy (``agent.base``, `ahc.agents.networks.make_actor`) applies u = clip(u_base + residual):
the base law, one of the `LinearLaw` controllers (PD, feedforward, LQI, sliding mode) designed on the
design winch, runs on the env's own measurements and its command u_base / u_max [-] is appended to the
observation as the frame's last channel (`ahc.envs.observation`). At t_k the law reads y_k (the
observation's measurements, the reference, the winch's x_p and dp, as `LinearLawModule.measurements`)
and its state s_k, both known at t_k; after the step its state advances with the command u_k that was
applied (clipped to u_max), so its anti-windup sees the residual's correction. An env that resets starts
its law from the zero state, as `controller_primer` does. `ahc.evaluation.harness.run_actor` runs the same
recursion; the zero residual reproduces `run_law` of the law alone (tested).
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Unbounded
from torchrl.envs import Transform

from ahc.controllers.law import LinearLaw
from ahc.controllers.policy import LinearLawModule


class BaseLawObservation(Transform):
    """Appends ``law``'s command / u_max to the observation (B, n_obs) -> (B, n_obs + 1), one law state per
    env; ``u_max`` [same unit as u_p]: the env's bound on the applied command."""

    def __init__(self, law: LinearLaw, u_max: float, key: str = "observation"):
        super().__init__(in_keys=[key], out_keys=[key])
        self.law, self.key, self.u_max = law, key, float(u_max)
        self.module = LinearLawModule(law, torch.float64)
        self.state: torch.Tensor | None = None  # (B, n) s_k (n = 0: a static law)
        self.y: torch.Tensor | None = None      # (B, M) y_k, kept for the state's update after the step

    def _observe(self, td: TensorDictBase, rows: torch.Tensor | None = None) -> TensorDictBase:
        """td's observation with the law's command appended (y_k and s_k of ``rows``, all if None, stored)."""
        obs = td.get(self.key)
        y = LinearLawModule.measurements(obs, td.get("reference"), td.get("winch_state")).to(torch.float64)
        if rows is None:
            self.y = y
        else:
            self.y[rows] = y[rows]
        u = self.module.command(self.y, self.state)
        return td.set(self.key, torch.cat([obs, (u / self.u_max)[:, None].to(obs.dtype)], dim=-1))

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        obs = tensordict_reset.get(self.key)
        if obs.ndim != 2:
            raise ValueError(f"BaseLawObservation runs on a batch of observations (B, n), got {tuple(obs.shape)}")
        mask = tensordict.get("_reset", None) if tensordict is not None else None
        batch, n = obs.shape[0], self.law.n_states
        if self.state is None or self.state.shape[0] != batch or mask is None:
            self.state, self.y = torch.zeros(batch, n, dtype=torch.float64), None
            return self._observe(tensordict_reset)
        rows = mask.reshape(-1).to("cpu", torch.bool)
        self.state[rows] = 0.0
        return self._observe(tensordict_reset, rows)

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        if self.state is None:
            raise RuntimeError("BaseLawObservation: reset the env before stepping it")
        u = tensordict.get("action")[..., 0].to(torch.float64).clamp(-self.u_max, self.u_max)
        self.state = self.module.advance(self.state, self.y, u)
        return self._observe(next_tensordict)

    def transform_observation_spec(self, observation_spec):
        spec = observation_spec[self.key]
        observation_spec[self.key] = Unbounded(shape=(*spec.shape[:-1], spec.shape[-1] + 1), dtype=spec.dtype,
                                               device=spec.device)
        return observation_spec
