"""A Gymnasium view of one `HeaveCompensationEnv` winch, for Stable-Baselines3 and other Gym users.

Needs the ``gymnasium`` package (not imported by ``ahc.envs``): ``from ahc.envs.gymnasium_env import GymHeaveEnv``.
Every step goes through the wrapped TorchRL env (``step`` then ``step_mdp``), so observations,
rewards and truncation are exactly the TorchRL env's: observation (4,) float32
[z_w - r (m), zdot_w - rdot (m/s), z_winch (m), zdot_winch (m/s)] as measured at t_k, action (1,)
u_p in [-u_max, u_max] held over [t_k, t_k+1) (the env clips), reward eq. (26). Episodes never
terminate; they truncate after ``episode_steps`` steps (then call ``reset``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch
from torchrl.envs.utils import step_mdp

from ahc.envs.heave_env import EnvConfig, HeaveCompensationEnv
from ahc.envs.sources import RecordedHeave


class GymHeaveEnv(gym.Env):
    """One winch of a ``HeaveCompensationEnv`` (batch_size 1, float32) as a ``gymnasium.Env``.

    ``info`` carries ``compensated``: the true compensated motion z_w + z_winch - r [m] at t_k,
    and ``time`` t_k [s].
    """

    metadata = {"render_modes": []}

    def __init__(self, env: HeaveCompensationEnv):
        if tuple(env.batch_size) != (1,) or env.dtype != torch.float32:
            raise ValueError(f"GymHeaveEnv wraps one float32 env, got batch_size={tuple(env.batch_size)}, "
                             f"dtype={env.dtype}")
        self.env, u = env, float(env.config.u_max)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (4,), np.float32)
        self.action_space = gym.spaces.Box(-u, u, (1,), np.float32)
        self._td = None

    @classmethod
    def paper_moderate(cls, seed: int = 0, pool_records: int = 16, pool_duration: float = 3000.0) -> "GymHeaveEnv":
        """The paper's moderate-sea training env as ``ahc-train`` builds it (KCS at 135 deg, EnvConfig()
        defaults): random windows of a pool of ``pool_records`` histories of ``pool_duration`` s."""
        from ahc.config import build_heave_model
        from ahc.ocean.spectra import PAPER_SEA_STATES

        cfg = EnvConfig()
        model = build_heave_model(PAPER_SEA_STATES["moderate"], {}, {})
        pool = RecordedHeave.from_model(model, pool_records, pool_duration, cfg.dt,
                                        torch.Generator().manual_seed(seed), random_window=True)
        return cls(HeaveCompensationEnv(pool, cfg, batch_size=1, seed=seed))

    def _out(self) -> tuple[np.ndarray, dict]:
        td = self._td
        comp = td["winch_state"][0, 3] + td["heave"][0, 0] - td["reference"][0, 0]
        return td["observation"][0].numpy().copy(), {"compensated": float(comp), "time": float(td["time"][0, 0])}

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        """A new episode; ``seed`` re-seeds the wrapped env's generator (histories, initial state)."""
        super().reset(seed=seed)
        if seed is not None:
            self.env.set_seed(int(seed))
        self._td = self.env.reset()
        return self._out()

    def step(self, action) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Apply u_p (shape (1,)) for one control step dt; returns (obs, reward, False, truncated, info)."""
        if self._td is None:
            raise RuntimeError("call reset() before step()")
        self._td.set("action", torch.as_tensor(np.asarray(action, dtype=np.float32).reshape(1, 1)))
        td = self.env.step(self._td)
        reward, truncated = float(td["next", "reward"][0, 0]), bool(td["next", "truncated"][0, 0])
        self._td = step_mdp(td, keep_other=False)
        obs, info = self._out()
        return obs, reward, False, truncated, info
