"""The Kalman heave estimator in the TorchRL env: a transform that replaces the observation's measured heave and
rate (z_winch, zdot_winch, channels 2 and 3) by their estimate, so that a policy trains behind the estimator it
is evaluated behind (ahc-evaluate's ``estimator=kalman``).

One filter per env, online: at the env's step k it does what `KalmanHeaveEstimator.run` does at sample k of
the episode. At the samples of the spectrum's fits (`EstimatorConfig.fit_indices` over the episode's
episode_steps + 1 observations) it refits the wave model on that env's measured heave so far and solves the
gain; then x_k = (I - K C) A x_k-1 + K y_k, and the observation gets the estimate read off x_k. It reads the
observation at t_k and nothing later; an env that resets starts its filter from zero on the prior's gain. Tested
equal to `KalmanHeaveEstimator.run` on the same measurements.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from tensordict import TensorDictBase
from torchrl.envs import Transform

from ahc.config_keys import check_count
from ahc.envs.observation import HEAVE_CHANNELS
from ahc.estimation.kalman import KalmanHeaveEstimator


@dataclass
class _Filters:
    """The envs' filters, kept off the nn.Module: x (B, n) the filtered states; f (B, n, n) = (I - K C) A and
    gain (B, n, 2) per env; z (B, episode_steps + 1) the measured heave so far [m]; k (B,) each env's sample."""

    x: torch.Tensor
    f: torch.Tensor
    gain: torch.Tensor
    z: np.ndarray
    k: np.ndarray


class KalmanHeaveObservation(Transform):
    """The observation's heave and rate [m, m/s] through ``estimator`` (at the env's step dt), one filter per
    env of an episode of ``episode_steps`` steps."""

    def __init__(self, estimator: KalmanHeaveEstimator, episode_steps: int, key: str = "observation"):
        super().__init__(in_keys=[key], out_keys=[key])
        check_count(episode_steps, "episode_steps")
        self.estimator, self.key = estimator, key
        self.n_samples = episode_steps + 1
        self.fits = frozenset(estimator.cfg.fit_indices(estimator.dt, self.n_samples))
        self.window = round(estimator.cfg.fit_window_s / estimator.dt)
        self.prior = self._closed_loop(estimator.gain(estimator.model.prior_intensities())[0])
        self.signal = torch.as_tensor(estimator.model.signal, dtype=torch.float64)
        self.filters: _Filters | None = None

    def _closed_loop(self, gain: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        """(F, K) as tensors: F = (I - K C) A."""
        est = self.estimator
        f = (np.eye(len(est.a)) - gain @ est.model.c) @ est.a
        return torch.as_tensor(f), torch.as_tensor(gain)

    def _restart(self, batch: int, ids: np.ndarray) -> None:
        """Zero the filters of envs ``ids`` on the prior's gain (all of them at the first reset)."""
        n = len(self.estimator.a)
        if self.filters is None or len(self.filters.k) != batch:
            self.filters = _Filters(torch.zeros(batch, n, dtype=torch.float64), self.prior[0].repeat(batch, 1, 1),
                                    self.prior[1].repeat(batch, 1, 1), np.zeros((batch, self.n_samples)),
                                    np.zeros(batch, dtype=np.int64))
            return
        s = self.filters
        index = torch.as_tensor(ids, dtype=torch.int64)
        s.x[index], s.f[index], s.gain[index], s.k[ids] = 0.0, self.prior[0], self.prior[1], 0

    def _filter(self, obs: torch.Tensor, rows: np.ndarray) -> torch.Tensor:
        """The observation (B, n_obs) with the heave channels of envs ``rows`` replaced by their estimate,
        each of their filters advanced by its sample; the other rows as they are."""
        s, est = self.filters, self.estimator
        if obs.ndim != 2 or obs.shape[0] != len(s.k):
            raise ValueError(f"KalmanHeaveObservation filters a batch of {len(s.k)} observations (B, n), got "
                             f"{tuple(obs.shape)}")
        k = s.k[rows]
        if len(k) and k.max() >= self.n_samples:
            raise RuntimeError(f"an episode ran past the {self.n_samples - 1} steps the estimator was built for")
        channels, index = list(HEAVE_CHANNELS), torch.as_tensor(rows)
        y = obs[index][:, channels].detach().to("cpu", torch.float64)
        s.z[rows, k] = y[:, 0].numpy()
        for row, k0 in zip(rows, k):
            if k0 in self.fits and k0 > 0:
                past = s.z[row, max(0, k0 - self.window):k0 + 1][::-est.fit_stride][::-1]
                gain, _ = est.gain(est.model.fit_intensities(past, est.dt * est.fit_stride))
                s.f[row], s.gain[row] = self._closed_loop(gain)
        x = (s.f[index] @ s.x[index, :, None] + s.gain[index] @ y[:, :, None])[:, :, 0]
        s.x[index] = x
        s.k[rows] += 1
        out = obs.clone()
        out[index[:, None], torch.as_tensor(channels)] = (x @ self.signal.T).to(obs.device, obs.dtype)
        return out

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        """The reset envs' filters start again from their first sample; the others' stand (TorchRL keeps their
        observation from before the reset)."""
        obs = tensordict_reset.get(self.key)
        mask = tensordict.get("_reset", None) if tensordict is not None else None
        batch = obs.shape[0]
        ids = np.arange(batch) if mask is None else np.flatnonzero(mask.reshape(-1).cpu().numpy())
        self._restart(batch, ids)
        return tensordict_reset.set(self.key, self._filter(obs, ids))

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        if self.filters is None:
            raise RuntimeError("KalmanHeaveObservation: reset the env before stepping it")
        obs = next_tensordict.get(self.key)
        return next_tensordict.set(self.key, self._filter(obs, np.arange(obs.shape[0])))
