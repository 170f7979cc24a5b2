"""The causal heave predictor (ahc.prediction) against independent truths, and ahc-predict end to end."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from hydra import compose, initialize_config_module

from ahc.config import build, build_heave_model, build_sea_states, to_dict
from ahc.evaluation.harness import synthetic_heave
from ahc.prediction import ARConfig, ARPredictor, prediction_error

from conftest import run_app

DT = 0.1
SMALL = ARConfig(order=16, fit_window=100.0, refit_every=10.0)  # first fit at index 16 + 10 + 300 - 2


def _two_sines(n: int) -> np.ndarray:
    """Two rows of a sum of two sinusoids: z[k] satisfies an exact order-4 linear recurrence."""
    t = np.arange(n) * DT
    return np.stack([np.cos(0.6 * t + p) + 0.5 * np.cos(1.1 * t + 2 * p) for p in (0.3, 1.7)])


def test_a_sum_of_two_sinusoids_is_predicted_exactly_after_the_first_fit():
    z = _two_sines(20001)
    predictor = ARPredictor(ARConfig(), 100, DT)
    out = predictor.predict(z)
    assert out.shape == (2, 20001, 100) and out.dtype == np.float64
    err = prediction_error(out, z, DT, start=predictor.first_fit_index * DT)
    assert len(err) == 200 and err["horizon_s"].max() == pytest.approx(10.0)
    assert (err["nrmse"] < 1e-6).all(), err["nrmse"].max()


def test_white_noise_is_unpredictable():
    z = np.random.default_rng(0).standard_normal((2, 30001))
    err = prediction_error(ARPredictor(ARConfig(), 100, DT).predict(z), z, DT)
    assert np.abs(err["nrmse"] - 1).max() < 0.05, err["nrmse"].describe()


@pytest.mark.parametrize("k0", [2000, 2123, 2124, 2125])
def test_predictions_are_strictly_causal(k0):
    rng = np.random.default_rng(1)
    z = np.cumsum(rng.standard_normal((2, 4000)), axis=1)
    predictor = ARPredictor(SMALL, 10, DT)
    assert 2124 in predictor.fit_times(4000)  # a fit time, and the steps beside it
    out = predictor.predict(z)
    changed = z.copy()
    changed[:, k0 + 1 :] = rng.standard_normal((2, 4000 - k0 - 1))
    np.testing.assert_array_equal(predictor.predict(changed)[:, : k0 + 1], out[:, : k0 + 1])
    np.testing.assert_allclose(predictor.predict(z[:, : k0 + 1]), out[:, : k0 + 1], rtol=1e-12, atol=1e-12)


def test_the_last_value_is_held_before_the_first_fit():
    z = np.cumsum(np.random.default_rng(2).standard_normal((3, 1000)), axis=1)
    predictor = ARPredictor(SMALL, 10, DT)
    k = predictor.first_fit_index
    assert k == 16 + 10 + 300 - 2
    out = predictor.predict(z)
    np.testing.assert_array_equal(out[:, :k], np.repeat(z[:, :k, None], 10, axis=2))
    assert not np.allclose(out[:, k], z[:, k, None])
    short = predictor.predict(z[:, :10])  # shorter than the first fit, even than the order
    np.testing.assert_array_equal(short, np.repeat(z[:, :10, None], 10, axis=2))


def test_startup_fits_predict_an_exact_recurrence_before_the_first_full_fit():
    t = np.arange(1500) * DT  # one sinusoid per row: z[k+1] = 2 cos(w dt) z[k] - z[k-1], an order-2 recurrence
    z = np.stack([np.cos(0.6 * t + 0.3), 0.5 * np.cos(0.9 * t + 1.7)])
    held = ARPredictor(ARConfig(), 100, DT)
    startup = ARPredictor(ARConfig(startup_order=3), 100, DT)
    first, full = startup.first_prediction_index, startup.first_fit_index
    assert (first, full, held.first_prediction_index) == (3 + 100 + 15 * 3 - 2, 128 + 100 + 512 - 2, full)
    out, hold = startup.predict(z), held.predict(z)
    truth = np.stack([z[:, k + 1:k + 101] for k in range(first, full)], axis=1)  # (2, full - first, 100)
    err = np.sqrt(((out[:, first:full] - truth) ** 2).mean() / (truth ** 2).mean())
    assert err < 1e-5, err  # the order-3 fits on 45 rows recover it (the ridge's bias aside)
    assert np.sqrt(((hold[:, first:full] - truth) ** 2).mean() / (truth ** 2).mean()) > 0.3  # holding does not
    np.testing.assert_array_equal(out[:, :first], np.repeat(z[:, :first, None], 100, axis=2))  # held before
    np.testing.assert_array_equal(out[:, full:], hold[:, full:])  # the full-order fits are the same


@pytest.mark.parametrize("k0", [60, 80, 81, 82, 135])
def test_startup_predictions_are_strictly_causal(k0):
    rng = np.random.default_rng(5)
    z = np.cumsum(rng.standard_normal((2, 400)), axis=1)
    predictor = ARPredictor(ARConfig(order=16, fit_window=100.0, startup_order=3, startup_refit_every=0.5), 10, DT)
    assert predictor.first_prediction_index == 16 * 3 + 10 - 2 and 81 in range(56, 324, 5)  # a startup fit time
    out = predictor.predict(z)
    changed = z.copy()
    changed[:, k0 + 1:] = rng.standard_normal((2, 400 - k0 - 1))
    np.testing.assert_array_equal(predictor.predict(changed)[:, :k0 + 1], out[:, :k0 + 1])


def test_batch_rows_are_independent():
    z = np.cumsum(np.random.default_rng(3).standard_normal((3, 1500)), axis=1)
    predictor = ARPredictor(SMALL, 5, DT)
    np.testing.assert_allclose(predictor.predict(z)[1], predictor.predict(z[1:2])[0], rtol=1e-12, atol=1e-12)


def test_a_moderate_sea_is_predictable_for_seconds_and_noise_is_scored_against_the_truth():
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        cfg = compose(config_name="predict", overrides=["sea_state=moderate"])
    models = {n: build_heave_model(s, cfg.ship, to_dict(cfg.waves)) for n, s in build_sea_states(cfg.sea_state).items()}
    _, _, z, _ = synthetic_heave(models, [7], 3000.0, DT, DT)
    noisy = z + 0.01 * np.random.default_rng(4).standard_normal(z.shape)
    predictor = ARPredictor(ARConfig(), 100, DT)
    clean = prediction_error(predictor.predict(z), z, DT)["nrmse"].to_numpy()
    measured = prediction_error(predictor.predict(noisy), z, DT)["nrmse"].to_numpy()
    assert clean[9] < 0.01 and measured[9] < 0.1  # 1 s ahead
    assert (np.maximum.accumulate(clean) - clean).max() < 0.01  # the error grows with the horizon
    assert (measured > clean).all() and measured[-1] < 1


@pytest.mark.parametrize(
    "field,value",
    [("order", 0), ("order", -3), ("order", 2.5), ("order", True), ("fit_window", 0.0), ("fit_window", -1.0),
     ("fit_window", math.nan), ("fit_window", math.inf), ("fit_window", True), ("refit_every", 0),
     ("refit_every", math.nan), ("ridge", 0.0), ("ridge", -1e-8), ("ridge", math.nan), ("ridge", 2.0),
     ("ridge", False), ("ridge", "1e-8"), ("startup_order", -1), ("startup_order", 128), ("startup_order", 2.0),
     ("startup_order", True), ("startup_refit_every", 0.0), ("startup_refit_every", math.nan)],
)
def test_bad_config_values_are_refused_naming_the_key(field, value):
    with pytest.raises(ValueError, match=f"ARConfig.{field} must be"):
        ARConfig(**{field: value})


def test_bad_predictor_and_error_arguments_are_refused():
    with pytest.raises(ValueError, match="horizon must be"):
        ARPredictor(ARConfig(), 0, DT)
    with pytest.raises(ValueError, match="dt must be"):
        ARPredictor(ARConfig(), 10, 0.0)
    with pytest.raises(ValueError, match="ARConfig.fit_window = 30.0 s holds 300 samples"):
        ARPredictor(ARConfig(order=16, fit_window=30.0), 10, DT)
    with pytest.raises(ValueError, match="finite"):
        ARPredictor(SMALL, 10, DT).predict(np.full((1, 500), np.nan))
    with pytest.raises(ValueError, match="pred must be"):
        prediction_error(np.zeros((1, 500, 3)), np.zeros((2, 500)), DT)
    with pytest.raises(ValueError, match="start = 60.0 s leaves no sample"):
        prediction_error(np.zeros((1, 500, 3)), np.zeros((1, 500)), DT, start=60.0)


def test_the_config_defaults_are_the_dataclass_defaults():
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        cfg = compose(config_name="predict")
    assert build(ARConfig, cfg.predictor, "predictor") == ARConfig()
    assert cfg.warmup == ARConfig().fit_window and list(cfg.sea_state) == ["slight", "moderate", "rough", "very_rough"]


ARGS = ["waves.duration=1200", "predictor.fit_window=300", "threads=1"]


def _run(tmp_path, *overrides, name="run"):
    out = tmp_path / name
    return run_app("predict", f"hydra.run.dir={out}", *ARGS, *overrides), out


def test_predict_app_writes_the_error_table_and_run_record(tmp_path):
    proc, out = _run(tmp_path, "noise=low", "horizons_s=[0.5,1,3]", "seeds=[0,1]")
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(out / "prediction_error.csv")
    assert list(table.columns) == ["sea_state", "seed", "noise", "horizon_s", "nrmse"]
    assert list(table[["sea_state", "seed", "horizon_s"]].itertuples(index=False, name=None)) == [
        (sea, seed, h) for sea in ("slight", "moderate", "rough", "very_rough") for seed in (0, 1) for h in (0.5, 1, 3)
    ]
    assert set(table["noise"]) == {"low"} and table["nrmse"].between(0, 0.5).all()
    first = table[table.horizon_s == 0.5].set_index(["sea_state", "seed"])["nrmse"]
    assert (first["slight"] > 0.02).all()  # the 5 mm noise of the measured input, against the truth
    rougher = table[table.sea_state != "slight"].set_index(["sea_state", "seed", "horizon_s"])["nrmse"].unstack()
    assert (rougher[3.0] > rougher[0.5]).all()
    record = json.loads((out / "run.json").read_text())
    assert record["seed"] == 0 and "predicted in" in proc.stdout and "very_rough" in proc.stdout


@pytest.mark.parametrize(
    "override,message",
    [("horizons_s=[0.05]", "horizons_s must be a non-empty list of positive multiples"),
     ("+predictor.lag=3", "unknown key(s) ['lag'] in 'predictor'")],
)
def test_predict_app_refuses_bad_input_naming_the_key(tmp_path, override, message):
    proc, _ = _run(tmp_path, override, "sea_state=slight")
    assert proc.returncode != 0 and message in proc.stderr, proc.stderr[-2000:]
