"""Robust training's plants (`ahc.plant.distribution`, `ahc.envs.plant_bank`): the draws follow their
ranges, and each env of the batch runs the closed loop of its own drawn plant and delays, as run_actor
runs that plant."""

import math
from dataclasses import replace

import numpy as np
import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule

from ahc.config import build_heave_model
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.evaluation.harness import exogenous, run_actor, synthetic_heave
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.plant import ActuatorConfig
from ahc.plant.distribution import PlantDistribution, build_plant_distribution
from ahc.sensor import SensorConfig, sensed_heave
from ahc.envs.plant_bank import PlantBank
from ahc.winch import WinchParams, WinchStepper

DT, N, STEPS, B = 0.1, 10, 150, 4


def test_the_draws_follow_their_ranges():
    dist = PlantDistribution("random", {"m": [250.0, 10000.0], "k_1p": [0.0, 1e-11], "actuator_latency_s": [0.0, 0.1],
                                        "sensor_scale": [0.95, 1.05]})
    draws = dist.draw(4000, WinchParams(), SensorConfig(), ActuatorConfig(), 0.01, torch.Generator().manual_seed(0))
    log_m = np.log([d.params.m for d in draws])
    lo, hi = math.log(250), math.log(10000)
    assert log_m.min() >= lo and log_m.max() <= hi
    assert abs(log_m.mean() - (lo + hi) / 2) < 0.05 and abs(log_m.std() - (hi - lo) / math.sqrt(12)) < 0.05
    leak = np.array([d.params.k_1p for d in draws])
    assert abs(leak.mean() - 5e-12) < 2e-13  # uniform from 0
    delays = np.array([d.drive_delay for d in draws])
    assert set(delays) <= set(range(11)) and abs(delays.mean() - 5) < 0.15  # whole sub-steps of 0.01 s
    assert abs(np.mean([d.sensor.scale for d in draws]) - 1.0) < 0.002
    assert {d.params.K_oil for d in draws} == {WinchParams().K_oil}  # a key left out is the design model's


def test_stratified_draws_put_one_plant_in_each_stratum_of_every_range():
    dist = PlantDistribution("random", {"m": [250.0, 10000.0], "sensor_scale": [0.95, 1.05]})
    draws = dist.draw(5, WinchParams(), SensorConfig(), ActuatorConfig(), 0.01, torch.Generator().manual_seed(3),
                      stratified=True)
    strata_m = sorted(int(5 * (math.log(d.params.m) - math.log(250)) / (math.log(10000) - math.log(250)))
                      for d in draws)
    strata_scale = sorted(int(5 * (d.sensor.scale - 0.95) / 0.1) for d in draws)
    assert strata_m == strata_scale == [0, 1, 2, 3, 4]


def test_the_range_ends_set_one_key_at_a_time_to_each_end_and_skip_the_design_models_own_value():
    dist = PlantDistribution("random", {"m": [250.0, 10000.0], "K_oil": [4.5e8, 1.8e9], "T_w": [0.5, 2.0],
                                        "actuator_latency_s": [0.0, 0.104], "sensor_scale": [0.95, 1.05]})
    design, sensor = WinchParams(), SensorConfig(latency_s=0.05)
    ends = dict(dist.range_ends(design, sensor, ActuatorConfig(), 0.01))
    # K_oil's hi end is Table 2's 1.8e9 and the drive's lo end the actuator group's 0 s: no plant of their own
    assert list(ends) == ["m_lo", "m_hi", "K_oil_lo", "T_w_lo", "T_w_hi", "actuator_latency_s_hi", "sensor_scale_lo",
                          "sensor_scale_hi"]
    assert ends["m_hi"].params == replace(design, m=10000.0) and ends["T_w_lo"].params == replace(design, T_w=0.5)
    assert ends["K_oil_lo"].params == replace(design, K_oil=4.5e8)
    assert ends["actuator_latency_s_hi"].drive_delay == 10  # 0.104 s rounded to whole 0.01 s sub-steps, as drawn
    assert {e.drive_delay for k, e in ends.items() if k != "actuator_latency_s_hi"} == {0}
    assert ends["sensor_scale_lo"].sensor == SensorConfig(latency_s=0.05, scale=0.95)  # the group's latency kept
    assert {e.sensor for k, e in ends.items() if not k.startswith("sensor")} == {sensor}
    assert {e.params for k, e in ends.items() if k.startswith(("sensor", "actuator"))} == {design}


def test_a_design_share_runs_that_share_of_episodes_on_the_design_model_and_no_validation_plant():
    """With design_share 0.3 the design model's episodes are Binomial(4000, 0.3) (2 sigma = 58), the sensor and
    actuator groups' as they are; the others follow the range; the stratified validation draws never take it."""
    dist = build_plant_distribution({"kind": "random", "m": [250.0, 10000.0], "sensor_scale": [0.95, 1.05],
                                     "design_share": 0.3})
    sensor, actuator = SensorConfig(latency_s=0.05), ActuatorConfig(latency_s=0.02)
    draws = dist.draw(4000, WinchParams(), sensor, actuator, 0.01, torch.Generator().manual_seed(0))
    design = [d for d in draws if d.params == WinchParams()]
    assert abs(len(design) - 1200) < 58
    assert all(d.sensor == sensor and d.drive_delay == 2 for d in design)
    others = np.log([d.params.m for d in draws if d.params != WinchParams()])
    lo, hi = math.log(250), math.log(10000)
    scales = [d.sensor.scale for d in draws if d.params != WinchParams()]
    assert abs(others.mean() - (lo + hi) / 2) < 0.06 and abs(np.mean(scales) - 1) < 0.003
    validation = dist.draw(8, WinchParams(), sensor, actuator, 0.01, torch.Generator().manual_seed(0), stratified=True)
    assert all(d.params != WinchParams() for d in validation)
    # without a share the draws are those of a distribution without the key (runs before it reproduce)
    plain = PlantDistribution("random", {"m": [250.0, 10000.0]})
    zero = build_plant_distribution({"kind": "random", "m": [250.0, 10000.0], "design_share": 0.0})

    def masses(dist):
        draws = dist.draw(50, WinchParams(), sensor, actuator, 0.01, torch.Generator().manual_seed(1))
        return [d.params.m for d in draws]

    assert masses(plain) == masses(zero)


@pytest.mark.parametrize("share", [1.0, -0.1, float("nan"), True, "half"])
def test_a_design_share_out_of_range_is_refused_by_name(share):
    with pytest.raises(ValueError, match=r"train_plant.design_share must be a number in \[0, 1\), got"):
        build_plant_distribution({"kind": "random", "m": [250.0, 10000.0], "design_share": share})
    with pytest.raises(ValueError, match="train_plant.design_share needs kind 'random'"):
        build_plant_distribution({"kind": "fixed", "design_share": 0.5})


def _records():
    models = {s: build_heave_model(PAPER_SEA_STATES[s], {"heading_deg": 90.0}, {}) for s in ("moderate", "rough")}
    return synthetic_heave(models, [3, 4], STEPS * DT, DT, DT)


def test_each_env_runs_its_own_drawn_plant_sensor_and_drive():
    seas, seeds, z, zdot = _records()
    dist = PlantDistribution("random", {"m": [500.0, 8000.0], "T_w": [0.5, 2.0], "sensor_latency_s": [0.0, 0.2],
                                        "actuator_latency_s": [0.0, 0.1]})
    env = HeaveCompensationEnv(RecordedHeave(torch.as_tensor(z), torch.as_tensor(zdot), DT, random_window=False),
                               EnvConfig(dt=DT, n_substeps=N, episode_steps=STEPS, initial_state="zero"),
                               batch_size=B, seed=1, dtype=torch.float64, plants=dist)
    torch.manual_seed(0)
    actor = torch.nn.Sequential(torch.nn.Linear(4, 16), torch.nn.Tanh(), torch.nn.Linear(16, 1)).double()
    with torch.no_grad():
        actor[0].weight.mul_(20.0)
        td = env.rollout(STEPS, TensorDictModule(actor, ["observation"], ["action"]), break_when_any_done=False)
    states = torch.cat([td["winch_state"], td["next", "winch_state"][:, -1:]], dim=1).numpy()
    draws = env._bank.draws
    assert len({(d.params.m, d.drive_delay) for d in draws}) == B  # four different plants
    for i, draw in enumerate(draws):
        seen = sensed_heave(draw.sensor, z[i:i + 1], zdot[i:i + 1], DT)
        exo = replace(exogenous(seas[i:i + 1], seeds[i:i + 1], z[i:i + 1], zdot[i:i + 1], DT, DT),
                      sensed_z=seen[0], sensed_zdot=seen[1])
        alone = run_actor(actor, exo, draw.params, N, 10.0, dtype=torch.float64, design=WinchParams(),
                          actuator_delay=draw.drive_delay).states
        np.testing.assert_allclose(states[i:i + 1], alone, atol=1e-9)
        nominal = run_actor(actor, exo, WinchParams(), N, 10.0, dtype=torch.float64,
                            actuator_delay=draw.drive_delay).states
        assert np.abs(states[i:i + 1] - nominal).max() > 1e-4  # its own plant, not the design model


@pytest.mark.parametrize("per_substep", [False, True])
@pytest.mark.parametrize("disturbed", [False, True])
def test_the_banks_batched_step_is_each_plants_own_stepper(per_substep, disturbed):
    """One batched step of six drawn plants equals each plant's `WinchStepper.step`, for a held command or one
    per sub-step, with and without a held disturbance, from states at and beyond the swash's bound."""
    dist = PlantDistribution("random", {"m": [250.0, 10000.0], "T_w": [0.3, 3.0], "K_oil": [5e8, 2e9],
                                        "k_1p": [0.0, 1e-10]})
    bank = PlantBank(dist, WinchParams(), SensorConfig(), ActuatorConfig(), DT, N, 6, torch.float64)
    bank.restart(torch.arange(6), torch.Generator().manual_seed(3))
    g = torch.Generator().manual_seed(4)
    x = torch.randn(6, 4, generator=g, dtype=torch.float64)
    x[:, 0] = torch.tensor([-1.3, -1.0, -0.2, 0.4, 1.0, 1.2])  # x_p at and past +-x_p_max
    u = 12 * torch.randn((6, N) if per_substep else (6,), generator=g, dtype=torch.float64)
    d = torch.randn(6, generator=g, dtype=torch.float64) if disturbed else None
    got = bank.step(x, u, d)
    for i, draw in enumerate(bank.draws):
        own = WinchStepper(draw.params, DT, N, dtype=torch.float64).step(x[i:i + 1], u[i:i + 1],
                                                                         None if d is None else d[i:i + 1])
        torch.testing.assert_close(got[i:i + 1], own, rtol=0, atol=1e-12)
    assert len({d.params.m for d in bank.draws}) == 6


@pytest.mark.parametrize("node, message", [
    ({"kind": "random", "mass": [1, 2]}, "mass"),
    ({"kind": "random", "m": [2000, 1000]}, r"train_plant.m must be \[lo, hi\] with lo <= hi"),
    ({"kind": "random", "m": [0, 1000]}, "train_plant.m"),
    ({"kind": "random", "actuator_latency_s": [-0.1, 0.1]}, "train_plant.actuator_latency_s must be >= 0 s"),
    ({"kind": "random", "sensor_scale": [0, 1]}, "train_plant.sensor_scale must be > 0"),
    ({"kind": "random", "x_p_max": [0.5, 1]}, "x_p_max"),
    ({"kind": "fixed", "m": [500, 1000]}, "draws nothing"),
    ({"kind": "sometimes"}, "train_plant.kind must be one of"),
])
def test_bad_ranges_are_refused_by_key(node, message):
    with pytest.raises(ValueError, match=message):
        build_plant_distribution(node)


def test_the_plant_context_puts_each_drawn_value_on_its_range_and_the_env_reports_it():
    """PlantDistribution.context by hand (log-spaced payload and swash time constant, uniform drive latency):
    a range's ends are -1 and +1, the design model's 1 t is 2 ln 4 / ln 40 - 1; the env's ``plant`` is each env's
    own draw's, and a reset of some envs leaves what the env returned before untouched."""
    dist = PlantDistribution("random", {"m": [250.0, 10000.0], "T_w": [0.5, 2.0], "actuator_latency_s": [0.0, 0.1]})
    ends = dict(dist.range_ends(WinchParams(), SensorConfig(), ActuatorConfig(), DT / N))
    m_design, t_w_design = 2 * math.log(4) / math.log(40) - 1, 0.0
    assert dist.context(ends["m_lo"], DT / N) == pytest.approx([-1.0, t_w_design, -1.0], abs=1e-12)
    assert dist.context(ends["m_hi"], DT / N) == pytest.approx([1.0, t_w_design, -1.0], abs=1e-12)
    assert dist.context(ends["T_w_lo"], DT / N) == pytest.approx([m_design, -1.0, -1.0], abs=1e-12)
    assert dist.context(ends["actuator_latency_s_hi"], DT / N) == pytest.approx([m_design, t_w_design, 1.0],
                                                                                abs=1e-12)
    z = torch.zeros(B, STEPS + 1, dtype=torch.float64)
    env = HeaveCompensationEnv(RecordedHeave(z, z, DT), EnvConfig(episode_steps=STEPS), WinchParams(), batch_size=B,
                               dtype=torch.float64, seed=0, plants=dist)
    first = env.reset()
    expected = [dist.context(d, DT / N) for d in env._bank.draws]
    torch.testing.assert_close(first["plant"], torch.tensor(expected, dtype=torch.float64))
    assert env.observation_spec["plant"].shape == (B, 3)
    kept = first["plant"].clone()
    env.reset(TensorDict({"_reset": torch.tensor([[True], [False], [True], [False]])}, [B]))
    torch.testing.assert_close(first["plant"], kept)  # not written into
    after = env.step(TensorDict({"action": torch.zeros(B, 1, dtype=torch.float64)}, [B]))["next", "plant"]
    torch.testing.assert_close(after[[1, 3]], kept[[1, 3]])  # kept through a step
    torch.testing.assert_close(after, torch.tensor([dist.context(d, DT / N) for d in env._bank.draws],
                                                   dtype=torch.float64))
    assert not torch.equal(after[[0, 2]], kept[[0, 2]])  # new draws
