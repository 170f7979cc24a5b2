"""The evaluation harness: shared realisations across control rates, the offset profile, metrics and PSDs."""

import numpy as np
import pytest
import torch

from ahc.config import build_heave_model
from ahc.controllers import FeedforwardConfig, feedforward_law, pd_law
from ahc.evaluation import metrics
from ahc.evaluation.harness import (
    Scenario, exogenous, metrics_table, psd_table, resample_record, run_law, signals, synthetic_heave,
)
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.signals import PAPER_DISTURBANCE, PAPER_NOISE, OffsetProfile
from ahc.winch import WinchParams

MODELS = {name: build_heave_model(PAPER_SEA_STATES[name], {}, {}) for name in ("slight", "moderate")}


def test_a_sea_sampled_at_the_control_rate_is_the_record_sea():
    seas, seeds, z, zdot = synthetic_heave(MODELS, [3], 200.0, 0.1, 0.01)
    _, _, z10, zdot10 = synthetic_heave(MODELS, [3], 200.0, 0.1, 0.1)
    assert seas == ("slight", "moderate") and seeds == (3, 3)
    np.testing.assert_allclose(z[:, ::10], z10, atol=1e-12)
    np.testing.assert_allclose(zdot[:, ::10], zdot10, atol=1e-12)
    # and the rate is the derivative of the heave (central difference at 100 Hz, O(h^2))
    np.testing.assert_allclose(np.gradient(z, 0.01, axis=1)[:, 1:-1], zdot[:, 1:-1], atol=2e-4)


def test_realisations_do_not_depend_on_the_other_seeds_or_sea_states():
    _, _, z_one, _ = synthetic_heave({"moderate": MODELS["moderate"]}, [5], 100.0, 0.1, 0.1)
    _, _, z_two, _ = synthetic_heave({"moderate": MODELS["moderate"]}, [4, 5], 100.0, 0.1, 0.1)
    np.testing.assert_array_equal(z_one[0], z_two[1])
    assert not np.allclose(z_two[0], z_two[1])


def test_noise_and_disturbance_are_one_realisation_on_any_grid():
    n10, n100 = (
        exogenous(("moderate",), (0,), np.zeros((1, 1001 * s - s + 1)), np.zeros((1, 1001 * s - s + 1)), 0.1,
                  0.1 / s, PAPER_NOISE["high"], PAPER_DISTURBANCE)
        for s in (1, 10)
    )
    np.testing.assert_allclose(n100.noise[:, ::10], n10.noise, atol=1e-12)
    np.testing.assert_allclose(n100.disturbance[:, ::10], n10.disturbance, atol=1e-12)
    # variance = density x bandwidth (the flat spectrum)
    assert np.var(n100.noise[0, :, 0]) == pytest.approx(1e-3 * (30 - 3.14), rel=0.1)


def test_offset_profile_by_hand():
    p = OffsetProfile(amplitude=2.0, start=10.0, ramp=4.0, hold=6.0)
    t = np.linspace(0, 40, 40001)
    r, rdot = p.evaluate(t)
    assert r[t <= 10].max() == 0 and r[t >= p.end].max() == 0
    assert r[(t >= 14) & (t <= 20)].min() == pytest.approx(2.0)
    assert r[np.searchsorted(t, 12.0)] == pytest.approx(1.0)  # half way up the raised cosine
    np.testing.assert_allclose(rdot[1:-1], np.gradient(r, t)[1:-1], atol=5e-4)  # 1.5e-4 at the kinks
    assert rdot.max() == pytest.approx(np.pi * 2.0 / (2 * 4.0), rel=1e-6)
    with pytest.raises(ValueError, match="scenario.reference.ramp must be a finite number > 0"):
        OffsetProfile(ramp=0.0)


def test_metrics_and_psd_tables_follow_the_definitions():
    law = feedforward_law(FeedforwardConfig())
    seas, seeds, z, zdot = synthetic_heave(MODELS, [0], 3000.0, 0.1, law.dt)
    scenario = Scenario("offset_tracking", OffsetProfile())
    exo = exogenous(seas, seeds, z, zdot, 0.1, law.dt, PAPER_NOISE["low"], None, scenario.reference)
    sig = signals(exo, run_law(law, exo))
    table = metrics_table(exo, sig, law.name, scenario, WinchParams(), law.u_max)
    err = sig["compensated"] - sig["reference"]
    by_hand = 100 * (1 - np.sqrt(np.mean(err**2, axis=1)) / np.sqrt(np.mean(sig["z_winch"] ** 2, axis=1)))
    np.testing.assert_allclose(table["compensation_pct"], by_hand, rtol=1e-12)
    assert list(table["sea_state"]) == ["slight", "moderate"] and (table["duration_s"] == 3000.0).all()
    assert (table["tracking_rms_m"] < 0.02).all()  # the feedforward law follows the 1 m offset
    np.testing.assert_allclose(table["snr_db"], metrics.snr_db(sig["z_winch"], sig["noise_z"]))
    psd = psd_table(exo, sig, law.name, scenario)
    omega, s_comp = metrics.psd(err, 0.1)  # the Welch estimate itself is checked in test_metrics.py
    for b, (sea, group) in enumerate(psd.groupby("sea_state", sort=False)):
        np.testing.assert_array_equal(group["omega_rad_s"], omega)
        np.testing.assert_array_equal(group["psd_compensated"], s_comp[b])
        # the compensation shows in the spectrum: at the heave's peak the PSD drops by >= 30 dB
        peak = group["psd_uncompensated"].idxmax()
        assert group.loc[peak, "psd_compensated"] < 1e-3 * group.loc[peak, "psd_uncompensated"]


def test_a_settle_time_leaves_the_start_up_out_of_every_metric():
    """By hand: 1 m of error for the first 5 s (the start from rest), then 1 % of the heave. From
    settle_s = 5 s on the compensation is exactly 99 %; over the whole history the start-up weighs."""
    t = np.arange(1001) * 0.1
    z = np.sin(0.5 * t)[None]
    comp = np.where(t < 5.0, 1.0, 0.01 * z[0])[None]
    exo = exogenous(("moderate",), (0,), z, np.zeros_like(z), 0.1, 0.1)
    zeros = np.zeros_like(z)
    sig = {"z_winch": z, "z_w": comp - z, "compensated": comp, "reference": zeros, "u_p": zeros, "x_p": zeros,
           "pressure": zeros, "reward": zeros}
    settled = metrics_table(exo, sig, "hand", Scenario(), WinchParams(), 10.0, settle_s=5.0).iloc[0]
    whole = metrics_table(exo, sig, "hand", Scenario(), WinchParams(), 10.0).iloc[0]
    assert settled["compensation_pct"] == pytest.approx(99.0, abs=1e-12)
    assert settled["compensated_max_abs_m"] == pytest.approx(0.01, abs=1e-4) and whole["compensated_max_abs_m"] == 1
    by_hand = 100 * (1 - np.sqrt(np.mean(comp**2)) / np.sqrt(np.mean(z**2)))
    assert whole["compensation_pct"] == pytest.approx(by_hand, rel=1e-12) and by_hand < 80
    assert settled["settle_s"] == 5.0 and settled["duration_s"] == whole["duration_s"] == 100.0
    assert np.isnan(settled["timing_error_ms"])  # no heave rate given: the timing is not defined
    psd = psd_table(exo, sig, "hand", Scenario(), settle_s=5.0)
    np.testing.assert_array_equal(psd["psd_compensated"], metrics.psd(comp[:, 50:], 0.1)[1][0])
    for bad, message in ((-1.0, "settle_s must be a finite number >= 0 s"), (float("nan"), "settle_s must be"),
                         (99.95, "leaves fewer than 2 samples of a 100 s history")):
        with pytest.raises(ValueError, match=message):
            metrics_table(exo, sig, "hand", Scenario(), WinchParams(), 10.0, settle_s=bad)


def test_resampled_record_keeps_the_samples_and_interpolates_between():
    z = np.array([[0.0, 1.0, 0.0]])
    zf, zdf = resample_record(z, np.array([[10.0, 0.0, -10.0]]), 0.1, 0.01)
    assert zf.shape == (1, 21) and zf[0, 10] == 1.0 and zf[0, 5] == pytest.approx(0.5)
    assert zdf[0, 15] == pytest.approx(-5.0)
    with pytest.raises(ValueError, match="must divide the record step"):
        resample_record(z, z, 0.1, 0.03)


def test_a_law_at_another_rate_than_the_signals_is_refused():
    seas, seeds, z, zdot = synthetic_heave(MODELS, [0], 10.0, 0.1, 0.1)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1)
    with pytest.raises(ValueError, match="runs at dt = 0.01 s but the signals are at 0.1 s"):
        run_law(pd_law(), exo)


def test_same_seed_same_numbers():
    law = pd_law()
    out = []
    for _ in range(2):
        seas, seeds, z, zdot = synthetic_heave(MODELS, [1], 100.0, 0.1, law.dt)
        exo = exogenous(seas, seeds, z, zdot, 0.1, law.dt, PAPER_NOISE["low"], PAPER_DISTURBANCE)
        out.append(metrics_table(exo, signals(exo, run_law(law, exo)), "pd", Scenario(), WinchParams(), 10.0))
    assert out[0].equals(out[1])
    assert torch.get_num_threads() >= 1


@pytest.mark.parametrize("level", ["low", "high"])
def test_snr_of_a_synthetic_sea_matches_the_spectra(level):
    # eq. (29) from the records vs from the spectra alone: RMS^2 = integral of |H|^2 S, and S0 (w2 - w1)
    model, noise = MODELS["moderate"], PAPER_NOISE[level]
    seas, seeds, z, zdot = synthetic_heave({"moderate": model}, [0, 1], 10000.0, 0.1, 0.1)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1, noise)
    spectral = 20 * np.log10(model.spectral_rms() / np.sqrt(noise.variance()))
    np.testing.assert_allclose(metrics.snr_db(exo.z, exo.noise[..., 0]), spectral, atol=0.5)
