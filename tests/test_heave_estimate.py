"""KalmanHeaveObservation: the Kalman estimator as a TorchRL transform equals the evaluation's estimator
(`KalmanHeaveEstimator.run`) on the same measurements, step for step, through refits and a partial reset, and
the env behind it runs the closed loop that ahc-evaluate runs behind the estimator."""

import numpy as np
import pytest
import torch
from torchrl.envs import TransformedEnv

from tensordict.nn import TensorDictModule

from ahc.agents import AgentConfig, make_agent
from ahc.config import build_heave_model
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave, RecordedSignal
from ahc.envs.heave_estimate import KalmanHeaveObservation
from ahc.envs.observation import ObservationLayout, history_transform
from ahc.estimation import EstimatorConfig, KalmanHeaveEstimator, noise_model
from ahc.evaluation.harness import exogenous, run_actor, run_policy, synthetic_heave, with_estimate
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.signals import PAPER_NOISE, FlatSpectrum, band_limited
from ahc.winch import WinchParams

DT, STEPS, BATCH = 0.1, 500, 3
NOISE = FlatSpectrum(1e-3, 3.14, 30.0)  # the paper's high noise


def _sources():
    """Three 120 s heave records of three random-phase sines in the wave band, and the high noise on both."""
    rng = np.random.default_rng(0)
    t = np.arange(1200) * DT
    w = np.array([0.5, 0.8, 1.1])
    amp, phase = rng.uniform(0.2, 0.6, (BATCH, 3)), rng.uniform(0, 2 * np.pi, (BATCH, 3))
    arg = w * t[:, None, None] + phase  # (K, B, 3)
    z = torch.as_tensor((amp * np.sin(arg)).sum(-1).T)
    zdot = torch.as_tensor((amp * w * np.cos(arg)).sum(-1).T)
    noise = band_limited(NOISE, BATCH, 119.9, DT, torch.Generator().manual_seed(1), channels=2)
    return RecordedHeave(z, zdot, DT, random_window=False), RecordedSignal(noise, DT, False, "noise")


def _rollout(estimator=None, reset_at=None):
    """(observations (T + 1, B, 4), resets) of an episode under a fixed action sequence; with ``reset_at``,
    env 1 alone is reset after that many steps (its next episode starts from the record's start again)."""
    heave, noise = _sources()
    env = HeaveCompensationEnv(heave, EnvConfig(dt=DT, episode_steps=STEPS, noise_on="heave"), batch_size=BATCH,
                               noise=noise, seed=3)
    if estimator is not None:
        env = TransformedEnv(env, KalmanHeaveObservation(estimator, STEPS))
    actions = 0.5 * torch.sin(torch.arange(STEPS, dtype=torch.float32) * 0.3)
    td = env.reset()
    out = [td["observation"].clone()]
    for k in range(STEPS - 1):
        td = env.step(td.set("action", torch.full((BATCH, 1), actions[k].item()))).get("next")
        if reset_at is not None and k + 1 == reset_at:
            reset = env.reset(td.clone().set("_reset", torch.tensor([[False], [True], [False]])))
            td.set("observation", torch.where(torch.tensor([[False], [True], [False]]), reset["observation"],
                                              td["observation"]))
        out.append(td["observation"].clone())
    return torch.stack(out).double().numpy()


def _estimator():
    return KalmanHeaveEstimator(EstimatorConfig(kind="kalman"), DT, NOISE.density, (NOISE.omega_min,
                                                                                    NOISE.omega_max))


def test_the_transform_equals_the_evaluations_estimator_through_its_refits():
    """500 steps hold the fits at 20 and 40 s: the transform's heave and rate equal `run` on the raw
    measurement to float32 rounding, and the winch's channels pass through."""
    est = _estimator()
    raw, filtered = _rollout(), _rollout(est)
    z_hat, zdot_hat = est.run(raw[..., 2].T, raw[..., 3].T)
    np.testing.assert_allclose(filtered[..., 2], z_hat.T, atol=2e-6)
    np.testing.assert_allclose(filtered[..., 3], zdot_hat.T, atol=2e-6)
    np.testing.assert_array_equal(filtered[..., :2], raw[..., :2])
    # the check sees a shift of one step: the estimate one sample late is 10x the tolerance off
    assert np.abs(filtered[1:, :, 2] - z_hat.T[:-1]).max() > 1e-2
    # and the estimate is not the measurement: the high noise is mostly gone
    assert np.abs(filtered[..., 2] - raw[..., 2]).max() > 1e-2


def test_a_reset_env_restarts_its_filter_and_the_others_carry_on():
    est = _estimator()
    reset_at = 250
    raw, filtered = _rollout(reset_at=reset_at), _rollout(est, reset_at=reset_at)
    for row, start in ((0, 0), (1, reset_at), (2, 0)):
        z_hat, zdot_hat = est.run(raw[start:, row, 2][None], raw[start:, row, 3][None])
        np.testing.assert_allclose(filtered[start:, row, 2], z_hat[0], atol=2e-6)
        np.testing.assert_allclose(filtered[start:, row, 3], zdot_hat[0], atol=2e-6)


def test_stepping_before_a_reset_and_past_the_episode_are_refused():
    est = _estimator()
    transform = KalmanHeaveObservation(est, 5)
    with pytest.raises(RuntimeError, match="reset the env"):
        transform._step(None, None)
    with pytest.raises(ValueError, match="episode_steps"):
        KalmanHeaveObservation(est, 0)


def test_the_env_behind_the_transform_is_the_evaluations_loop_behind_the_estimate():
    """What a policy trains on is what it is evaluated on: the env with the high noise on the heave channels
    and the transform (run_policy) takes the same actions and states as run_actor on `with_estimate`'s
    exo (the high noise, a 50 s first fit), with history and the drive's signals too."""
    models = {s: build_heave_model(PAPER_SEA_STATES[s], {"heading_deg": 90.0}, {}) for s in ("slight", "rough")}
    exo = exogenous(*synthetic_heave(models, [3], 120.0, 0.1, 0.1), 0.1, 0.1, PAPER_NOISE["high"])
    cfg = EstimatorConfig(kind="kalman", first_fit_s=50.0)
    estimated = with_estimate(exo, cfg, PAPER_NOISE["high"])
    layout = ObservationLayout(drive=True, history=3)
    agent = make_agent(AgentConfig(features="error", obs_scale=(0.01, 0.01, 0.5, 0.5)), 10.0, 2, layout=layout)
    policy = agent.policy().double()
    fast = run_actor(policy, estimated, WinchParams(), 10, 10.0, dtype=torch.float64, drive=True, history=3)
    module = TensorDictModule(policy, in_keys=["observation"], out_keys=["action"])
    density, band = noise_model(cfg, PAPER_NOISE["high"])
    slow = run_policy(module, exo, WinchParams(), 10, 10.0, transform=history_transform(3), drive=True,
                      estimator=KalmanHeaveEstimator(cfg, 0.1, density, band))
    np.testing.assert_allclose(fast.actions[:, :-1], slow.actions[:, :-1], atol=1e-7)
    np.testing.assert_allclose(fast.states, slow.states, atol=1e-8)
    raw = run_actor(policy, exo, WinchParams(), 10, 10.0, dtype=torch.float64, drive=True, history=3)
    assert np.abs(raw.actions[:, :-1] - slow.actions[:, :-1]).max() > 1e-2  # the estimate is what it acted on
