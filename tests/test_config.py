"""The shipped Hydra configs build the simulator's objects, and agree with the code's defaults."""

import dataclasses
import re

import pytest
import torch
from hydra import compose, initialize_config_module

from ahc.config import (
    build,
    build_controller,
    build_disturbance,
    build_env_config,
    build_heave_model,
    build_noise,
    build_sea_states,
    build_traces,
    build_waves,
    build_winch,
)
from ahc.agents.config import AgentConfig
from ahc.agents.polish import PolishConfig
from ahc.agents.training import TrainConfig
from ahc.controllers.mpc import MPCConfig
from ahc.envs import EnvConfig, HeaveCompensationEnv, SyntheticHeave
from ahc.evaluation.traces import TraceSelection
from ahc.ocean import CraneGeometry
from ahc.ocean.waves import WavesConfig
from ahc.winch import WinchParams


@pytest.fixture(scope="module")
def cfg():
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        return compose(config_name="simulate", overrides=["+env=paper", "+noise=high", "+disturbance=band_limited"])


def test_group_defaults_equal_the_dataclass_defaults(cfg):
    assert build_winch(cfg.winch) == WinchParams()
    assert build_env_config(cfg.env) == EnvConfig()
    assert build(CraneGeometry, cfg.ship.crane, "ship.crane") == CraneGeometry()
    assert build_waves(cfg.waves) == WavesConfig()


def test_the_evaluation_traces_keys_and_the_bare_bool():
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        evaluate = compose(config_name="evaluate")
        off = compose(config_name="evaluate", overrides=["traces=false"])
    assert build_traces(evaluate.traces) == TraceSelection()
    assert build_traces(off.traces) == TraceSelection(enabled=False)


@pytest.mark.parametrize("key, value, message", [
    ("dt", 0, "waves.dt must be a finite number > 0 s, got 0"),
    ("dt", float("nan"), "waves.dt must be a finite number > 0 s, got nan"),
    ("duration", -5.0, "waves.duration must be a finite number > 0 s"),
    ("dt", 20000.0, r"waves.dt \(20000.0 s\) must not exceed waves.duration"),
    ("duration", 100.05, r"waves.duration \(100.05 s, the repeat period\) must be a whole number of waves.dt"),
    ("repeat_period", 0.0, "waves.repeat_period must be null or a finite number > 0 s"),
    ("repeat_period", 33.33, r"waves.repeat_period \(33.33 s, the repeat period\) must be a whole number"),
    ("n_components", 0, "waves.n_components must be null or an integer >= 1"),
    ("n_components", 2.5, "waves.n_components must be null or an integer >= 1"),
    ("omega_min", 3.0, "0 <= omega_min < omega_max"),
    ("omega_min", float("inf"), "omega_min finite"),
    ("jitter", "yes", "waves.jitter must be true or false"),
    ("wave_height", 2.0, r"unknown key\(s\) \['wave_height'\] in 'waves'"),
])
def test_bad_waves_keys_are_named(cfg, key, value, message):
    waves = {**cfg.waves, key: value}
    if key == "omega_min":
        waves["omega_max"] = 2.0 if value == 3.0 else float("inf")
    with pytest.raises(ValueError, match=message):
        build_waves(waves)


def test_configs_build_a_working_env(cfg):
    seas = build_sea_states(cfg.sea_state)
    assert list(seas) == ["slight", "moderate", "rough", "very_rough"]
    model = build_heave_model(seas["moderate"], cfg.ship, cfg.waves)
    env_cfg = dataclasses.replace(build_env_config(cfg.env), episode_steps=20)
    env = HeaveCompensationEnv(
        SyntheticHeave(model, env_cfg.dt), env_cfg, build_winch(cfg.winch), batch_size=2, seed=0,
        noise=build_noise(cfg.noise, env_cfg.dt), disturbance=build_disturbance(cfg.disturbance, env_cfg.dt),
    )
    td = env.rollout(20, policy=lambda td: td.set("action", torch.zeros(2, 1)), break_when_any_done=False)
    assert td.shape == (2, 20) and td["next", "truncated"][:, -1].all()


def test_unknown_keys_are_named(cfg):
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['bogus'\] in 'env'"):
        build_env_config({**cfg.env, "bogus": 1})
    with pytest.raises(ValueError, match="sea_state.rough must be a mapping"):
        build_sea_states({"rough": 6.0})


def test_noise_and_disturbance_groups(cfg):
    noise, dist = build_noise(cfg.noise, 0.1), build_disturbance(cfg.disturbance, 0.1)
    assert (noise.spectrum.density, noise.spectrum.omega_min, noise.spectrum.omega_max, noise.channels) == (
        1e-3, 3.14, 30.0, 2)
    assert (dist.spectrum.density, dist.spectrum.omega_max, dist.channels) == (10.0, 0.5, 1)
    assert build_noise({"kind": "none"}, 0.1) is None
    with pytest.raises(ValueError, match="noise.kind must be one of"):
        build_noise({"kind": "pink"}, 0.1)
    with pytest.raises(ValueError, match="Nyquist"):
        build_noise({**cfg.noise}, 0.2)  # 30 rad/s > pi / 0.2


@pytest.mark.parametrize("kind", ["pd", "feedforward", "lqi", "sliding_mode"])
def test_controller_groups_equal_the_dataclass_defaults(kind):
    from ahc.controllers import CONTROLLERS

    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        node = compose(config_name="evaluate", overrides=[f"controller={kind}"]).controller
    config_cls, make = CONTROLLERS[kind]
    law, default = build_controller(node, WinchParams()), make(config_cls(), WinchParams())
    assert law.info == default.info and (law.D == default.D).all()
    allowed = r"\['pd', 'feedforward', 'lqi', 'sliding_mode'\]"
    with pytest.raises(ValueError, match=r"controller.kind must be one of " + allowed):
        build_controller({"kind": "pid"}, WinchParams())
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['gain'\] in 'controller'"):
        build_controller({**node, "gain": 1.0}, WinchParams())


def test_agent_groups_build_the_documented_variants():
    from ahc.agents import AgentConfig
    from ahc.apps.train import build_agent_config

    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        names = ("ddpg", "ddpg_scaled", "ddpg_error", "ddpg_paper_code", "td3", "sac")
        cfgs = {a: compose(config_name="train", overrides=[f"agent={a}"]).agent for a in names}
    assert build_agent_config(cfgs["ddpg"]) == AgentConfig()
    paper_code = build_agent_config(cfgs["ddpg_paper_code"])
    assert (paper_code.kind, paper_code.critic, paper_code.tau) == ("ddpg", "paper_code", 0.001)
    assert build_agent_config(cfgs["td3"]).kind == "td3" and build_agent_config(cfgs["sac"]).kind == "sac"
    assert build_agent_config(cfgs["ddpg_scaled"]).obs_scale == (0.05,) * 4
    shipped = build_agent_config(cfgs["ddpg_error"])
    assert (shipped.kind, shipped.features, shipped.gamma, shipped.actor_bias) == ("ddpg", "error", 0.95, False)


@pytest.mark.parametrize("build, message", [
    (lambda: AgentConfig(batch_size=True), "agent.batch_size must be an integer >= 1, got True"),
    (lambda: AgentConfig(actor_warmup=-1), "agent.actor_warmup must be an integer >= 0, got -1"),
    (lambda: TrainConfig(envs=2.0), "train.envs must be an integer >= 1, got 2.0"),
    (lambda: TrainConfig(total_frames=False), "train.total_frames must be an integer >= 0, got False"),
    (lambda: EnvConfig(n_substeps=True), "env.n_substeps must be an integer >= 1, got True"),
    (lambda: MPCConfig(horizon=0), "controller.horizon must be an integer >= 1, got 0"),
    (lambda: PolishConfig(envs="32"), "polish.envs must be an integer >= 1, got '32'"),
])
def test_a_count_key_refuses_a_bool_a_float_a_string_and_a_value_below_its_least(build, message):
    """Every integer key goes through one check (`ahc.config_keys.check_count`): YAML's true is not 1."""
    with pytest.raises(ValueError, match=re.escape(message)):
        build()
