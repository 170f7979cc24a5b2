"""What a policy observes: history frames (CatFrames) aligned in time, the drive's signals, the layout
recorded with the policy, and refusals when a policy is run without what it needs."""

from dataclasses import replace

import numpy as np
import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torchrl.envs import Compose, TransformedEnv

from ahc.agents import AgentConfig, load_policy, make_agent
from ahc.agents.export import export_policy
from ahc.agents.networks import ObservationScale
from ahc.config import base_law_spec, build_controller, build_heave_model
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.envs.base_law import BaseLawObservation
from ahc.envs.observation import ObservationLayout, history_transform
from ahc.envs.sources import RecordedSignal
from ahc.evaluation.harness import exogenous, run_actor, run_policy, synthetic_heave
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.plant.distribution import PlantDistribution
from ahc.signals import PAPER_NOISE
from ahc.winch import WinchParams


def _records(duration=60.0):
    models = {s: build_heave_model(PAPER_SEA_STATES[s], {"heading_deg": 90.0}, {}) for s in ("moderate", "very_rough")}
    return synthetic_heave(models, [3], duration, 0.1, 0.1)


def _rollout(history: int, steps: int = 40):
    _, _, z, zdot = _records()
    env = HeaveCompensationEnv(RecordedHeave(torch.as_tensor(z), torch.as_tensor(zdot), 0.1),
                               EnvConfig(episode_steps=300, observe_drive=True), batch_size=2, seed=5,
                               dtype=torch.float64)
    if history > 1:
        env = TransformedEnv(env, history_transform(history))

    def policy(td):  # a fixed law of the true heave rate: both rollouts take the same actions
        return td.set("action", 8 * torch.tanh(2 * td["heave"][..., 1:]))

    return env.rollout(steps, policy, break_when_any_done=False)


def test_history_frames_are_the_last_observations_oldest_first():
    """Frame j of the stack at step t is the observation at t - (H - 1 - j); before the start the first
    observation repeats. Compared against the same env without the transform, it fails if shifted by one."""
    single, stacked = _rollout(1), _rollout(3)
    obs, f = single["observation"], single["observation"].shape[-1]
    frames = stacked["observation"].reshape(*obs.shape[:2], 3, f)
    assert stacked["observation"].shape[-1] == 3 * f == 18
    for lag in range(3):
        torch.testing.assert_close(frames[:, lag:, 2 - lag], obs[:, : obs.shape[1] - lag], rtol=0, atol=0)
        torch.testing.assert_close(frames[:, :lag, 2 - lag], obs[:, :1].expand(-1, lag, -1), rtol=0, atol=0)
    assert not torch.allclose(frames[:, 1:, 2], obs[:, :-1])  # the newest frame is not the previous step's
    assert not torch.allclose(frames[:, :-1, 2], obs[:, 1:])  # nor the next step's: no future leak
    torch.testing.assert_close(stacked["next", "observation"][:, :-1], stacked["observation"][:, 1:])


def test_the_drive_signals_are_the_swash_and_rope_speed_against_their_limits():
    td = _rollout(1)
    w = WinchParams()
    assert w.max_rope_speed == pytest.approx(40e-6 * 45 * 0.5 / (4e-6 * 200))  # 1.125 m/s, Table 2
    state = td["next", "winch_state"]
    torch.testing.assert_close(td["next", "observation"][..., 4], state[..., 0].clamp(-1, 1) / w.x_p_max)
    torch.testing.assert_close(td["next", "observation"][..., 5], state[..., 2] / 1.125)
    assert td["next", "observation"][..., 4].abs().max() == pytest.approx(1.0)  # the swash saturates here


def test_the_actor_loop_equals_the_env_with_history_drive_and_noise():
    """An actor that commands without saturating (a seeded actor, its output layer small): a random actor on
    rails makes a loop in which rounding differences of 1e-16 grow to 1e-2 within 600 steps, whatever the
    implementations (it failed or passed with the memory layout of unrelated objects)."""
    seas, seeds, z, zdot = _records()
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1, PAPER_NOISE["high"])
    layout = ObservationLayout(drive=True, history=4)
    torch.manual_seed(0)
    agent = make_agent(AgentConfig(features="error", obs_scale=(0.01, 0.01, 0.5, 0.5), actor_out_init=1e-3), 10.0, 2,
                       layout=layout)
    policy = agent.policy().double()
    fast = run_actor(policy, exo, WinchParams(), 10, 10.0, dtype=torch.float64, drive=True, history=4)
    module = TensorDictModule(policy, in_keys=["observation"], out_keys=["action"])
    slow = run_policy(module, exo, WinchParams(), 10, 10.0, transform=history_transform(4), drive=True)
    np.testing.assert_allclose(fast.states, slow.states, atol=1e-10)
    np.testing.assert_allclose(fast.actions[:, :-1], slow.actions[:, :-1], atol=1e-10)
    assert np.abs(fast.actions).max() > 0.1 and np.abs(fast.actions).max() < 10.0  # it commands, unsaturated


def test_each_history_frame_gets_the_same_feature_map():
    scale, layout = (0.01, 0.02, 0.5, 0.4), ObservationLayout(preview=2, drive=True, history=3)
    stacked = ObservationScale(scale, layout, "error")
    single = ObservationScale(scale, ObservationLayout(2, True), "error")
    obs = torch.randn(5, layout.width)
    expected = torch.cat([single(obs[:, j * 8:(j + 1) * 8]) for j in range(3)], dim=1)
    torch.testing.assert_close(stacked(obs), expected)
    torch.testing.assert_close(single(obs[:, :8])[:, 6:], obs[:, 6:8])  # the drive's fractions are not scaled


def test_the_frame_by_frame_features_are_the_map_the_export_folds_in():
    """The networks apply the feature map frame by frame; the export folds input_matrix() (the block-diagonal map
    over every frame, the unread inputs' rows zero, over the scale) into the first layer: the dense product to the
    bit, for the older frames' unread channels and any leading batch dims, and the folded form to rounding."""
    for layout in (ObservationLayout(drive=True, pressure=True, base=True, history=64),
                   ObservationLayout(drive=True, base=True, history=4, history_inputs="heave"),
                   ObservationLayout(drive=True, base=True, history=4, history_inputs="rope")):
        scale = ObservationScale((0.01, 0.02, 0.5, 0.4), layout, "error")
        obs = 10 * torch.randn(3, 7, layout.width)
        assert torch.equal(scale(obs), (obs @ scale.map) / scale.scale)
        torch.testing.assert_close(scale(obs), obs @ scale.input_matrix(), rtol=1e-6, atol=1e-4)
        if layout.unread:
            assert torch.equal(scale(obs)[..., layout.unread], torch.zeros(3, 7, len(layout.unread)))


def test_a_policy_with_history_is_refused_without_it(tmp_path):
    agent = make_agent(AgentConfig(), 10.0, 2, layout=ObservationLayout(drive=True, history=3))
    seas, seeds, z, zdot = _records(10.0)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1)
    with pytest.raises(ValueError, match=r"the policy takes 18 inputs but this evaluation gives it 6 inputs = "
                                         r"1 frame\(s\) of 6.*its policy.json \('observation'\)"):
        run_actor(agent.policy(), exo, drive=True)
    layout = ObservationLayout(drive=True, history=3)
    assert ObservationLayout.from_meta({"observation": {**layout.to_dict(), "history_inputs": "heave"}}) \
        == replace(layout, history_inputs="heave")
    export_policy(agent.policy(), tmp_path / "p", {"dt": 0.1, "n_substeps": 10, "u_max": 10.0,
                                                   "observation": layout.to_dict()}, onnx=False)
    policy, meta = load_policy(tmp_path / "p")
    assert ObservationLayout.from_meta(meta) == layout
    obs = torch.randn(7, 18)
    expected = agent.actor(TensorDict({"observation": obs}, [7]))["action"]
    torch.testing.assert_close(policy(obs), expected, rtol=1e-5, atol=1e-5)


def test_a_bad_history_setting_is_refused_by_name():
    with pytest.raises(ValueError, match="agent.history must be an integer >= 1, got 0"):
        AgentConfig(history=0)
    with pytest.raises(ValueError, match="observation history must be an integer >= 1, got 0"):
        history_transform(0)
    with pytest.raises(ValueError, match="env.observe_drive must be true or false, got 'yes'"):
        EnvConfig(observe_drive="yes")
    with pytest.raises(ValueError,
                       match=r"agent.history_inputs must be one of \['all', 'heave', 'rope'\], got 'drive'"):
        AgentConfig(history_inputs="drive")
    with pytest.raises(ValueError, match=r"observation history_inputs must be one of \['all', 'heave', 'rope'\]"):
        ObservationLayout.from_meta({"observation": {"preview": 0, "drive": True, "history": 4,
                                                     "history_inputs": "pressure"}})


def test_the_pressure_channel_settles_at_the_payload_over_the_design_payload():
    """With the drive still (u = 0) the payload sags until the oil holds it: dp -> m g r / (D_m k eta_m), so on a
    5 t plant observed against the 1 t design model the channel reads 5000 / 1000 - 1 = 4 (hand calculation),
    and 0 on the design plant."""
    seas, seeds, z, zdot = _records(60.0)
    exo = exogenous(seas, seeds, np.zeros_like(z), np.zeros_like(zdot), 0.1, 0.1)
    layout = ObservationLayout(drive=True, pressure=True)

    class Still(torch.nn.Module):
        n_inputs = layout.width

        def forward(self, obs):
            return torch.zeros(obs.shape[0], 1, dtype=obs.dtype)

    for payload, expected in ((1000.0, 0.0), (5000.0, 4.0)):
        run = run_actor(Still(), exo, WinchParams(m=payload), 10, 10.0, dtype=torch.float64, drive=True,
                        pressure=True, design=WinchParams(),
                        teacher=lambda k, x: np.zeros(x.shape[0]))  # records the observations
        seen = run.observations[:, :, layout.load_pressure]
        assert seen[:, 0] == pytest.approx(-1.0)  # from rest: dp = 0
        assert seen[:, -1] == pytest.approx(expected, abs=1e-3)
        assert WinchParams(m=payload).holding_pressure / WinchParams().holding_pressure - 1 == pytest.approx(expected)


def test_the_actor_loop_observes_every_channel_where_the_env_does():
    """run_actor's observation (drive signals, load pressure, base law and two frames, with noise) equals the
    TorchRL env's under the same linear actor, channel by channel, on a 5 t plant against the 1 t design model."""
    seas, seeds, z, zdot = _records(30.0)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1, PAPER_NOISE["high"])
    b, k = exo.z.shape
    design, plant = WinchParams(), WinchParams(m=5000.0)
    law = build_controller(base_law_spec("lqi", 0.1, 10.0), design)
    layout = ObservationLayout(drive=True, pressure=True, base=True, history=2)
    gen = torch.Generator().manual_seed(3)
    weights = 0.3 * torch.randn(layout.width, 1, generator=gen, dtype=torch.float64)

    class Linear(torch.nn.Module):
        n_inputs = layout.width

        def forward(self, obs):
            return obs @ weights

    heave = RecordedHeave(torch.as_tensor(exo.z), torch.as_tensor(exo.zdot), 0.1, random_window=False)
    noise = RecordedSignal(torch.as_tensor(exo.noise), 0.1, random_window=False, name="noise")
    env = HeaveCompensationEnv(heave, EnvConfig(episode_steps=k - 1, initial_state="zero", observe_drive=True,
                                                observe_pressure=True),
                               design, batch_size=b, noise=noise, dtype=torch.float64, seed=0,
                               plants=PlantDistribution("random", {"m": (5000.0, 5000.0)}))
    env = TransformedEnv(env, Compose(BaseLawObservation(law, 10.0), history_transform(2)))
    td = env.rollout(k - 1, TensorDictModule(Linear(), ["observation"], ["action"]), break_when_any_done=False)
    run = run_actor(Linear(), exo, plant, 10, 10.0, dtype=torch.float64, drive=True, pressure=True, history=2,
                    design=design, base=law, teacher=lambda i, x: np.zeros(x.shape[0]))
    np.testing.assert_allclose(td["observation"].numpy(), run.observations[:, :-1], atol=1e-8)
    frame = run.observations[:, 1:, layout.frame:]
    assert np.abs(frame[..., layout.swash]).max() > 0.05  # the swash moves: its channel is checked
    assert np.abs(frame[..., layout.load_pressure]).max() > 3.0  # the 5 t payload's pressure is seen
