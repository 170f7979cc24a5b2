"""The heave preview in the observation: what the env shows, the actor loop equals the env, export."""

import numpy as np
import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torchrl.envs.utils import check_env_specs

from ahc.agents import AgentConfig, load_policy, make_agent
from ahc.agents.export import export_policy
from ahc.config import build_heave_model, build_preview
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.envs.observation import ObservationLayout
from ahc.evaluation.harness import exogenous, run_actor, run_policy, synthetic_heave
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.prediction import ARConfig, ARPredictor
from ahc.prediction.preview import PreviewConfig
from ahc.signals import PAPER_DISTURBANCE, PAPER_NOISE, OffsetProfile
from ahc.winch import WinchParams

PREVIEW = PreviewConfig(steps=5, stride=3)


def _seas(duration=120.0, seeds=(4,)):
    models = {s: build_heave_model(PAPER_SEA_STATES[s], {}, {}) for s in ("moderate", "rough")}
    return synthetic_heave(models, list(seeds), duration, 0.1, 0.1)


def test_the_env_observes_the_future_heave_of_its_own_window():
    _, _, z, zdot = _seas()
    ahead = torch.as_tensor(PREVIEW.channels(z, z, 0.1))
    env = HeaveCompensationEnv(RecordedHeave(torch.as_tensor(z), torch.as_tensor(zdot), 0.1, preview=ahead),
                               EnvConfig(episode_steps=200), batch_size=3, seed=1, dtype=torch.float64)
    check_env_specs(env)
    td = env.rollout(50, break_when_any_done=False)
    obs, heave = td["observation"], td["heave"][..., 0]
    assert obs.shape == (3, 50, 9)
    # the sample j stride steps ahead of each step is the heave the env shows stride j steps later
    for j in range(1, 6):
        torch.testing.assert_close(obs[:, : 50 - 3 * j, 3 + j], heave[:, 3 * j:], rtol=0, atol=1e-12)


def test_the_actor_loop_equals_the_env_with_noise_disturbance_reference_and_preview():
    seas, seeds, z, zdot = _seas(60.0)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1, PAPER_NOISE["low"], PAPER_DISTURBANCE,
                    OffsetProfile(start=10.0, ramp=5.0, hold=20.0))
    for preview in (None, PREVIEW, PreviewConfig(steps=4, stride=2, kind="predicted",
                                                 predictor=ARConfig(order=8, fit_window=60.0, refit_every=10.0))):
        layout = ObservationLayout(preview=preview.steps if preview else 0)
        policy = make_agent(AgentConfig(obs_scale=(0.1, 0.1, 0.5, 0.5)), 10.0, 2, layout=layout).policy().double()
        fast = run_actor(policy, exo, WinchParams(), 10, 10.0, dtype=torch.float64, preview=preview)
        module = TensorDictModule(policy, in_keys=["observation"], out_keys=["action"])
        slow = run_policy(module, exo, WinchParams(), 10, 10.0, preview=preview)
        np.testing.assert_allclose(fast.states, slow.states, atol=1e-10)
        np.testing.assert_allclose(fast.actions[:, :-1], slow.actions[:, :-1], atol=1e-10)


def test_the_predicted_preview_is_the_predictor_sampled_every_stride():
    _, _, z, _ = _seas(200.0)
    cfg = PreviewConfig(steps=4, stride=5, kind="predicted", predictor=ARConfig(order=16, fit_window=100.0))
    full = ARPredictor(cfg.predictor, 20, 0.1).predict(z + 0.01)
    np.testing.assert_array_equal(cfg.channels(z, z + 0.01, 0.1), full[..., 4::5])


def test_error_features_are_the_compensated_motion_and_fold_into_the_snapshot():
    agent = make_agent(AgentConfig(features="error", obs_scale=(0.01, 0.02, 0.5, 0.4)), 10.0, 2,
                       layout=ObservationLayout(preview=2))
    obs = torch.randn(8, 6)
    features = agent.actor[0].module[0](obs)
    expected = torch.stack([(obs[:, 0] + obs[:, 2]) / 0.01, (obs[:, 1] + obs[:, 3]) / 0.02, obs[:, 2] / 0.5,
                            obs[:, 3] / 0.4, obs[:, 4] / 0.5, obs[:, 5] / 0.5], dim=1)
    torch.testing.assert_close(features, expected)
    # the snapshot folds the feature map into the first layer: equal in float64 (in float32 the 1/0.01 scales
    # leave rounding differences of order 1e-5 of the action)
    agent.actor.double()
    policy, obs64 = agent.policy(), obs.double()
    action = agent.actor(TensorDict({"observation": obs64}, [8]))["action"]
    torch.testing.assert_close(policy(obs64), action, rtol=1e-12, atol=1e-12)


def test_a_preview_policy_exports_and_loads_with_its_observation_size(tmp_path):
    agent = make_agent(AgentConfig(), 10.0, 2, layout=ObservationLayout(preview=5))
    obs = torch.randn(16, 9)
    expected = agent.actor(TensorDict({"observation": obs}, [16]))["action"]
    export_policy(agent.policy(), tmp_path / "policy", {"dt": 0.1, "n_substeps": 10, "u_max": 10.0,
                                                        "preview": PREVIEW.to_dict()})
    loaded, meta = load_policy(tmp_path / "policy")
    torch.testing.assert_close(loaded(obs), expected, rtol=1e-5, atol=1e-5)
    assert build_preview(meta["preview"]) == PREVIEW


def test_bad_preview_settings_are_refused_by_name():
    with pytest.raises(ValueError, match="preview.steps must be an integer >= 0"):
        build_preview({"steps": -1})
    with pytest.raises(ValueError, match="preview.kind must be one of"):
        build_preview({"steps": 3, "kind": "psychic"})
    with pytest.raises(ValueError, match="unknown key"):
        build_preview({"steps": 3, "horizon": 2})
    with pytest.raises(ValueError, match=r"heave preview \(1, 5, 2\) must be \(R, K, P\)"):
        RecordedHeave(torch.zeros(1, 6), torch.zeros(1, 6), 0.1, preview=torch.zeros(1, 5, 2))
