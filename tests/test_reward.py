"""Eq. (26) by hand."""

import pytest
import torch

from ahc.envs import compensation_reward, squared_reward


@pytest.mark.parametrize(
    "e,edot,expected",
    [(0.0, 0.0, 1.0), (0.01, -0.2, 1 - 0.2 - 0.2), (-0.05, 0.1, 1 - 1.0 - 0.1),
     (0.0501, 0.0, -0.501), (-0.3, 0.5, -3.0 - 1.0), (2.0, -1.0, -20.0 - 2.0)],
)
def test_reward_by_hand(e, edot, expected):
    r = compensation_reward(torch.tensor([e]), torch.tensor([edot]))
    assert r.item() == pytest.approx(expected, abs=1e-6)


def test_reward_keeps_shape_and_dtype():
    c = torch.zeros(3, 5, dtype=torch.float64)
    r = compensation_reward(c, c)
    assert r.shape == (3, 5) and r.dtype == torch.float64 and (r == 1).all()


@pytest.mark.parametrize("e,scale,expected", [(0.0, 0.05, 0.0), (0.1, 0.05, -4.0), (-0.02, 0.01, -4.0),
                                              (0.3, 0.1, -9.0)])
def test_squared_reward_by_hand(e, scale, expected):
    assert squared_reward(torch.tensor([e]), scale).item() == pytest.approx(expected, rel=1e-6)


def test_squared_reward_prefers_a_spread_error_where_eq26_prefers_it_concentrated():
    """0.2 m at one step and none at the next, or 0.1 m at both (no rate error): by hand, eq. (26)
    gives -10 * 0.2 + 1 = -1 and 2 * (-10 * 0.1) = -2, the squared reward -(0.2 / 0.05)^2 = -16 and
    2 * -(0.1 / 0.05)^2 = -8."""
    one, two = torch.tensor([0.2, 0.0]), torch.tensor([0.1, 0.1])
    zero = torch.zeros(2)
    assert compensation_reward(one, zero).sum().item() == pytest.approx(-1.0)
    assert compensation_reward(two, zero).sum().item() == pytest.approx(-2.0)
    assert squared_reward(two, 0.05).sum().item() == pytest.approx(-8.0)
    assert squared_reward(one, 0.05).sum().item() == pytest.approx(-16.0)


def test_the_relative_reward_scales_the_error_by_each_episodes_heave():
    """env.reward=relative: r = -(e / sigma_z)^2 within sigma_z, -(2 |e| / sigma_z - 1) beyond, sigma_z the
    RMS heave of the env's own episode history. With the winch held still (u = 0, from equilibrium) nothing
    is compensated, e = z_w + z_winch, and the slight and the very rough sea (sigma_z 20 times apart)
    score alike; both kernels agree."""
    from ahc.config import build_heave_model
    from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
    from ahc.evaluation.harness import synthetic_heave
    from ahc.ocean.spectra import PAPER_SEA_STATES

    models = {s: build_heave_model(PAPER_SEA_STATES[s], {}, {}) for s in ("slight", "very_rough")}
    _, _, z, zdot = synthetic_heave(models, [1], 50.0, 0.1, 0.1)
    rewards = {}
    for kernel in ("numba", "torch"):
        env = HeaveCompensationEnv(
            RecordedHeave(torch.as_tensor(z), torch.as_tensor(zdot), 0.1, random_window=False),
            EnvConfig(episode_steps=400, reward="relative", initial_state="equilibrium", kernel=kernel),
            batch_size=2, seed=0, dtype=torch.float64)
        td = env.rollout(400, lambda td: td.set("action", torch.zeros(2, 1, dtype=torch.float64)),
                         break_when_any_done=False)
        rewards[kernel] = td["next", "reward"][..., 0]
    torch.testing.assert_close(rewards["numba"], rewards["torch"], rtol=0, atol=1e-12)
    e = td["next", "winch_state"][..., 3] + td["next", "heave"][..., 0]
    sigma = torch.as_tensor(z[:, :401]).square().mean(-1).sqrt()  # the 401 samples of the episode window
    x = (e / sigma[:, None]).abs()
    torch.testing.assert_close(rewards["numba"], torch.where(x <= 1, -x**2, 1 - 2 * x))
    mean = rewards["numba"].mean(-1)
    assert sigma[1] > 20 * sigma[0] and abs(mean[0] - mean[1]) < 0.15 and -1.2 < mean.min() < mean.max() < -0.7


@pytest.mark.parametrize("ratio, expected", [(0.1, -0.01), (0.5, -0.25), (1.0, -1.0), (2.0, -3.0), (300.0, -599.0)])
def test_the_relative_reward_is_squared_within_sigma_and_linear_beyond(ratio, expected):
    from ahc.envs.reward import relative_reward

    r = relative_reward(squared_reward(torch.tensor([-ratio * 0.2], dtype=torch.float64), 0.2)).item()
    assert r == pytest.approx(expected, rel=1e-9)
