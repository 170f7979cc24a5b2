"""GymHeaveEnv: Gymnasium's checker, identity with the TorchRL env it wraps, seeding."""

import numpy as np
import pytest
import torch

gym = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave, RecordedSignal  # noqa: E402
from ahc.envs.gymnasium_env import GymHeaveEnv  # noqa: E402

STEPS = 40


def _torchrl_env(seed=None, batch=1):
    """Random windows of 3 sine records with measurement noise: the generator drives all of it."""
    t = torch.arange(400, dtype=torch.float64) * 0.1
    a, w = torch.tensor([[0.3], [0.5], [0.8]]).double(), torch.tensor([[0.6], [0.8], [1.0]]).double()
    noise = RecordedSignal(0.01 * torch.randn(2, 400, 2, generator=torch.Generator().manual_seed(0)), 0.1)
    return HeaveCompensationEnv(RecordedHeave(a * torch.sin(w * t), a * w * torch.cos(w * t), 0.1),
                                EnvConfig(episode_steps=STEPS), batch_size=batch, noise=noise, seed=seed)


def _actions(n=STEPS):
    return np.random.default_rng(0).uniform(-10, 10, (n, 1)).astype(np.float32)


@pytest.mark.filterwarnings("ignore:.*(symmetric and normalized|infinity):UserWarning")  # the spaces by design
def test_gymnasium_check_env_passes():
    env = GymHeaveEnv(_torchrl_env())
    check_env(env, skip_render_check=True)
    assert env.observation_space == gym.spaces.Box(-np.inf, np.inf, (4,), np.float32)
    assert env.action_space == gym.spaces.Box(-10.0, 10.0, (1,), np.float32)


def test_rollout_is_identical_to_the_torchrl_env():
    env = GymHeaveEnv(_torchrl_env())
    obs, info = env.reset(seed=7)
    observations, rewards, truncs = [obs], [], []
    for u in _actions():
        obs, r, terminated, truncated, info = env.step(u)
        assert obs.shape == (4,) and obs.dtype == np.float32 and isinstance(r, float) and terminated is False
        observations.append(obs)
        rewards.append(r)
        truncs.append(truncated)
    ref = _torchrl_env(seed=7)
    td = ref.reset()
    expected_obs, expected_rewards = [td["observation"][0].numpy()], []
    for u in _actions():
        td = ref.step(td.set("action", torch.as_tensor(u)[None]))["next"]
        expected_obs.append(td["observation"][0].numpy())
        expected_rewards.append(td["reward"][0, 0].item())
        comp = (td["winch_state"][0, 3] + td["heave"][0, 0]).item()
    np.testing.assert_array_equal(np.stack(observations), np.stack(expected_obs))
    assert rewards == expected_rewards
    assert info["compensated"] == comp and info["time"] == pytest.approx(STEPS * 0.1)
    assert truncs == [False] * (STEPS - 1) + [True]
    with pytest.raises(RuntimeError, match="reset the env"):
        env.step(_actions(1)[0])


def test_seeding_reproduces_and_unseeded_resets_continue_the_generator():
    env = GymHeaveEnv(_torchrl_env())

    def episode(seed):
        obs = [env.reset(seed=seed)[0]]
        rewards = []
        for u in _actions(10):
            o, r, *_ = env.step(u)
            obs.append(o)
            rewards.append(r)
        return np.stack(obs), rewards

    first, again, other = episode(3), episode(3), episode(4)
    np.testing.assert_array_equal(first[0], again[0])
    assert first[1] == again[1]
    assert not np.array_equal(first[0], other[0])
    env.reset(seed=3)
    assert not np.array_equal(env.reset()[0], first[0][0])  # no seed: the generator goes on


def test_refuses_batched_envs_and_builds_the_paper_env():
    with pytest.raises(ValueError, match="wraps one float32 env"):
        GymHeaveEnv(_torchrl_env(batch=2))
    env = GymHeaveEnv.paper_moderate(seed=0, pool_records=2, pool_duration=400.0)
    assert env.env.config == EnvConfig() and env.env.heave_source.random_window
    obs, _ = env.reset(seed=0)
    assert np.isfinite(obs).all() and np.isfinite(env.step(np.zeros(1, np.float32))[1])
