"""The fixed heave predictor against processes with a known best predictor, and the folded policy against the
preview policy behind that predictor."""

import math

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_module

from ahc.agents.fold import fold_preview
from ahc.agents.networks import DeterministicPolicy
from ahc.apps.fold import fold
from ahc.envs.observation import ObservationLayout
from ahc.prediction.fixed import fit_fixed_predictor, fixed_prediction, fixed_prediction_error


def test_the_fit_recovers_an_ar1_process_best_predictor():
    # x[k+1] = a x[k] + e: the best h-step predictor is a^h x[k], no weight on older samples.
    rng, a = np.random.default_rng(0), 0.9
    e = rng.standard_normal((4, 20000))
    x = np.zeros_like(e)
    for k in range(1, e.shape[1]):
        x[:, k] = a * x[:, k - 1] + e[:, k]
    c = fit_fixed_predictor(x, lags=3, horizons=[1, 3])
    np.testing.assert_allclose(c[-1], [a, a ** 3], atol=0.02)  # the newest lag is the last row
    np.testing.assert_allclose(c[:-1], 0.0, atol=0.02)


def test_two_sinusoids_are_predicted_exactly_from_four_lags():
    # a sum of two sinusoids obeys a 4th-order linear recurrence: four lags predict it at any horizon
    t = np.arange(3000) * 0.1
    z = np.stack([np.sin(0.6 * t + p) + 0.5 * np.sin(1.3 * t + 2 * p) for p in (0.0, 1.0, 2.0)])
    c = fit_fixed_predictor(z, lags=4, horizons=[1, 10, 30], ridge=1e-12)
    assert fixed_prediction_error(z, c, [1, 10, 30], start=4).max() < 1e-4


def test_a_prediction_reads_only_the_past():
    z = np.random.default_rng(1).standard_normal((2, 400))
    c = np.random.default_rng(2).standard_normal((8, 3))
    before = fixed_prediction(z, c)
    z2 = z.copy()
    z2[:, 201:] += 5.0
    after = fixed_prediction(z2, c)
    np.testing.assert_array_equal(before[:, :201], after[:, :201])
    assert not np.allclose(before[:, 201], after[:, 201])


@pytest.mark.parametrize("kwargs, message", [
    ({"lags": 0, "horizons": [1]}, "lags must be an integer >= 1"),
    ({"lags": 4, "horizons": [0, 2]}, "horizons must be integers >= 1"),
    ({"lags": 4, "horizons": [1], "ridge": 0.0}, r"ridge must be a number in \(0, 1\]"),
    ({"lags": 4, "horizons": [1], "ridge": float("nan")}, r"ridge must be a number in \(0, 1\]"),
    ({"lags": 90, "horizons": [20]}, "at least 90 are needed"),
])
def test_the_fit_refuses_bad_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        fit_fixed_predictor(np.zeros((2, 100)), **kwargs)


def _preview_policy(preview: int = 3, hidden: int = 16, seed: int = 0):
    """A random one-frame policy on [4 measurements, preview, 2 drive channels], with a linear path."""
    g = torch.Generator().manual_seed(seed)
    layout = ObservationLayout(preview=preview, drive=True)
    w = [torch.randn(hidden, layout.width, generator=g) * 0.3, torch.randn(1, hidden, generator=g) * 0.3]
    b = [torch.randn(hidden, generator=g) * 0.1, torch.randn(1, generator=g) * 0.1]
    policy = DeterministicPolicy(w, b, u_max=10.0, skip=torch.randn(1, layout.width, generator=g) * 0.1)
    meta = {"dt": 0.1, "n_substeps": 10, "u_max": 10.0, "preview": {"steps": preview, "stride": 2, "kind": "perfect"},
            "observation": {"preview": preview, "drive": True, "history": 1, "base": False, "pressure": False,
                            "history_inputs": "all", "width": layout.width}}
    return policy, meta


def test_the_folded_policy_is_the_preview_policy_behind_the_predictor():
    policy, meta = _preview_policy()
    lags = 5
    c = torch.randn(lags, 3, generator=torch.Generator().manual_seed(3), dtype=torch.float64)
    folded, entries = fold_preview(policy, meta, c.numpy())
    layout = ObservationLayout.from_meta(entries)
    assert layout == ObservationLayout(preview=0, drive=True, history=lags)
    assert folded.n_inputs == lags * 6 == entries["observation"]["width"]
    frames = torch.randn(7, lags, 6, generator=torch.Generator().manual_seed(4))  # oldest first
    newest = frames[:, -1]
    preview = frames[:, :, 2].double() @ c  # the heave channel of every frame through the predictor
    source_obs = torch.cat([newest[:, :4], preview.float(), newest[:, 4:]], dim=1)
    torch.testing.assert_close(folded(frames.reshape(7, -1)), policy(source_obs), rtol=1e-5, atol=1e-5)
    # the frames in the wrong order give another command: the fold is not symmetric in time
    assert not torch.allclose(folded(frames.flip(1).reshape(7, -1)), policy(source_obs), atol=1e-3)
    assert entries["fold"] == {"lags": lags, "inputs": ["heave"], "replaced_preview": meta["preview"]}
    assert entries["preview"]["steps"] == 0


def test_fold_refuses_what_it_cannot_fold():
    policy, meta = _preview_policy()
    with pytest.raises(ValueError, match=r"policy: the predictor's coefficients must be finite, \(lags, 3\)"):
        fold_preview(policy, meta, np.zeros((5, 4)))
    with pytest.raises(ValueError, match="must be finite"):
        fold_preview(policy, meta, np.full((5, 3), math.nan))
    no_preview = {**meta, "observation": {**meta["observation"], "preview": 0, "width": 6}}
    with pytest.raises(ValueError, match="observes no heave preview"):
        fold_preview(policy, no_preview, np.zeros((5, 3)))
    frames = {**meta, "observation": {**meta["observation"], "history": 2}}
    with pytest.raises(ValueError, match="only a one-frame preview policy"):
        fold_preview(policy, frames, np.zeros((5, 3)))


def _fold_cfg(*overrides):
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        return compose(config_name="fold", overrides=["history=8", "fit.records=4", "fit.duration=200",
                                                      "check.records=2", *overrides])


def test_ahc_fold_folds_td3_preview_into_a_history_policy():
    folded, entries, coefficients, errors, draws = fold(_fold_cfg())
    assert ObservationLayout.from_meta(entries) == ObservationLayout(drive=True, history=8)
    assert folded(torch.zeros(3, 48)).shape == (3, 1)
    assert len(coefficients) == 2 * 8 * 25 and set(coefficients["lag_s"].round(6)) == {round(-0.1 * i, 6)
                                                                                       for i in range(8)}
    sums = coefficients.groupby(["input", "horizon_s"])["coefficient"].sum()  # fit.hold: a constant history holds
    np.testing.assert_allclose(sums["heave"], 1.0, atol=1e-8)
    np.testing.assert_allclose(sums["rate"], 0.0, atol=1e-8)
    check = errors[errors["set"] == "check"].set_index("horizon_s")["nrmse"]
    assert check.index[0] == pytest.approx(0.2) and check.index[-1] == pytest.approx(5.0)
    assert check.iloc[0] < 0.01 < check.iloc[-1]  # 0.2 s ahead nearly exact; 5 s ahead from 0.8 s of history not
    assert list(draws["set"]) == ["fit"] * 4 + ["check"] * 2


@pytest.mark.parametrize("override, message", [
    ("history=0", "history must be an integer >= 1, got 0"),
    ("fit.records=0", "fit.records must be an integer >= 1, got 0"),
    ("fit.duration=-1", "fit.duration must be a finite number > 0 s"),
    ("fit.ridge=2", r"fit.ridge must be a number in \(0, 1\]"),
    ("fit.hold=maybe", "fit.hold must be true or false, got 'maybe'"),
    ("check.seed=4242", r"check.seed must differ from fit.seed \(4242\)"),
    ("policy=builtin:ddpg", "observes no heave preview: there is nothing to fold"),
    ("waves.dt=0.05", r"waves.dt = 0.05 s but the policy 'builtin:td3_preview' runs at dt = 0.1 s"),
])
def test_ahc_fold_names_the_bad_key(override, message):
    with pytest.raises(ValueError, match=message):
        fold(_fold_cfg(override))


def test_hold_makes_a_constant_history_predict_itself_and_keeps_an_exact_fit_exact():
    t = np.arange(3000) * 0.1
    z = np.stack([np.sin(0.6 * t + p) + 0.5 * np.sin(1.3 * t + 2 * p) for p in (0.0, 1.0, 2.0)])
    free = fit_fixed_predictor(z, lags=8, horizons=[1, 10, 30], ridge=1e-12)
    held = fit_fixed_predictor(z, lags=8, horizons=[1, 10, 30], ridge=1e-12, hold=True)
    assert np.abs(free.sum(axis=0) - 1).max() > 0.1  # the zero-mean waves leave the gain free
    np.testing.assert_allclose(held.sum(axis=0), 1.0, atol=1e-9)
    np.testing.assert_allclose(fixed_prediction(np.full((1, 20), 0.7), held)[0, -1], 0.7, atol=1e-9)
    # 8 lags leave room for the constraint: the sinusoids are still predicted exactly
    assert fixed_prediction_error(z, held, [1, 10, 30], start=8).max() < 1e-3  # (large, ill-conditioned weights)


def test_one_sample_of_a_sinusoid_and_its_rate_predict_it_at_any_horizon():
    # z = sin(w t): z(t + h) = cos(w h) z(t) + sin(w h) / w zdot(t), exactly
    w, dt = 0.7, 0.1
    t = np.arange(2000) * dt
    z, zdot = np.sin(w * t)[None], w * np.cos(w * t)[None]
    c = fit_fixed_predictor(z, lags=1, horizons=[5, 20], ridge=1e-12, rate=zdot)
    h = np.array([5, 20]) * dt
    np.testing.assert_allclose(c, [np.cos(w * h), np.sin(w * h) / w], atol=1e-6)
    assert fixed_prediction_error(z, c, [5, 20], rate=zdot).max() < 1e-6


def test_the_fold_reads_the_rate_channel_too():
    policy, meta = _preview_policy()
    lags = 4
    c = torch.randn(2 * lags, 3, generator=torch.Generator().manual_seed(5), dtype=torch.float64)
    folded, entries = fold_preview(policy, meta, c.numpy(), rate=True)
    assert entries["fold"]["inputs"] == ["heave", "rate"] and folded.n_inputs == lags * 6
    frames = torch.randn(5, lags, 6, generator=torch.Generator().manual_seed(6))
    preview = torch.cat([frames[:, :, 2], frames[:, :, 3]], dim=1).double() @ c  # heave lags, then rate lags
    source_obs = torch.cat([frames[:, -1, :4], preview.float(), frames[:, -1, 4:]], dim=1)
    torch.testing.assert_close(folded(frames.reshape(5, -1)), policy(source_obs), rtol=1e-5, atol=1e-5)
    with pytest.raises(ValueError, match=r"\(2 lags, 3\)"):
        fold_preview(policy, meta, np.zeros((5, 3)), rate=True)
