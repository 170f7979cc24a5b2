"""The plant apart from the design model (``plant``), the sensor's and the drive's delays, latency compensation."""

import math

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_module

from ahc.apps.evaluate import build_runner
from ahc.config import build_heave_model
from ahc.controllers import FeedforwardConfig, LQIConfig, SlidingModeConfig, feedforward_law, lqi_law, pd_law
from ahc.controllers import sliding_mode_law
from ahc.controllers.law import LinearLaw
from ahc.evaluation.harness import exogenous, oracle_table, run_actor, run_law, signals, synthetic_heave
from ahc.evaluation.metrics import heave_compensation_pct
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.optimal.oracle import OracleConfig
from ahc.plant import ActuatorConfig, build_plant, delay_substeps
from ahc.prediction.latency import compensate_latency
from ahc.sensor import SensorConfig, delayed_record
from ahc.winch import WinchParams, continuous_matrices

DESIGN = WinchParams()
PRESETS = {"nominal": {}, "payload_5t": {"m": 5000.0}, "payload_10t": {"m": 10000.0}, "aerated_oil": {"K_oil": 6e8},
           "leakage": {"k_1p": 1e-12, "k_1m": 1e-12}, "slow_swash": {"T_w": 2.0}}


def _plant_node(name: str, *overrides: str):
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        return compose(config_name="evaluate", overrides=[f"plant={name}", *overrides]).plant


@pytest.mark.parametrize("name", PRESETS)
def test_each_preset_changes_only_its_documented_keys(name):
    plant = build_plant(_plant_node(name))
    assert plant.name == name and dict(plant.overrides) == PRESETS[name]
    params = plant.params(DESIGN)
    assert params == WinchParams(**PRESETS[name])  # nominal: the design model itself
    assert build_plant(_plant_node(name, "plant.V_c=0.004")).params(DESIGN).V_c == 0.004


def test_the_5t_payloads_mechanical_poles_by_hand():
    # I = J_w + m r^2 = 150 + 5000 * 0.5^2 = 1400 kg m^2; the (dp, zdot_w) pair has
    # s^2 + (b / I) s + (2 K_oil / V_c) D_m^2 k^2 eta_m / I = 0 (no leakage)
    inertia = 1400.0
    sigma = 1e4 / inertia / 2  # 3.5714 1/s
    omega_n2 = (2 * 1.8e9 / 2e-3) * (4e-6) ** 2 * 200**2 * 0.65 / inertia  # 534.86 (rad/s)^2
    omega_d = math.sqrt(omega_n2 - sigma**2)  # 22.850 rad/s
    poles = np.linalg.eigvals(continuous_matrices(build_plant(_plant_node("payload_5t")).params(DESIGN))[0])
    expected = [0.0, -1.0, complex(-sigma, omega_d), complex(-sigma, -omega_d)]  # integrator z_w, -1 / T_w
    np.testing.assert_allclose(sorted(poles, key=lambda p: (p.real, p.imag)),
                               sorted(expected, key=lambda p: (p.real, p.imag)), atol=1e-9)
    assert omega_d == pytest.approx(22.85, abs=0.01)


def _seas(duration, dt, delay=0.0, record_dt=0.1):
    models = {"rough": build_heave_model(PAPER_SEA_STATES["rough"], {}, {})}
    return synthetic_heave(models, [7], duration, record_dt, dt, delay=delay)


@pytest.mark.parametrize("d", [1, 3, 10])
def test_a_sensor_delay_of_d_substeps_shifts_the_heave_by_exactly_d_substeps(d):
    n, h = 10, 0.01  # a policy's plant sub-steps: 10 of 0.01 s per 0.1 s step
    _, _, fine, fine_rate = _seas(60.0, h)
    _, _, late, late_rate = _seas(60.0, n * h, delay=d * h)
    k = np.arange(late.shape[1])[n:]  # t_k - d h inside the record
    np.testing.assert_allclose(late[0, k], fine[0, k * n - d], atol=1e-9)
    np.testing.assert_allclose(late_rate[0, k], fine_rate[0, k * n - d], atol=1e-9)
    for wrong in (d - 1, d + 1):
        assert np.abs(late[0, k] - fine[0, k * n - wrong]).max() > 1e-3
    # a recorded history read late: its grid samples exactly, the first sample held before it starts
    rec = delayed_record(fine, h, d * h)
    np.testing.assert_allclose(rec[0, d:], fine[0, :-d], atol=1e-12)
    assert (rec[0, :d] == fine[0, 0]).all()


def test_latencies_off_the_substep_grid_are_refused_by_name():
    assert delay_substeps(0.05, 0.01, "sensor.latency_s") == 5
    with pytest.raises(ValueError, match=r"sensor.latency_s = 0.005 s is not a multiple of the plant sub-step "
                                         r"0.01 s .* use 0 or 0.01"):
        build_runner({"kind": "pd"}, DESIGN, 1, sensor=SensorConfig(latency_s=0.005))
    with pytest.raises(ValueError, match=r"actuator.latency_s = 0.05 s is not a multiple of the plant sub-step 0.1 s"):
        build_runner({"kind": "mpc"}, DESIGN, 1, actuator=ActuatorConfig(latency_s=0.05))


def _open_loop(u0: float, dt: float) -> LinearLaw:
    """u_k = u0 whatever the measurements."""
    return LinearLaw("constant", dt, 10.0, A=np.zeros((0, 0)), B=np.zeros((0, 8)), C=np.zeros(0), D=np.zeros(8),
                     u0=u0)


@pytest.mark.parametrize("d", [0, 3, 10, 25])
def test_an_actuator_delay_of_d_substeps_holds_the_swash_for_exactly_d_substeps(d):
    # x_p' = (u - x_p) / T_w from rest with u = 0.5 arriving at t = d h: x_p(t) = 0.5 (1 - exp(-(t - d h) / T_w))
    n, dt, u0 = 10, 0.1, 0.5
    h = dt / n
    z = np.zeros((1, 31))
    exo = exogenous(("calm",), (0,), z, z, dt, dt)
    t = np.arange(31) * dt

    def swash(lag):
        return u0 * (1 - np.exp(-np.clip(t - lag * h, 0, None) / DESIGN.T_w))

    law = run_law(_open_loop(u0, dt), exo, DESIGN, n, actuator_delay=d).states[0, :, 0]
    constant = torch.nn.Linear(4, 1, dtype=torch.float64)
    torch.nn.init.zeros_(constant.weight)
    torch.nn.init.constant_(constant.bias, u0)
    actor = run_actor(constant, exo, DESIGN, n, dtype=torch.float64, actuator_delay=d).states[0, :, 0]
    for x_p in (law, actor):
        np.testing.assert_allclose(x_p, swash(d), atol=1e-12)
        for wrong in (d - 1, d + 1):
            if wrong >= 0:
                assert np.abs(x_p - swash(wrong)).max() > 1e-3


def _multisine(duration: float, dt: float, lag: float = 0.0):
    """Three wave components (2.0 m at 0.55, 1.2 m at 0.8, 0.6 m at 1.1 rad/s) at t - lag: z [m], zdot [m/s]."""
    t = np.arange(round(duration / dt) + 1) * dt - lag
    parts = [(2.0, 0.55, 0.3), (1.2, 0.8, 1.9), (0.6, 1.1, 4.0)]
    z = sum(a * np.cos(w * t + p) for a, w, p in parts)
    zdot = sum(-a * w * np.sin(w * t + p) for a, w, p in parts)
    return z[None], zdot[None]


def test_latency_compensation_predicts_the_heave_now_and_recovers_the_undelayed_loop():
    dt, lag = 0.01, 0.1
    z, zdot = _multisine(300.0, dt)
    late_z, late_zdot = _multisine(300.0, dt, lag)
    start = 700  # after the predictor's first fit (648 samples at order 128, horizon 10)
    error = np.abs(compensate_latency(late_z, lag, dt) - z)[0]
    # an AR model predicts a sum of 3 sines; the ridge costs 3 mm on the first, short windows
    assert error[start:].max() < 5e-3 and error[12000:].max() < 5e-4
    for wrong in (lag - dt, lag + dt):  # one step off: up to max |zdot| dt = 2.7 cm
        assert np.abs(compensate_latency(late_z, wrong, dt) - z)[0, start:].max() > 1e-2
    # before the first fit: the late heave carried forward by its reported rate, to O(lag^2)
    early = compensate_latency(late_z, lag, dt, rate=late_zdot)[0, :start - 60]
    np.testing.assert_array_equal(early, (late_z + lag * late_zdot)[0, :start - 60])
    assert np.abs(early - z[0, :start - 60]).max() <= 0.5 * lag**2 * 2.1  # max |zddot| <= sum a w^2 = 2.1 m/s^2
    # a half step: linear between the two whole-step predictions
    half = compensate_latency(_multisine(300.0, 0.1, 0.05)[0], 0.05, 0.1)
    np.testing.assert_allclose(half[0, 700:], _multisine(300.0, 0.1)[0][0, 700:], atol=0.01)

    exo = exogenous(("sines",), (0,), z, zdot, 0.1, dt)
    base = exo.__class__(**{**exo.__dict__, "sensed_z": late_z, "sensed_zdot": late_zdot})
    law = feedforward_law(FeedforwardConfig(), DESIGN)
    keep = slice(100, None)  # scored from 10 s (record grid)

    def pct(e, compensation):
        runner = build_runner({"kind": "feedforward", "latency_compensation": compensation}, DESIGN, 1,
                              sensor=SensorConfig(latency_s=lag))
        assert runner.name == {"none": "feedforward", "predict": "feedforward+predict"}[compensation]
        sig = signals(e, runner.run(e))
        return heave_compensation_pct(sig["z_winch"][:, keep], sig["compensated"][:, keep])[0]

    ideal = heave_compensation_pct(*(lambda s: (s["z_winch"][:, keep], s["compensated"][:, keep]))(
        signals(exo, run_law(law, exo, DESIGN))))[0]
    assert pct(base, "none") < ideal - 1.0  # the latency costs the law
    assert pct(base, "predict") == pytest.approx(ideal, abs=0.05)


def test_the_bound_on_a_perturbed_plant_bounds_every_controller_on_that_plant():
    plant = build_plant(_plant_node("payload_5t")).params(DESIGN)
    seas, seeds, z, zdot = _seas(400.0, 0.01)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.01)
    bound = oracle_table(exo, OracleConfig(dt=0.1), plant)["oracle_pct"].iloc[0]
    laws = (pd_law(), feedforward_law(FeedforwardConfig(), DESIGN), lqi_law(LQIConfig(), DESIGN),
            sliding_mode_law(SlidingModeConfig(), DESIGN))
    for law in laws:
        sig = signals(exo, run_law(law, exo, plant))
        assert heave_compensation_pct(sig["z_winch"], sig["compensated"])[0] < bound, law.name


def test_bad_plant_sensor_and_actuator_values_are_refused_by_name():
    for key, value, message in [
        ("m", 0, "plant.m = 0 is out of range: must be finite and > 0"),
        ("K_oil", -1.0, "plant.K_oil = -1.0 is out of range"),
        ("T_w", 0.0, "plant.T_w = 0.0 is out of range"),
        ("k_1p", -1e-12, "plant.k_1p = -1e-12 is out of range: must be finite and >= 0"),
    ]:
        with pytest.raises(ValueError, match=message):
            build_plant({"name": "bad", key: value})
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['mass'\] in 'plant'; allowed: \['g', 'K_oil'"):
        build_plant({"mass": 5000.0})
    with pytest.raises(ValueError, match="sensor.latency_s must be a finite number >= 0 s, got -0.1"):
        SensorConfig(latency_s=-0.1)
    with pytest.raises(ValueError, match="sensor.scale must be a finite number > 0"):
        SensorConfig(scale=0.0)
    with pytest.raises(ValueError, match="actuator.latency_s must be a finite number >= 0 s"):
        ActuatorConfig(latency_s=float("nan"))
    with pytest.raises(ValueError, match=r"controller.latency_compensation must be one of \('none', 'predict'\)"):
        build_runner({"kind": "pd", "latency_compensation": "kalman"}, DESIGN, 1)


def test_the_mpc_predicts_its_preview_from_the_late_heave_that_much_further():
    from ahc.prediction.latency import predict_from_late
    from ahc.prediction.preview import heave_preview

    dt, lag = 0.1, 0.1
    z, zdot = _multisine(400.0, dt)
    late_z, late_zdot = _multisine(400.0, dt, lag)
    # without a latency: the predicted preview itself
    np.testing.assert_array_equal(predict_from_late(z, 0.0, dt, 5)[..., 1:], heave_preview("predicted", z, z, 5, dt))
    exo = exogenous(("sines",), (0,), z, zdot, dt, dt)
    late = exo.__class__(**{**exo.__dict__, "sensed_z": late_z, "sensed_zdot": late_zdot})
    node = {"kind": "mpc", "preview": "predicted", "horizon": 20}
    keep = slice(800, None)  # after both predictors' first fits (order 128 + horizon + 512 samples)

    def pct(e, compensation, latency):
        runner = build_runner({**node, "latency_compensation": compensation}, DESIGN, 1,
                              sensor=SensorConfig(latency_s=latency))
        sig = signals(e, runner.run(e))
        return heave_compensation_pct(sig["z_winch"][:, keep], sig["compensated"][:, keep])[0]

    ideal = pct(exo, "none", 0.0)
    assert pct(late, "none", lag) < ideal - 1.0
    assert pct(late, "predict", lag) == pytest.approx(ideal, abs=0.05)
