"""HeaveCompensationEnv: TorchRL specs, agreement with the winch run directly, time alignment."""

import math

import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave, RecordedSignal
from ahc.winch import WinchParams, WinchStepper


def _sine_heave(records=3, samples=400, dt=0.1):
    """Heave records z = a sin(w t + phase) with exact rate, one per record."""
    t = torch.arange(samples, dtype=torch.float64) * dt
    a = torch.tensor([0.3, 0.5, 0.8])[:records, None].double()
    w = torch.tensor([0.6, 0.8, 1.0])[:records, None].double()
    ph = torch.tensor([0.0, 1.0, 2.0])[:records, None].double()
    return a * torch.sin(w * t + ph), a * w * torch.cos(w * t + ph)


def _env(batch=2, steps=50, random_window=False, **kw):
    z, zdot = _sine_heave()
    cfg = EnvConfig(episode_steps=steps, **{k: kw.pop(k) for k in list(kw) if k in EnvConfig.__dataclass_fields__})
    return HeaveCompensationEnv(RecordedHeave(z, zdot, 0.1, random_window), cfg, batch_size=batch, **kw)


def test_check_env_specs():
    check_env_specs(_env(batch=4, random_window=True, seed=0))


def test_constant_action_rollout_matches_winch_and_reward_by_hand():
    env = _env(batch=2, steps=60, initial_state="zero", seed=0)
    td = env.rollout(60, policy=lambda td: td.set("action", torch.full((2, 1), 0.4)), break_when_any_done=False)
    stepper = WinchStepper(WinchParams(), 0.1, 10)
    x = torch.zeros(2, 4)
    z, zdot = _sine_heave()
    for k in range(60):
        x = stepper.step(x, torch.full((2,), 0.4))
        torch.testing.assert_close(td["next", "winch_state"][:, k], x)
    # observation k+1 = [z_w, zdot_w, z_winch, zdot_winch] at t_{k+1}; env i replays record i
    obs = td["next", "observation"].double().numpy()
    np.testing.assert_allclose(obs[..., 2], z[:2, 1:61].numpy(), atol=1e-6)
    np.testing.assert_allclose(obs[..., 3], zdot[:2, 1:61].numpy(), atol=1e-6)
    e = np.abs(obs[..., 0] + obs[..., 2])
    edot = np.abs(obs[..., 1] + obs[..., 3])
    expected = np.where(e <= 0.05, 1 - 20 * e - edot, -10 * e - 2 * edot)
    np.testing.assert_allclose(td["next", "reward"][..., 0].numpy(), expected, rtol=1e-5, atol=1e-5)
    # the paper's saturated rope speed: 1.125 x_p m/s; x_p -> 0.4 with T_w = 1 s
    assert td["next", "winch_state"][0, -1, 2].item() == pytest.approx(0.45, rel=0.01)


def test_episode_truncates_after_episode_steps():
    env = _env(batch=2, steps=5, seed=0)
    td = env.rollout(20, break_when_any_done=True)
    assert td.shape == (2, 5)
    assert td["next", "truncated"][:, -1].all() and not td["next", "truncated"][:, :-1].any()
    assert not td["next", "terminated"].any()
    torch.testing.assert_close(td["next", "time"][0, :, 0], torch.arange(1, 6) * 0.1)


def test_stepping_past_the_episode_end_asks_for_a_reset():
    env = _env(batch=2, steps=3, seed=0)
    td = env.reset()
    for _ in range(3):
        td = env.step(td.set("action", torch.zeros(2, 1))).get("next")
    with pytest.raises(RuntimeError, match="reset the env"):
        env.step(td.set("action", torch.zeros(2, 1)))
    td = env.reset(td.set("_reset", torch.tensor([[True], [False]])))  # env 1 is still finished
    with pytest.raises(RuntimeError, match="episode_steps = 3"):
        env.step(td.set("action", torch.zeros(2, 1)))


def test_same_seed_same_rollout_and_different_seed_differs():
    def run(seed):
        env = _env(batch=3, random_window=True, seed=seed)
        torch.manual_seed(123)  # rollout's random actions
        return env.rollout(30, break_when_any_done=False)

    a, b, c = run(7), run(7), run(8)
    assert torch.equal(a["next", "observation"], b["next", "observation"])
    assert not torch.equal(a["next", "observation"], c["next", "observation"])


def test_paper_initial_state_ranges():
    env = _env(batch=512, seed=1)
    x = env.reset()["winch_state"]
    lo, hi = x.min(0).values, x.max(0).values
    assert (lo >= torch.tensor([-1.0, -1.0, -0.1, 0.0])).all() and (hi <= torch.tensor([1.0, 1.0, 0.1, 1.0])).all()
    assert (hi - lo > torch.tensor([1.9, 1.9, 0.19, 0.95])).all()  # the whole range is used


def test_equilibrium_initial_state_holds_the_payload():
    env = _env(batch=1, initial_state="equilibrium", seed=0)
    td = env.rollout(50, policy=lambda td: td.set("action", torch.zeros(1, 1)), break_when_any_done=False)
    # dp = m g r / (D_m k eta_m) = 1000 * 9.8 * 0.5 / (4e-6 * 200 * 0.65) Pa holds the payload at rest
    assert td[0, 0]["winch_state"][1].item() == pytest.approx(1000 * 9.8 * 0.5 / (4e-6 * 200 * 0.65) / 1e6)
    assert td["next", "winch_state"][..., 2:].abs().max() < 1e-5
    zero = _env(batch=1, initial_state="zero", seed=0)
    sag = zero.rollout(50, policy=lambda td: td.set("action", torch.zeros(1, 1)), break_when_any_done=False)
    assert sag["next", "winch_state"][..., 3].abs().max() > 1e-3  # the zero state drops under gravity


def test_partial_reset_only_touches_masked_envs():
    env = _env(batch=3, seed=0)
    td = env.reset()
    for _ in range(10):
        td = env.step(td.set("action", torch.ones(3, 1))).get("next")
    before = td["winch_state"].clone()
    mask = torch.tensor([[False], [True], [False]])
    out = env.reset(td.set("_reset", mask))
    assert torch.equal(out["winch_state"][[0, 2]], before[[0, 2]])
    assert out["time"][:, 0].tolist() == pytest.approx([1.0, 0.0, 1.0])


def test_a_partial_reset_leaves_the_other_envs_on_their_course():
    """After a partial reset the envs' clocks differ (indexed reads); before, they share one
    (sliced reads): env 0 must not notice the switch."""
    def run(reset_env1_at):
        env = _env(batch=2, heave_rate="forward_difference", seed=5)
        td, obs = env.reset(), []
        for k in range(30):
            if k == reset_env1_at:
                td = env.reset(td.set("_reset", torch.tensor([[False], [True]])))
            td = env.step(td.set("action", torch.full((2, 1), math.sin(k)))).get("next")
            obs.append(td["observation"].clone())
        return torch.stack(obs), td

    plain, _ = run(None)
    mixed, last = run(10)
    torch.testing.assert_close(mixed[:, 0], plain[:, 0], rtol=0, atol=0)
    assert last["time"][:, 0].tolist() == pytest.approx([3.0, 2.0])


def test_forward_difference_option_sees_half_a_step_ahead():
    z, zdot = _sine_heave()
    env = _env(batch=2, heave_rate="forward_difference", seed=0)
    rate = env.reset()["observation"][1, 3].item()
    assert rate == pytest.approx(((z[1, 1] - z[1, 0]) / 0.1).item(), rel=1e-5)
    # record 1 is 0.5 sin(0.8 t + 1): the forward difference is the rate at t = dt/2, not at t = 0
    assert rate == pytest.approx(0.5 * 0.8 * math.cos(0.8 * 0.05 + 1.0), rel=1e-3)
    assert abs(rate - zdot[1, 0].item()) > 5e-3


def test_noise_is_measured_only_and_disturbance_enters_the_third_state():
    noise = torch.zeros(1, 400, 2)
    noise[..., 0], noise[..., 1] = 0.01, -0.02
    dist = torch.full((1, 400), 0.5)
    env = _env(batch=1, initial_state="zero", seed=0,
               noise=RecordedSignal(noise, 0.1, False, "noise"),
               disturbance=RecordedSignal(dist, 0.1, False, "disturbance"))
    td = env.rollout(20, policy=lambda td: td.set("action", torch.zeros(1, 1)), break_when_any_done=False)
    stepper, x = WinchStepper(WinchParams(), 0.1, 10), torch.zeros(1, 4)
    for _ in range(20):
        x = stepper.step(x, torch.zeros(1), torch.full((1,), 0.5))
    torch.testing.assert_close(td["next", "winch_state"][:, -1], x)
    obs, state = td["next", "observation"], td["next", "winch_state"]
    torch.testing.assert_close(obs[..., 0] - state[..., 3], torch.full((1, 20), 0.01))
    torch.testing.assert_close(obs[..., 1] - state[..., 2], torch.full((1, 20), -0.02))


@pytest.mark.parametrize("kernel", ["numba", "torch"])
def test_noise_on_heave_moves_the_noise_to_the_motion_sensors_channels(kernel):
    """env.noise_on = heave: the same noise on z_winch and zdot_winch; z_w and zdot_w are measured clean."""
    noise = torch.zeros(1, 400, 2)
    noise[..., 0], noise[..., 1] = 0.01, -0.02
    env = _env(batch=1, seed=0, kernel=kernel, noise_on="heave", noise=RecordedSignal(noise, 0.1, False, "noise"))
    td = env.rollout(20, policy=lambda td: td.set("action", torch.full((1, 1), 0.3)), break_when_any_done=False)
    obs, state, heave = td["next", "observation"], td["next", "winch_state"], td["next", "heave"]
    torch.testing.assert_close(obs[..., 0], state[..., 3])
    torch.testing.assert_close(obs[..., 1], state[..., 2])
    torch.testing.assert_close(obs[..., 2] - heave[..., 0], torch.full((1, 20), 0.01))
    torch.testing.assert_close(obs[..., 3] - heave[..., 1], torch.full((1, 20), -0.02))


def test_a_reference_shifts_the_observation_and_the_reward():
    from ahc.signals import OffsetProfile, OffsetReference

    profile = OffsetProfile(amplitude=0.3, start=0.5, ramp=1.0, hold=1.0)
    env = _env(batch=2, steps=40, initial_state="zero", seed=0, reference=OffsetReference(profile, 0.1))
    td = env.rollout(40, policy=lambda td: td.set("action", torch.zeros(2, 1)), break_when_any_done=False)
    t = td["next", "time"][0, :, 0].double().numpy()
    r, rdot = profile.evaluate(t)
    nxt = td["next"]
    np.testing.assert_allclose(nxt["reference"][0].double().numpy(), np.stack([r, rdot], -1), atol=1e-6)
    state, obs = nxt["winch_state"], nxt["observation"]
    np.testing.assert_allclose((state[..., 3] - obs[..., 0])[0].numpy(), r, atol=1e-6)  # z_w - r observed
    e = (obs[..., 0] + obs[..., 2]).abs().numpy()  # |z_w + z_winch - r|
    edot = (obs[..., 1] + obs[..., 3]).abs().numpy()
    expected = np.where(e <= 0.05, 1 - 20 * e - edot, -10 * e - 2 * edot)
    np.testing.assert_allclose(nxt["reward"][..., 0].numpy(), expected, rtol=1e-5, atol=1e-5)
    assert (td["reference"][:, 0] == 0).all()  # before the offset starts


def test_actions_are_clipped_to_u_max_and_nan_is_refused():
    env = _env(batch=1, u_max=2.0, initial_state="zero", seed=0)
    td = env.rollout(30, policy=lambda td: td.set("action", torch.full((1, 1), 50.0)), break_when_any_done=False)
    env2 = _env(batch=1, u_max=2.0, initial_state="zero", seed=0)
    td2 = env2.rollout(30, policy=lambda td: td.set("action", torch.full((1, 1), 2.0)), break_when_any_done=False)
    torch.testing.assert_close(td["next", "winch_state"], td2["next", "winch_state"])
    assert td["next", "winch_state"][..., 0].abs().max() <= 1.0
    td = env.reset()
    with pytest.raises(ValueError, match="NaN"):
        env.step(td.set("action", torch.full((1, 1), math.nan)))


@pytest.mark.parametrize(
    "kwargs,key",
    [({"u_max": 0.0}, "u_max"), ({"dt": -0.1}, "dt"), ({"dt": math.nan}, "dt"),
     ({"episode_steps": 0}, "episode_steps"), ({"initial_state": "random"}, "initial_state"),
     ({"heave_rate": "central"}, "heave_rate"), ({"kernel": "cython"}, "kernel"), ({"reward": "l1"}, "reward"),
     ({"reward_scale": 0.0}, "reward_scale"), ({"reward_scale": math.inf}, "reward_scale"),
     ({"noise_on": "drum"}, "noise_on")],
)
def test_bad_config_names_the_key(kwargs, key):
    with pytest.raises(ValueError, match=f"env.{key}"):
        EnvConfig(**kwargs)


def test_episode_longer_than_record_and_mismatched_dt_are_refused():
    z, zdot = _sine_heave(samples=30)
    env = HeaveCompensationEnv(RecordedHeave(z, zdot, 0.1), EnvConfig(episode_steps=50), seed=0)
    with pytest.raises(ValueError, match="only 30"):
        env.reset()
    with pytest.raises(ValueError, match="dt"):
        HeaveCompensationEnv(RecordedHeave(z, zdot, 0.05), EnvConfig())


@pytest.mark.parametrize("dtype,tol,reward,noise_on", [
    (torch.float64, 1e-12, "paper", "winch"), (torch.float32, 1e-4, "paper", "winch"),
    (torch.float64, 1e-12, "squared", "winch"), (torch.float64, 1e-12, "paper", "heave")])
def test_the_compiled_step_equals_the_torch_step(dtype, tol, reward, noise_on):
    """env.kernel numba (the CPU default) against torch, with every source, a heave preview, the
    forward-difference rate, clipped actions and a partial reset (per-env clocks)."""
    from ahc.signals import OffsetProfile, OffsetReference

    z, zdot = _sine_heave()
    ahead = torch.stack([torch.roll(z, -j, dims=1) for j in (1, 2, 3)], dim=-1)
    gen = torch.Generator().manual_seed(0)
    noise = RecordedSignal(0.01 * torch.randn(3, 400, 2, generator=gen), 0.1, True, "noise")
    dist = RecordedSignal(0.2 * torch.randn(3, 400, generator=gen), 0.1, True, "disturbance")
    actions = (torch.rand(60, 4, 1, generator=gen, dtype=dtype) * 2 - 1) * 15

    def run(kernel):
        cfg = EnvConfig(episode_steps=80, kernel=kernel, heave_rate="forward_difference", reward=reward,
                        noise_on=noise_on)
        env = HeaveCompensationEnv(RecordedHeave(z, zdot, 0.1, True, preview=ahead), cfg, batch_size=4,
                                   noise=noise, disturbance=dist, dtype=dtype, seed=2,
                                   reference=OffsetReference(OffsetProfile(0.3, 1.0, 1.0, 2.0), 0.1))
        td, out = env.reset(), []
        for k, a in enumerate(actions):
            if k == 25:
                td = env.reset(td.set("_reset", torch.tensor([[True], [False], [False], [True]])))
            td = env.step(td.set("action", a)).get("next")
            out.append(td.select("observation", "winch_state", "heave", "reference", "time", "reward").clone())
        return torch.stack(out)

    fast, ref = run("numba"), run("torch")
    assert fast["observation"].shape == (60, 4, 7)
    for key in ("observation", "winch_state", "heave", "reference", "time", "reward"):
        torch.testing.assert_close(fast[key], ref[key], rtol=tol, atol=tol, msg=key)


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA device")
def test_cuda_rollout_matches_cpu():
    def run(device):
        env = _env(batch=4, random_window=True, seed=3, device=device)
        gen = torch.Generator().manual_seed(0)
        actions = (torch.rand(40, 4, 1, generator=gen) * 2 - 1) * 10
        td, out = env.reset(), []
        for a in actions:
            td = env.step(td.set("action", a.to(device))).get("next")
            out.append(td["winch_state"].cpu())
        return torch.stack(out)

    torch.testing.assert_close(run("cuda"), run("cpu"), rtol=1e-4, atol=1e-4)


def test_torchrl_collector_resets_finished_episodes():
    from torchrl.collectors import Collector

    env = _env(batch=3, steps=7, random_window=True, seed=0)
    collector = Collector(env, policy=None, frames_per_batch=30, total_frames=60)
    batches = list(collector)
    collector.shutdown()
    times = torch.cat([b["next", "time"][..., 0] for b in batches], dim=1)  # (3, 20)
    expected = (torch.arange(20) % 7 + 1) * 0.1
    torch.testing.assert_close(times, expected.expand(3, 20))
    truncated = torch.cat([b["next", "truncated"][..., 0] for b in batches], dim=1)
    assert truncated.nonzero()[:, 1].unique().tolist() == [6, 13]
