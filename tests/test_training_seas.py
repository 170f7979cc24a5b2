"""The randomised training seas (train_seas): the draws' distribution, the batched synthesis, bad input."""

import dataclasses

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from ahc.agents.pool import training_pool
from ahc.agents.training import TrainConfig
from ahc.config import build_heave_model
from ahc.ocean.sea_distribution import TrainingSeas, build_training_seas
from ahc.ocean.ship_motion import sample_mixed
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.prediction.preview import PreviewConfig

from conftest import REPO

N = 20000


def _seas(**node):
    return build_training_seas({"kind": "random", **node}, PAPER_SEA_STATES, 135.0)


def test_the_draws_have_the_configured_moments():
    """Uniform ranges: mean (lo + hi) / 2, variance (hi - lo)^2 / 12; entries chosen by their weights.
    Tolerances are 4 standard errors of N draws."""
    seas = _seas(seas=["slight", {"hs": [2.0, 8.0], "tp": [7.0, 13.0]}], weights=[1, 3], heading_deg=[90, 180],
                 slew_deg=[0, 60])
    draws = seas.draw(N, PAPER_SEA_STATES, seed=7)
    ranged = [d for d in draws if d.entry != "slight"]
    share = len(ranged) / N
    assert abs(share - 0.75) < 4 * np.sqrt(0.75 * 0.25 / N)
    assert {(d.sea.hs, d.sea.tp) for d in draws if d.entry == "slight"} == {(1.5, 6.0)}

    def check(values, lo, hi):
        values = np.asarray(values)
        se_mean, var = (hi - lo) / np.sqrt(12 * len(values)), (hi - lo) ** 2 / 12
        assert abs(values.mean() - (lo + hi) / 2) < 4 * se_mean
        # the sample variance of a uniform draw has variance 0.8 var^2 / n
        assert abs(values.var() - var) < 4 * var * np.sqrt(0.8 / len(values))
        assert lo <= values.min() and values.max() <= hi

    check([d.sea.hs for d in ranged], 2.0, 8.0)
    check([d.sea.tp for d in ranged], 7.0, 13.0)
    check([d.heading_deg for d in draws], 90.0, 180.0)
    check([d.slew_deg for d in draws], 0.0, 60.0)
    assert seas.draw(N, PAPER_SEA_STATES, seed=7) == draws  # the same seed, the same draws
    assert seas.draw(5, PAPER_SEA_STATES, seed=8) != draws[:5]


def test_stratified_sampling_holds_every_entry_in_every_prefix():
    """sampling: stratified: in every prefix of m draws entry j appears m p_j times within one (equal weights:
    each block of the 5 entries is a permutation of them), where independent draws of 16 from 5 entries leave
    one out with probability 5 (4/5)^16 ~ 14 %; the ranges and headings keep their moments."""
    entries = ["slight", "moderate", "rough", "very_rough", {"hs": [2.0, 8.0], "tp": [7.0, 13.0]}]
    for weights, n in ((None, 5000), ([1, 1, 2, 0, 4], 4000)):
        seas = _seas(seas=entries, weights=weights, heading_deg=[90, 180], sampling="stratified")
        draws = seas.draw(n, PAPER_SEA_STATES, seed=3)
        labels = ["slight", "moderate", "rough", "very_rough", "hs 2-8 m, tp 7-13 s"]
        p = np.full(5, 0.2) if weights is None else np.asarray(weights) / sum(weights)
        counts = np.cumsum([[d.entry == label for label in labels] for d in draws], axis=0)
        assert np.abs(counts - np.arange(1, n + 1)[:, None] * p).max() < 1
        if weights is None:
            for block in range(0, 50, 5):
                assert sorted(d.entry for d in draws[block:block + 5]) == sorted(labels)
        headings = np.array([d.heading_deg for d in draws])
        assert abs(headings.mean() - 135.0) < 4 * 90 / np.sqrt(12 * n)
        assert seas.draw(n, PAPER_SEA_STATES, seed=3) == draws
    # what random sampling risks: 16 independent draws leave an entry out with probability (inclusion-exclusion)
    # 5 0.8^16 - 10 0.6^16 + 10 0.4^16 - 5 0.2^16 = 0.138; the stratified draws never do
    at_random, stratified = (_seas(seas=entries, sampling=kind) for kind in ("random", "stratified"))
    missed = np.mean([len({d.entry for d in at_random.draw(16, PAPER_SEA_STATES, seed)}) < 5 for seed in range(2000)])
    exact = 5 * 0.8 ** 16 - 10 * 0.6 ** 16 + 10 * 0.4 ** 16 - 5 * 0.2 ** 16
    assert abs(missed - exact) < 4 * np.sqrt(exact * (1 - exact) / 2000)
    assert all(len({d.entry for d in stratified.draw(16, PAPER_SEA_STATES, seed)}) == 5 for seed in range(200))


def test_the_shipped_group_entries_build():
    fixed = build_training_seas(OmegaConf.load(REPO / "conf" / "train_seas" / "fixed.yaml"), PAPER_SEA_STATES, 135.0)
    assert fixed == TrainingSeas(heading_deg=(135.0, 135.0))
    every = build_training_seas(OmegaConf.load(REPO / "conf" / "train_seas" / "all_seas.yaml"), PAPER_SEA_STATES, 135.0)
    assert every.kind == "random" and every.heading_deg == (90.0, 180.0) and len(every.seas) == 5


@pytest.mark.parametrize("node, message", [
    ({"seas": [{"hs": [8.0, 2.0], "tp": 9.0}]},
     r"train_seas.seas\[0\].hs must be a number or \[lo, hi\] with lo <= hi"),
    ({"seas": [{"hs": -1.0, "tp": 9.0}]}, r"train_seas.seas\[0\].hs must be .* both > 0, got -1.0"),
    ({"seas": ["moderate", {"hs": 4.0, "tp": [0.0, 9.0]}]}, r"train_seas.seas\[1\].tp must be .* both > 0"),
    ({"seas": ["stormy"]}, r"train_seas.seas\[0\] = 'stormy' is not a sea_state entry; known: \['moderate', "),
    ({"seas": [{"hs": 4.0}]}, r"train_seas.seas\[0\].tp is missing"),
    ({"seas": [{"hs": 4.0, "tp": 9.0, "period": 3}]}, r"unknown key\(s\) \['period'\] in 'train_seas.seas\[0\]'"),
    ({"seas": []}, "train_seas.seas must be a non-empty list"),
    ({"seas": ["slight"], "heading_deg": [180, 90]}, r"train_seas.heading_deg must be a number or \[lo, hi\]"),
    ({"seas": ["slight"], "weights": [1, 2]}, r"train_seas.weights must be null or 1 numbers >= 0"),
    ({"seas": ["slight"], "hs": 3}, r"unknown key\(s\) \['hs'\] in 'train_seas'"),
    ({"seas": ["slight"], "sampling": "sobol"},
     r"train_seas.sampling must be one of \('random', 'stratified'\), got 'sobol'"),
])
def test_bad_training_seas_are_named(node, message):
    with pytest.raises(ValueError, match=message):
        _seas(**node)
    with pytest.raises(ValueError, match=r"train_seas.kind must be one of \('fixed', 'random'\), got 'mixed'"):
        build_training_seas({"kind": "mixed"}, PAPER_SEA_STATES, 135.0)


def test_mixed_synthesis_gives_each_history_its_own_models_sea():
    """Row b of one batched synthesis equals row b of its own model's synthesis from the same generator."""
    moderate = build_heave_model(PAPER_SEA_STATES["moderate"], {}, {})
    beam_rough = dataclasses.replace(moderate, sea_state=PAPER_SEA_STATES["rough"], heading_deg=90.0)
    mixed = sample_mixed([moderate, beam_rough], 300.0, 0.1, torch.Generator().manual_seed(3))
    for b, model in enumerate((moderate, beam_rough)):
        own = model.sample(2, 300.0, 0.1, torch.Generator().manual_seed(3))
        torch.testing.assert_close(mixed.z[b], own.z[b], rtol=0, atol=1e-6)
        torch.testing.assert_close(mixed.zdot[b], own.zdot[b], rtol=0, atol=1e-6)
    with pytest.raises(ValueError, match="model 1 has jitter = False, model 0 True"):
        sample_mixed([moderate, dataclasses.replace(moderate, jitter=False)], 10.0, 0.1, torch.Generator())


def test_the_pool_table_describes_each_history():
    """pool.csv's rows: the draw, and where the heave rate passes the rope-speed limit (a hand count)."""
    model = build_heave_model(PAPER_SEA_STATES["moderate"], {}, {})
    seas = _seas(seas=["slight", "very_rough"], heading_deg=[90.0, 90.0])
    cfg = TrainConfig(pool_records=6, pool_duration=200.0)
    pool, table = training_pool(seas, PAPER_SEA_STATES, model, cfg, 0.1, 0, PreviewConfig(), 1.125)
    zdot = pool._zz[..., 1].double().numpy()
    np.testing.assert_allclose(table["rate_over_limit_pct"], 100 * (np.abs(zdot) > 1.125).mean(axis=1))
    np.testing.assert_allclose(table["z_rms_m"], np.sqrt((pool._zz[..., 0].double().numpy() ** 2).mean(axis=1)))
    assert set(table["entry"]) <= {"slight", "very_rough"} and (table["heading_deg"] == 90.0).all()
    rough = table["entry"] == "very_rough"
    assert table.loc[rough, "z_rms_m"].min() > 5 * table.loc[~rough, "z_rms_m"].max()  # the beam very rough sea
    assert table.attrs["synthesis_s"] > 0
