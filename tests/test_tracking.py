"""Experiment tracking (ahc.tracking, the ``logger`` group): TensorBoard and MLflow from ahc-train,
MLflow from ahc-evaluate, TensorBoard from ahc-report, wandb offline (when installed), and refusals.

The apps run in this process (`conftest.run_app`), with tiny budgets and, for
ahc-train, without the policy's ONNX export (tested in test_training.py; it takes most of a tiny run)."""

import numpy as np
import pandas as pd
import pytest
from hydra import compose, initialize_config_module

from ahc.apps import report as report_app
from ahc.agents import export
from ahc.tracking import (
    LOGGER_KINDS, LoggerConfig, build_logger_config, close_logger, logger_preset, make_logger, table_scalars,
)
from ahc.tracking import loggers as tracking_loggers

from conftest import run_app

#: 400 frames (2 batches of 2 envs x 100 steps, 20 updates each), 4 episodes, one validation at 400.
TINY = [
    "sea_state=moderate", "train.total_frames=400", "train.envs=2", "train.frames_per_batch=200",
    "train.init_random_frames=200", "train.utd_ratio=0.1", "train.eval_every=400", "train.checkpoint_every=400",
    "train.pool_records=2", "train.pool_duration=100", "validation.duration=30", "final.duration=60",
    "env.episode_steps=100", "progress=false", "threads=1",
]
EVALUATE = ["sea_state=moderate", "waves.duration=200", "seeds=[0,1]", "traces=false", "threads=1"]
#: The MLflow file store is deprecated (MLflow 3.x): whatever it warns must not fail the tests.
mlflow_quiet = pytest.mark.filterwarnings("ignore:.*[Ff]ile.*store", "ignore::FutureWarning",
                                          "ignore::DeprecationWarning")


def _app(app, monkeypatch, out, *overrides):
    """ahc-<app> in this process (`conftest.run_app`) into the run directory ``out``, without the ONNX export."""
    monkeypatch.setattr(export, "_to_onnx", lambda program: (b"", {}), raising=False)
    return run_app(app, f"hydra.run.dir={out}", *overrides)


def _ok(app, monkeypatch, out, *overrides):
    proc = _app(app, monkeypatch, out, *overrides)
    assert proc.returncode == 0, proc.stderr[-3000:]


def _scalars(folder) -> dict[str, list[tuple[int, float]]]:
    """{tag: [(step, value), ...]} of the TensorBoard event files in ``folder``."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(folder), size_guidance={"scalars": 0})
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


def test_train_writes_tensorboard_events_with_the_scalars_hparams_and_final_metrics(tmp_path, monkeypatch):
    pytest.importorskip("tensorboard")
    out = tmp_path / "run"
    _ok("train", monkeypatch, out, "logger=tensorboard", *TINY)
    scalars = _scalars(out / "tb")
    assert {"loss_actor", "loss_value", "episode_reward", "episode_compensation_pct", "validation_moderate_pct",
            "final/moderate/compensation_pct", "final/moderate/oracle_pct",
            "final/moderate/fraction_of_oracle"} <= set(scalars)
    assert [s for s, _ in scalars["loss_actor"]] == [200, 400]
    assert [s for s, _ in scalars["episode_reward"]] == [200, 200, 400, 400]  # 2 envs, episodes of 100 steps
    curve = pd.read_csv(out / "learning_curve.csv")
    np.testing.assert_allclose([v for _, v in scalars["episode_reward"]], curve["reward"], rtol=1e-6)
    validation = pd.read_csv(out / "validation.csv")
    assert scalars["validation_moderate_pct"] == [
        (400, pytest.approx(validation["compensation_pct"].iloc[0], rel=1e-6))]
    metrics = pd.read_csv(out / "metrics.csv")
    for name in ("compensation_pct", "oracle_pct", "fraction_of_oracle"):
        assert scalars[f"final/moderate/{name}"] == [(400, pytest.approx(metrics[name].iloc[0], rel=1e-6))]
    hparams = [p for p in (out / "tb").iterdir() if p.is_dir()]  # add_hparams' sub-run
    assert len(hparams) == 1 and list(hparams[0].glob("events.out.tfevents.*"))
    assert not (out / "logs").exists()  # the CSV default is replaced, not added to


def _mlflow_run(uri, experiment):
    from mlflow.tracking import MlflowClient

    client = MlflowClient(uri)
    runs = client.search_runs([client.get_experiment_by_name(experiment).experiment_id])
    assert len(runs) == 1
    return client, runs[0]


@mlflow_quiet
def test_train_logs_to_an_mlflow_file_store_in_the_run(tmp_path, monkeypatch):
    pytest.importorskip("mlflow")
    out = tmp_path / "run"
    _ok("train", monkeypatch, out, "logger=mlflow", "oracle.enabled=false", *TINY)
    client, run = _mlflow_run((out / "mlruns").as_uri(), "ahc-train")
    assert (run.info.run_name, run.info.status, run.data.tags["ahc.app"]) == ("run", "FINISHED", "ahc-train")
    assert run.data.params["train.total_frames"] == "400" and run.data.params["agent.kind"] == "ddpg"
    assert run.data.params["validation.seeds"] == "[1000]"
    history = client.get_metric_history(run.info.run_id, "validation_moderate_pct")
    validation = pd.read_csv(out / "validation.csv")
    assert [(m.step, m.value) for m in history] == [(400, pytest.approx(validation["compensation_pct"].iloc[0]))]
    assert [m.step for m in client.get_metric_history(run.info.run_id, "loss_value")] == [200, 400]
    metrics = pd.read_csv(out / "metrics.csv")
    assert run.data.metrics["final/moderate/compensation_pct"] == pytest.approx(metrics["compensation_pct"].iloc[0])
    assert "final/moderate/oracle_pct" not in run.data.metrics  # the bound was disabled


@mlflow_quiet
def test_evaluate_logs_metrics_csv_to_mlflow(tmp_path, monkeypatch):
    pytest.importorskip("mlflow")
    out, store = tmp_path / "eval", tmp_path / "shared" / "mlruns"
    _ok("evaluate", monkeypatch, out, "logger=mlflow", f"logger.tracking_uri={store.as_uri()}",
        "logger.exp_name=pd-moderate", *EVALUATE)
    _, run = _mlflow_run(store.as_uri(), "pd-moderate")
    table = pd.read_csv(out / "metrics.csv")
    skip = {"seed", "control_dt_s", "duration_s", "settle_s"}
    expected = {f"{row.sea_state}/seed_{row.seed}/{column}": getattr(row, column) for row in table.itertuples()
                for column in table.select_dtypes("number").columns if column not in skip}
    assert {"moderate/seed_0/compensation_pct", "moderate/seed_1/oracle_pct",
            "moderate/seed_1/fraction_of_oracle"} <= set(expected)
    assert run.data.metrics == pytest.approx(expected, rel=1e-9)
    assert run.data.params["controller.kind"] == "pd" and run.data.params["seeds"] == "[0, 1]"
    assert not (out / "mlruns").exists()  # the configured store, not the run's


def test_evaluate_logs_nothing_by_default(tmp_path, monkeypatch):
    out = tmp_path / "eval"
    _ok("evaluate", monkeypatch, out, *EVALUATE, "oracle.enabled=false")
    assert (out / "metrics.csv").is_file()
    assert not {"logs", "tb", "mlruns", "wandb"} & {p.name for p in out.iterdir()}


def _fake_sweep(root):
    for controller, comp in (("pd", 90.0), ("ddpg", 98.0)):
        for seed in (0, 1):
            run = root / f"{controller}_{seed}"
            run.mkdir(parents=True)
            pd.DataFrame({
                "sea_state": ["moderate", "rough"], "seed": seed, "controller": controller,
                "scenario": "compensation", "compensation_pct": [comp + seed, comp - 1 + seed],
                "oracle_pct": [99.5 + seed / 10, 99.0],
            }).to_csv(run / "metrics.csv", index=False)


def test_report_logs_its_headline_table_to_tensorboard(tmp_path):
    pytest.importorskip("tensorboard")
    _fake_sweep(tmp_path / "sweep")
    report_app.main([str(tmp_path / "sweep"), "--logger", "tensorboard"])
    scalars = _scalars(tmp_path / "sweep" / "report" / "tb")
    assert scalars == {
        "compensation/pd/moderate": [(0, 90.5)], "compensation/pd/rough": [(0, 89.5)],
        "compensation/ddpg/moderate": [(0, 98.5)], "compensation/ddpg/rough": [(0, 97.5)],
        "compensation/oracle/moderate": [(0, pytest.approx(99.55))], "compensation/oracle/rough": [(0, 99.0)],
    }


def test_report_refuses_a_bad_logger_option(tmp_path, capsys):
    _fake_sweep(tmp_path / "sweep")
    with pytest.raises(SystemExit) as exit_:
        report_app.main([str(tmp_path / "sweep"), "--logger", "csv", "--logger-option", "projcet=x"])
    assert exit_.value.code == 2 and "unknown key(s) ['projcet'] in 'logger'" in capsys.readouterr().err
    assert not (tmp_path / "sweep" / "report").exists()  # refused before the report


def test_wandb_logs_offline(tmp_path, monkeypatch):
    pytest.importorskip("wandb")
    monkeypatch.setenv("WANDB_SILENT", "true")
    cfg = build_logger_config(logger_preset("wandb"))
    logger = make_logger(cfg, tmp_path, "run")
    logger.log_scalar("moderate/seed_0/compensation_pct", 95.0, step=0)
    close_logger(logger)
    assert list((tmp_path / "wandb").glob("offline-run-*"))


def test_the_presets_build_and_csv_is_the_trainers_default(tmp_path):
    for kind in LOGGER_KINDS:
        assert build_logger_config(logger_preset(kind)).kind == kind
    assert build_logger_config(logger_preset("csv")) == LoggerConfig() == build_logger_config(None)
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        assert compose(config_name="train").logger.kind == "csv"
        assert compose(config_name="evaluate").logger.kind == "none"
        assert compose(config_name="evaluate", overrides=["logger=mlflow"]).logger.tracking_uri is None
    logger = make_logger(LoggerConfig(), tmp_path, "run")  # what Trainer wrote before the group: <run>/logs
    logger.log_scalar("loss_actor", 1.5, step=200)
    close_logger(logger)
    assert (tmp_path / "logs" / "scalars" / "loss_actor.csv").read_text() == "200,1.5\n"
    assert make_logger(build_logger_config({"kind": "none"}), tmp_path, "run") is None


@pytest.mark.parametrize("node, message", [
    ({"kind": "neptune"}, r"logger.kind must be one of \['csv', 'tensorboard', 'mlflow', 'wandb', 'none'\], "
                          "got 'neptune'"),
    ({"kind": "csv", "projcet": "ahc"}, r"unknown key\(s\) \['projcet'\] in 'logger'; allowed: \['kind'"),
    ({"kind": "tensorboard", "tracking_uri": "file:/x"}, r"unknown key\(s\) \['tracking_uri'\] in 'logger'"),
    ({"kind": "mlflow", "log_final": "yes"}, "logger.log_final must be true or false, got 'yes'"),
    ({"kind": "csv", "dir": ""}, "logger.dir must be a non-empty path"),
])
def test_bad_logger_configs_are_refused_by_key(node, message):
    with pytest.raises(ValueError, match=message):
        build_logger_config(node)


def test_train_refuses_a_bad_logger_kind_before_training(tmp_path, monkeypatch):
    proc = _app("train", monkeypatch, tmp_path / "run", "logger.kind=neptune", *TINY)
    assert proc.returncode != 0
    assert "logger.kind must be one of ['csv', 'tensorboard', 'mlflow', 'wandb', 'none'], got 'neptune'" in proc.stderr
    assert not (tmp_path / "run" / "checkpoints").exists()


@pytest.mark.parametrize("kind, hint", [("tensorboard", "pip install tensorboard"),
                                        ("mlflow", r"pip install 'ahc\[tracking\]'"), ("wandb", "pip install wandb")])
def test_a_missing_tracker_names_the_package_to_install(tmp_path, monkeypatch, kind, hint):
    monkeypatch.setattr(tracking_loggers, "find_spec", lambda name: None)
    with pytest.raises(ModuleNotFoundError, match=f"logger={kind} needs the {kind} package.*{hint}"):
        make_logger(build_logger_config(logger_preset(kind)), tmp_path, "run")


def test_table_scalars_name_sea_seed_and_metric():
    table = pd.DataFrame({"sea_state": ["moderate"], "seed": [3], "controller": ["pd"], "compensation_pct": [91.0],
                          "settle_s": [5.0]})
    assert table_scalars(table) == {"moderate/seed_3/compensation_pct": 91.0}
