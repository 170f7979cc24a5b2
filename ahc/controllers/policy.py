"""A `LinearLaw` as a TorchRL policy over the env's keys.

in_keys: ``observation``, ``reference``, ``winch_state`` (its x_p and dp: the winch's own sensors)
and, for a law with state, ``controller_state``; out_keys: ``action`` and ``("next",
"controller_state")``, the convention of TorchRL's recurrent modules. The env then needs the
`controller_primer` transform, which zeroes the state at every reset:

    env = TransformedEnv(env, controller_primer(law))
    rollout = env.rollout(n, controller_policy(law))

The env's dt must equal the law's (the laws are continuous ones discretised at their own step).
"""

from __future__ import annotations

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.data import Unbounded
from torchrl.envs import TensorDictPrimer

from ahc.controllers.law import LinearLaw

STATE_KEY = "controller_state"


class LinearLawModule(nn.Module):
    """Batched `LinearLaw.step`: (observation (B, 4), reference (B, 2), winch_state (B, 4)[, state (B, n)])
    -> action (B, 1)[, next state (B, n)]."""

    def __init__(self, law: LinearLaw, dtype: torch.dtype = torch.float32):
        super().__init__()
        self.law = law
        kw = dict(dtype=dtype)
        for key in ("A", "B", "C", "D", "F", "b0", "switch_state", "switch_meas"):
            self.register_buffer(key, torch.as_tensor(getattr(law, key), **kw))

    @staticmethod
    def measurements(observation, reference, winch_state) -> torch.Tensor:
        """The law's y (B, M) (`ahc.controllers.law.MEASUREMENTS`): the observation's first 4 channels (its
        measurements), the reference and the winch's x_p and dp."""
        return torch.cat([observation[..., :4], reference, winch_state[..., :2]], dim=-1)

    def command(self, y: torch.Tensor, state: torch.Tensor | None = None) -> torch.Tensor:
        """u_k (B,) of measurements y (B, M) and law state (B, n), clipped to +-u_max."""
        law, y = self.law, y.to(self.D.dtype)
        v = y @ self.D + law.u0
        sig = y @ self.switch_meas
        if state is not None:
            v = v + state @ self.C
            sig = sig + state @ self.switch_state
        if law.switch_gain:
            v = v + law.switch_gain * (sig / law.switch_width).clamp(-1.0, 1.0)
        return v.clamp(-law.u_max, law.u_max)

    def advance(self, state: torch.Tensor, y: torch.Tensor, u: torch.Tensor) -> torch.Tensor:
        """s_{k+1} (B, n) from s_k, y_k and the command u_k (B,) applied over the step."""
        return state @ self.A.T + y.to(self.D.dtype) @ self.B.T + u[..., None] * self.F + self.b0

    def forward(self, observation, reference, winch_state, state=None):
        y = self.measurements(observation, reference, winch_state)
        u = self.command(y, None if state is None else state.to(self.D.dtype))
        action = u[..., None].to(observation.dtype)
        if state is None:
            return action
        return action, self.advance(state.to(self.D.dtype), y, u).to(state.dtype)


def controller_policy(law: LinearLaw, dtype: torch.dtype = torch.float32) -> TensorDictModule:
    """The law as a TensorDictModule over the env's keys (see the module docstring)."""
    keys = ["observation", "reference", "winch_state"]
    if law.n_states == 0:
        return TensorDictModule(LinearLawModule(law, dtype), in_keys=keys, out_keys=["action"])
    return TensorDictModule(
        LinearLawModule(law, dtype), in_keys=[*keys, STATE_KEY], out_keys=["action", ("next", STATE_KEY)]
    )


def controller_primer(law: LinearLaw, dtype: torch.dtype = torch.float32) -> TensorDictPrimer:
    """The env transform that holds the law's state (zero at reset); harmless for a static law."""
    return TensorDictPrimer(
        {STATE_KEY: Unbounded(shape=(max(law.n_states, 1),), dtype=dtype)}, expand_specs=True
    )
