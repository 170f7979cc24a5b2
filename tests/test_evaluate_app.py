"""ahc-evaluate end to end: outputs (metrics.csv, psd.csv, traces.rrd, run record), cases, refusals."""

import json

import numpy as np
import pandas as pd
import pytest

from ahc.evaluation.traces import read_traces

from conftest import run_app

ARGS = ["waves.duration=400", "threads=1"]


def _run(tmp_path, *overrides, name="run"):
    out = tmp_path / name
    return run_app("evaluate", f"hydra.run.dir={out}", *ARGS, *overrides), out


def test_evaluate_writes_metrics_psd_traces_and_run_record(tmp_path):
    proc, out = _run(tmp_path, "controller=feedforward", "scenario=offset_tracking", "seeds=[0,1]")
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(out / "metrics.csv")
    assert list(table[["sea_state", "seed"]].itertuples(index=False, name=None)) == [
        (sea, seed) for sea in ("slight", "moderate", "rough", "very_rough") for seed in (0, 1)
    ]
    for column in ("sea_state", "controller", "scenario", "seed", "compensation_pct", "tracking_rms_m", "noise"):
        assert column in table
    assert set(table["controller"]) == {"feedforward"} and set(table["scenario"]) == {"offset_tracking"}
    assert (table["compensation_pct"] > 80).all()
    calm = table[table.sea_state != "very_rough"]  # the very rough sea saturates the winch
    assert (calm["tracking_rms_m"] < 0.05).all()
    psd = pd.read_csv(out / "psd.csv")
    assert len(psd) == len(table) * psd["omega_rad_s"].nunique()
    runs = read_traces(out / "traces.rrd")
    assert set(runs) == {f"{sea}/seed_{s}" for sea in table["sea_state"] for s in (0, 1)}
    moderate = runs["moderate/seed_1"]
    assert len(moderate["compensated"]) == 4001 and moderate["__time__"][-1] == pytest.approx(400.0)
    np.testing.assert_allclose(moderate["compensated"], moderate["z_w"] + moderate["z_winch"], atol=1e-12)
    assert moderate["reference"].max() == pytest.approx(1.0)
    row = table[(table.sea_state == "moderate") & (table.seed == 1)].iloc[0]
    scored = moderate["__time__"] >= row["settle_s"]  # the default leaves the first 5 s out
    assert row["settle_s"] == 5.0 and scored.sum() == 4001 - 50
    rms = np.sqrt(np.mean((moderate["compensated"] - moderate["reference"])[scored] ** 2))
    assert row["compensated_rms_m"] == pytest.approx(rms, rel=1e-6)
    record = json.loads((out / "run.json").read_text())
    assert record["seed"] == 0 and {"numba", "daqp", "onnxruntime"} <= set(record["versions"])
    again, out2 = _run(tmp_path, "controller=feedforward", "scenario=offset_tracking", "seeds=[0,1]", name="again")
    assert again.returncode == 0
    pd.testing.assert_frame_equal(table, pd.read_csv(out2 / "metrics.csv"))


def test_noise_case_reports_the_snr_and_an_override_after_the_case_wins(tmp_path):
    proc, out = _run(tmp_path, "scenario=noise_low", "noise=high", "sea_state=moderate", "traces=false")
    assert proc.returncode == 0, proc.stderr
    row = pd.read_csv(out / "metrics.csv").iloc[0]
    assert (row["scenario"], row["noise"], row["disturbance"]) == ("noise_low", "high", "none")
    # SNR from the spectra alone: RMS of the heave vs sqrt(1e-3 (30 - 3.14)) of the noise
    assert row["snr_db"] == pytest.approx(20 * np.log10(row["uncompensated_rms_m"] / np.sqrt(1e-3 * 26.86)), abs=0.5)
    assert not (out / "traces.rrd").exists()


def test_the_estimators_take_the_high_noise_out_of_what_the_controller_sees(tmp_path):
    rows = {}
    for estimator in ("none", "kalman", "wiener"):
        proc, out = _run(tmp_path, "scenario=noise_high", f"estimator={estimator}", "controller=feedforward",
                         "sea_state=moderate", "traces=false", name=estimator)
        assert proc.returncode == 0, proc.stderr
        rows[estimator] = pd.read_csv(out / "metrics.csv").iloc[0]
    raw, kalman, wiener = rows["none"], rows["kalman"], rows["wiener"]
    assert (raw["estimator"], kalman["estimator"]) == ("none", "kalman")
    assert (raw["controller"], kalman["controller"]) == ("feedforward", "feedforward+kalman")
    assert raw["snr_db"] == kalman["snr_db"]  # the same measurement
    assert "estimate_snr_db" not in raw and kalman["estimate_snr_db"] > kalman["snr_db"] + 20
    # measured (seed 0, 400 s): 77 % raw, 96 % behind the estimator
    assert kalman["compensation_pct"] > raw["compensation_pct"] + 15
    # the noise-aware floor of this sea and noise, behind either estimator (98.7 %; tests/test_noise_floor.py)
    assert "noise_floor_pct" not in raw and 90 < kalman["noise_floor_pct"] < 100
    assert wiener["noise_floor_pct"] == kalman["noise_floor_pct"]
    # the Wiener filter uses the noise band's sharp edges: measured 35.5 dB and 97.4 % against 29.6 dB, 95.8 %
    assert wiener["controller"] == "feedforward+wiener" and wiener["estimate_snr_db"] > kalman["estimate_snr_db"] + 4
    assert wiener["compensation_pct"] > kalman["compensation_pct"] + 1


def test_a_policy_behind_the_estimator_gains_from_a_sensor_faster_than_its_step(tmp_path):
    pct = {}
    for rate in ("null", "100"):
        proc, out = _run(tmp_path, "controller=ddpg", "scenario=noise_high", "estimator=kalman",
                         f"sensor.rate_hz={rate}", "sea_state=slight", "traces=false", name=f"rate_{rate}")
        assert proc.returncode == 0, proc.stderr
        row = pd.read_csv(out / "metrics.csv").iloc[0]
        pct[rate] = row["compensation_pct"]
    # measured (seed 0, 400 s): 48 % with the estimator on the policy's 10 Hz, 82 % on a 100 Hz sensor
    assert pct["100"] > pct["null"] + 20 and pct["100"] > 75


def test_behind_an_mru_the_kalman_filter_takes_out_its_drift_and_phase_lead(tmp_path):
    rows = {}
    for estimator in ("none", "kalman"):
        proc, out = _run(tmp_path, "sensor=mru", f"estimator={estimator}", "controller=feedforward",
                         "sea_state=slight", "traces=false", name=estimator)
        assert proc.returncode == 0, proc.stderr
        rows[estimator] = pd.read_csv(out / "metrics.csv").iloc[0]
    raw, kalman = rows["none"], rows["kalman"]
    assert (raw["controller"], kalman["controller"]) == ("feedforward+mru", "feedforward+mru+kalman")
    assert raw["sensor"] == "mru" and raw["sensor_error_rms_m"] == kalman["sensor_error_rms_m"]
    # the MRU's error is its drift (about 1.2 cm RMS, from 2e-5 m/s^2/sqrt(Hz) through the 1000 s heave
    # filter) and the filter's phase lead, against a 2.9 cm heave: measured (seed 0, 400 s) 1.0 cm, 64.5 % raw
    # and 91.8 % behind the estimator
    assert 0.005 < raw["sensor_error_rms_m"] < 0.03
    assert kalman["compensation_pct"] > raw["compensation_pct"] + 15


def test_a_recorded_history_is_evaluated_like_a_synthetic_one(tmp_path):
    t = np.arange(3001) * 0.1
    csv = tmp_path / "mru.csv"
    csv.write_text("heave_m\n" + "\n".join(f"{0.5 * np.sin(0.7 * ti):.9f}" for ti in t))
    proc, out = _run(tmp_path, "heave=file", f"heave.path={csv}", "controller=lqi", "traces=false")
    assert proc.returncode == 0, proc.stderr
    row = pd.read_csv(out / "metrics.csv").iloc[0]
    assert (row["sea_state"], row["duration_s"]) == ("recorded", 300.0)
    assert row["uncompensated_rms_m"] == pytest.approx(0.5 / np.sqrt(2), rel=0.01)
    # a record is what its motion sensor reported: an MRU model on top of it is refused
    proc, out = _run(tmp_path, "heave=file", f"heave.path={csv}", "sensor=mru", "traces=false", name="mru")
    assert proc.returncode != 0 and "sensor=mru needs a synthetic sea" in proc.stderr
    assert not (out / "metrics.csv").exists()
    assert row["compensation_pct"] > 95


def test_the_shipped_ddpg_policy_evaluates_out_of_the_box(tmp_path):
    proc, out = _run(tmp_path, "controller=ddpg", "sea_state=moderate", "traces=false")
    assert proc.returncode == 0, proc.stderr
    row = pd.read_csv(out / "metrics.csv").iloc[0]
    assert (row["controller"], row["control_dt_s"]) == ("ddpg", 0.1)
    # its own training run measured 99.72 and 99.73 % on 10000 s moderate histories (seeds 2000, 2001;
    # ahc/data/policies/ddpg/metrics.csv), 99.71 % on this 400 s one from 5 s on; the PD gets 90 % in this sea
    assert row["compensation_pct"] > 96


def test_the_shipped_noise_policy_passes_less_sensor_noise_than_the_noise_free_one(tmp_path):
    # the slight sea (3 cm RMS heave) with the low noise: SNR 16.5 dB, the noise matters most there.
    # 10000 s histories (docs/training.md): ddpg_noise 95.2 %, ddpg 75.1 %; on this 400 s one 94.4 and 68.3 %
    # metrics.csv names a shipped policy by its name, or by controller.name when given
    pct = {}
    for controller, extra, name in (("ddpg", ["+controller.name=mine"], "mine"), ("ddpg_noise", [], "ddpg_noise")):
        proc, out = _run(tmp_path, f"controller={controller}", *extra, "scenario=noise_low", "sea_state=slight",
                         "traces=false", name=controller)
        assert proc.returncode == 0, proc.stderr
        row = pd.read_csv(out / "metrics.csv").iloc[0]
        assert row["controller"] == name
        pct[controller] = row["compensation_pct"]
    assert pct["ddpg_noise"] > 90 and pct["ddpg"] < pct["ddpg_noise"] - 10


def test_the_shipped_robust_policy_holds_a_heavy_payload_and_a_late_drive_where_ddpg_does_not(tmp_path):
    # docs/robustness.md (4 seas x 3000 s, seed 6000, moderate sea): at 5 t ddpg_robust 99.3 %, with 100 ms of drive
    # latency 96.4 %, on the design model 99.8 % against ddpg's 99.7 %; on this 400 s moderate history 99.2 / 96.4 /
    # 99.8 % and ddpg 70.9 / 58.4 / 99.7 %
    pct = {}
    for controller in ("ddpg", "ddpg_robust"):
        for case, override in (("nominal", "plant=nominal"), ("5t", "plant=payload_5t"),
                               ("drive_100ms", "actuator.latency_s=0.1")):
            proc, out = _run(tmp_path, f"controller={controller}", override, "sea_state=moderate", "traces=false",
                             name=f"{controller}_{case}")
            assert proc.returncode == 0, proc.stderr
            pct[controller, case] = pd.read_csv(out / "metrics.csv")["compensation_pct"].iloc[0]
    for case in ("5t", "drive_100ms"):
        assert pct["ddpg_robust", case] > 95 and pct["ddpg", case] < pct["ddpg_robust", case] - 20
    assert pct["ddpg_robust", "nominal"] > pct["ddpg", "nominal"] - 0.3  # issue 16's bar on the design model


def test_the_shipped_every_sea_policy_without_preview_beats_the_pd_and_the_lqi_in_beam_seas(tmp_path):
    # docs/training.md ("Folding a fixed predictor into td3_preview"): on these 400 s beam seas (seed 0) ddpg_allsea
    # gives 99.73 / 89.80 / 71.39 / 63.27 %, the LQI (at 100 Hz) 99.62 / 86.96 / 65.35 / 55.74 %, the PD 87.60 / 79.84
    # / 58.71 / 49.54 %
    pct = {}
    for name in ("pd", "lqi", "ddpg_allsea"):
        proc, out = _run(tmp_path, f"controller={name}", "ship.heading_deg=90", "traces=false", name=name)
        assert proc.returncode == 0, proc.stderr
        pct[name] = pd.read_csv(out / "metrics.csv").set_index("sea_state")["compensation_pct"]
    assert (pct["ddpg_allsea"] > pct["pd"] + 5).all()
    assert (pct["ddpg_allsea"] > pct["lqi"]).all()
    assert (pct["ddpg_allsea"].drop("slight") > pct["lqi"].drop("slight") + 2).all()  # where the rope limit binds
    # policy.onnx in onnxruntime, the deployment's function (its actions agree with the .pt2's to 3e-5): the same
    # closed loop to a thousandth of a point
    proc, out = _run(tmp_path, "controller=ddpg_allsea", "ship.heading_deg=90", "traces=false", "policy_runtime=onnx",
                     name="ddpg_allsea_onnx")
    assert proc.returncode == 0, proc.stderr
    onnx = pd.read_csv(out / "metrics.csv").set_index("sea_state")["compensation_pct"]
    assert np.abs(onnx - pct["ddpg_allsea"]).max() < 1e-3


def test_the_shipped_preview_policy_beats_the_pd_in_beam_seas_behind_a_predictor_that_starts_at_once(tmp_path):
    # On these 400 s beam seas (seed 0) the td3_preview shipped since session 32 (docs/training.md, "Two processes for
    # the polish") gives 98.87 / 89.38 / 71.19 / 62.86 % behind its predictor (startup_order 6, the one it was
    # polished behind: policy.json's), 96.55 / 86.87 / 66.56 / 56.82 % behind the one that holds for the first 68.8 s,
    # the PD 87.60 / 79.84 / 58.71 / 49.54 %
    runs = {"pd": ["controller=pd"], "td3_preview": ["controller=td3_preview"],
            "hold": ["controller=td3_preview", "controller.predictor.startup_order=0"],
            "trained": ["controller=policy", "controller.path=builtin:td3_preview", "controller.name=td3_preview"]}
    pct = {}
    for name, overrides in runs.items():
        proc, out = _run(tmp_path, *overrides, "ship.heading_deg=90", "traces=false", name=name)
        assert proc.returncode == 0, proc.stderr
        pct[name] = pd.read_csv(out / "metrics.csv").set_index("sea_state")["compensation_pct"]
    for sea in ("moderate", "rough"):
        assert pct["td3_preview"][sea] > pct["pd"][sea] + 7
    pd.testing.assert_series_equal(pct["td3_preview"], pct["trained"])  # startup_order 6: policy.json's predictor
    assert (pct["td3_preview"] > pct["hold"] + 2).all()  # the first minute is a sixth of these histories


@pytest.mark.parametrize(
    "override,message",
    [
        ("controller=pid", "Available options"),
        ("controller.kp=-1", "controller.kp must be a finite number >= 0"),
        ("controller.dt=0.1", "controller.dt = 0.1 s is too coarse"),
        ("scenario=offset_tracking scenario.reference.ramp=0", "scenario.reference.ramp must be a finite number > 0"),
        ("seeds=[]", "seeds must be a non-empty list"),
        ("settle_s=-1", "settle_s must be a finite number >= 0 s, got -1"),
        ("waves.dt=0", "waves.dt must be a finite number > 0 s, got 0"),
        ("logger.kind=neptune", "logger.kind must be one of ['csv', 'tensorboard', 'mlflow', 'wandb', 'none']"),
        ("settle_s=400", "settle_s = 400 s leaves fewer than 2 samples of a 400 s history"),
        ("+controller.gain=2", "unknown key(s) ['gain'] in 'controller'"),
        ("controller=policy controller.path=builtin:nope",
         "unknown builtin policy 'nope'; available: ['ddpg', 'ddpg_allsea', 'ddpg_noise', 'ddpg_robust', "
         "'td3_preview']"),
        ("controller=policy controller.path=/nonexistent", "controller.path: no policy.pt2 in /nonexistent"),
        ("policy_runtime=tflite", "policy_runtime must be one of ['torch', 'onnx'], got 'tflite'"),
        ("controller=policy controller.path=/nonexistent policy_runtime=onnx",
         "controller.path: no policy.onnx in /nonexistent; export_onnx(folder) writes it from policy.pt2"),
        ("plant.m=0", "plant.m = 0 is out of range: must be finite and > 0"),
        ("controller=ddpg actuator.latency_s=0.015", "actuator.latency_s = 0.015 s is not a multiple of the plant "
                                                     "sub-step 0.01 s"),
        ("estimator=particle", "Available options"),
        ("controller=ddpg sensor.rate_hz=15", "sensor.rate_hz = 15 Hz does not divide the control step 0.1 s"),
        ("estimator=kalman estimator.noise_density=-1", "estimator.noise_density must be null or a finite number >= 0"),
        ("estimator=kalman +estimator.gain=1", "unknown key(s) ['gain'] in 'estimator'"),
        ("estimator=wiener estimator.memory_s=0", "estimator.memory_s must be a finite number > 0 [s]"),
        ("sensor=mru sensor.heave_filter_order=1", "sensor.heave_filter_order must be an integer in [2, 8], got 1"),
        ("sensor=mru sensor.accel_noise=-1", "sensor.accel_noise must be a finite number >= 0 [m/s^2/sqrt(Hz)]"),
        ("controller=ddpg +controller.predictor.startup_order=6",
         "controller.predictor: the policy builtin:ddpg observes no predicted heave preview"),
        ("controller=td3_preview controller.predictor.startup_order=128",
         "ARConfig.startup_order must be an integer in [0, order = 128)"),
        ("controller=td3_preview +controller.predictor.lag=3", "unknown key(s) ['lag'] in 'controller.predictor'"),
    ],
)
def test_bad_input_is_refused_with_the_key_named_and_no_metrics_written(tmp_path, override, message):
    proc, out = _run(tmp_path, *override.split())
    assert proc.returncode != 0
    assert message in proc.stderr
    assert not (out / "metrics.csv").exists()
