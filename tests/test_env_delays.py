"""The sensor and drive delays in the TorchRL env (`ahc.envs.delays`): a delay of d sub-steps shifts what
the env observes, or what its swash follows, by exactly d sub-steps, and the env then runs the closed loop
that ahc-evaluate runs with the same delays (`run_actor`)."""

from dataclasses import replace

import numpy as np
import pytest
import torch
from tensordict.nn import TensorDictModule

from ahc.config import build_heave_model
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.evaluation.harness import exogenous, run_actor, synthetic_heave
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.plant import ActuatorConfig
from ahc.sensor import SensorConfig, sensed_heave
from ahc.winch import WinchParams

DT, N, STEPS = 0.1, 10, 200


def _records():
    models = {s: build_heave_model(PAPER_SEA_STATES[s], {"heading_deg": 90.0}, {}) for s in ("moderate", "rough")}
    return synthetic_heave(models, [3], STEPS * DT, DT, DT)


def _env(sensor=None, actuator=None, kernel="auto"):
    _, _, z, zdot = _records()
    heave = RecordedHeave(torch.as_tensor(z), torch.as_tensor(zdot), DT, random_window=False)
    return HeaveCompensationEnv(heave, EnvConfig(dt=DT, n_substeps=N, episode_steps=STEPS, initial_state="zero",
                                                 kernel=kernel), batch_size=2, seed=0, dtype=torch.float64,
                                sensor=sensor, actuator=actuator)


def _actor():
    torch.manual_seed(0)
    net = torch.nn.Sequential(torch.nn.Linear(4, 16), torch.nn.Tanh(), torch.nn.Linear(16, 1)).double()
    with torch.no_grad():
        net[0].weight.mul_(20.0)
    return net


@pytest.mark.parametrize("d", [5, 10, 15])
def test_a_sensor_latency_of_d_substeps_shifts_the_observed_heave_by_d_substeps(d):
    _, _, z, _ = _records()
    td = _env(SensorConfig(latency_s=d * DT / N, scale=1.05)).rollout(STEPS - 1, break_when_any_done=False)
    seen = torch.cat([td["observation"][:, :1, 2], td["next", "observation"][:, :, 2]], dim=1).numpy()
    t = np.arange(STEPS + 1) * DT

    def late(substeps):  # z(t_k - substeps h), the first sample held before the record starts
        return np.stack([1.05 * np.interp(t - substeps * DT / N, t, row) for row in z])[:, :STEPS]

    np.testing.assert_allclose(seen, late(d), atol=1e-12)
    for wrong in (d - 1, d + 1):
        assert np.abs(seen - late(wrong)).max() > 1e-3


@pytest.mark.parametrize("kernel", ["auto", "torch"])
@pytest.mark.parametrize("sensor_d,drive_d", [(0, 10), (0, 7), (10, 20), (3, 0)])
def test_the_env_with_delays_is_the_evaluations_loop_with_them(kernel, sensor_d, drive_d):
    """A fixed actor through the env with the sensor and the drive late (whole steps on the compiled
    kernel, sub-steps on torch) takes the states run_actor takes with the same delays; at d +- 1 sub-step
    of drive delay it does not."""
    seas, seeds, z, zdot = _records()
    sensor, actuator = SensorConfig(latency_s=sensor_d * DT / N), ActuatorConfig(latency_s=drive_d * DT / N)
    actor = _actor()
    with torch.no_grad():
        td = _env(sensor, actuator, kernel).rollout(STEPS, TensorDictModule(actor, ["observation"], ["action"]),
                                                    break_when_any_done=False)
    states = torch.cat([td["winch_state"], td["next", "winch_state"][:, -1:]], dim=1).numpy()
    seen_z, seen_zdot = sensed_heave(sensor, z, zdot, DT)  # interpolated late, as the env reads its record
    exo = replace(exogenous(seas, seeds, z, zdot, DT, DT), sensed_z=seen_z, sensed_zdot=seen_zdot)

    def loop(delay):
        return run_actor(actor, exo, WinchParams(), N, 10.0, dtype=torch.float64, actuator_delay=delay).states

    np.testing.assert_allclose(states, loop(drive_d), atol=1e-9)
    for wrong in (drive_d - 1, drive_d + 1):
        if wrong >= 0:
            assert np.abs(states - loop(wrong)).max() > 1e-6


def test_delays_the_env_cannot_run_are_refused_by_key():
    with pytest.raises(ValueError, match="sensor.latency_s = 0.015 s is not a multiple of the plant sub-step"):
        _env(SensorConfig(latency_s=0.015))
    with pytest.raises(ValueError, match="actuator.latency_s"):
        _env(actuator=ActuatorConfig(latency_s=0.004))
    with pytest.raises(ValueError, match="sensor=mru: the env's sensor is sensor=ideal"):
        _env(SensorConfig(kind="mru"))
    with pytest.raises(ValueError, match="env.kernel = 'numba' holds one command a step"):
        _env(actuator=ActuatorConfig(latency_s=0.05), kernel="numba")
    _, _, z, zdot = _records()
    heave = RecordedHeave(torch.as_tensor(z), torch.as_tensor(zdot), DT, random_window=False)
    with pytest.raises(ValueError, match="forward_difference' reads the true heave a step ahead"):
        HeaveCompensationEnv(heave, EnvConfig(episode_steps=STEPS - 1, heave_rate="forward_difference"),
                             sensor=SensorConfig(scale=1.05))
