"""ahc-fold: a preview policy with a fixed heave predictor folded into its first layer -> a history-only policy.

    ahc-fold                                   # td3_preview behind one predictor from its last 64 frames
    ahc-fold history=32 fit.records=320
    ahc-fold policy=runs/train/<run>/policy 'train_seas.heading_deg=[90,180]'

The predictor (`ahc.prediction.fixed`) is fitted on fresh synthetic histories drawn as ``ahc-train`` draws its
pool (the ``train_seas`` group, ``fit.seed``), never the evaluation's; its error is reported on those and on
``check.records`` others (``check.seed``). The folded policy (`ahc.agents.fold`) goes to <run>/policy, a starting
point for ``ahc-train agent.init_policy=<run>/policy polish=gradient`` (docs/training.md).
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import hydra
import numpy as np
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig

from ahc.agents.export import BUILTIN, export_policy, load_policy
from ahc.agents.fold import fold_preview
from ahc.agents.pool import training_pool
from ahc.agents.training import TrainConfig
from ahc.config import build_heave_model, build_sea_states, build_winch, to_dict
from ahc.config_keys import check_count, is_number
from ahc.ocean.sea_distribution import build_training_seas
from ahc.prediction.fixed import fit_fixed_predictor, fixed_prediction_error
from ahc.prediction.preview import PreviewConfig
from ahc.runinfo import atomic_write_csv, write_run_record


def _history_source(cfg: DictConfig, fit: dict):
    """``draw(records, seed, key)`` -> (records, K) synthetic heave [m] and its rate [m/s] at waves.dt, drawn as
    ahc-train's pool (the ``train_seas`` group), and their table; the seas and ship built once."""
    duration = fit.get("duration")
    if not (is_number(duration) and math.isfinite(duration) and duration > 0):
        raise ValueError(f"fit.duration must be a finite number > 0 s, got {duration!r}")
    seas = build_sea_states(cfg.sea_state)
    if fit.get("sea_state") not in seas:
        raise ValueError(f"fit.sea_state must be one of {sorted(seas)}, got {fit.get('sea_state')!r}")
    template = build_heave_model(seas[fit["sea_state"]], cfg.ship, cfg.waves)
    train_seas = build_training_seas(cfg.get("train_seas"), seas, template.heading_deg)
    rope_limit = build_winch(cfg.winch).max_rope_speed

    def draw(records: int, seed: int, key: str) -> tuple[np.ndarray, np.ndarray, pd.DataFrame]:
        pool_cfg = TrainConfig(sea_state=fit["sea_state"], pool_records=records, pool_duration=float(duration))
        pool, table = training_pool(train_seas, seas, template, pool_cfg, float(cfg.waves.dt), seed, PreviewConfig(),
                                    rope_limit)
        return pool.record_z.double().numpy(), pool.record_zdot.double().numpy(), table.assign(set=key)

    return draw


def fold(cfg: DictConfig) -> tuple[torch.nn.Module, dict, pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """(folded policy, its policy.json, predictor coefficients, errors, the histories' draws)."""
    torch.set_num_threads(int(cfg.threads))
    path = str(cfg.policy)
    policy, meta = load_policy(path if path.startswith(BUILTIN) else to_absolute_path(path))
    lags = check_count(cfg.get("history"), "history")
    dt = float(cfg.waves.dt)
    if not math.isclose(dt, float(meta["dt"]), rel_tol=1e-9):
        raise ValueError(f"waves.dt = {dt} s but the policy {path!r} runs at dt = {meta['dt']} s")
    entry = meta.get("preview") or {}
    steps, stride = int(entry.get("steps", 0)), int(entry.get("stride", 1))
    if not steps:
        raise ValueError(f"policy = {path!r} observes no heave preview: there is nothing to fold")
    horizons = stride * np.arange(1, steps + 1)
    fit = to_dict(cfg.fit)
    ridge = fit.get("ridge")
    if not (is_number(ridge) and math.isfinite(ridge) and 0 < ridge <= 1):
        raise ValueError(f"fit.ridge must be a number in (0, 1], got {ridge!r}")
    flags = {key: fit.get(key) for key in ("hold", "rate")}
    for key, value in flags.items():
        if not isinstance(value, bool):
            raise ValueError(f"fit.{key} must be true or false, got {value!r}")
    seeds = check_count(cfg.fit.get("seed"), "fit.seed", 0), check_count(cfg.check.get("seed"), "check.seed", 0)
    if seeds[0] == seeds[1]:
        raise ValueError(f"check.seed must differ from fit.seed ({seeds[0]}): the check histories would be the fit's")
    draw = _history_source(cfg, fit)
    fit_z, fit_v, fit_rows = draw(check_count(cfg.fit.get("records"), "fit.records"), seeds[0], "fit")
    check_z, check_v, check_rows = draw(check_count(cfg.check.get("records"), "check.records"), seeds[1], "check")
    rate = flags["rate"]
    coefficients = fit_fixed_predictor(fit_z, lags, horizons, ridge, hold=flags["hold"], rate=fit_v if rate else None)
    folded, entries = fold_preview(policy, meta, coefficients, rate=rate, name="policy")
    entries["fold"].update(policy=path, fit={**fit, "train_seas": to_dict(cfg.get("train_seas"))})
    errors = pd.concat([pd.DataFrame({"set": key, "horizon_s": horizons * dt, "nrmse": fixed_prediction_error(
        z, coefficients, horizons, start=lags, rate=v if rate else None)})
        for key, z, v in (("fit", fit_z, fit_v), ("check", check_z, check_v))], ignore_index=True)
    lag_s = np.tile((np.arange(lags) - lags + 1) * dt, 1 + rate)
    inputs = np.repeat(entries["fold"]["inputs"], lags)
    table = pd.DataFrame(coefficients, columns=[f"{h:g}" for h in horizons * dt]).assign(input=inputs, lag_s=lag_s)
    table = table.melt(id_vars=["input", "lag_s"], var_name="horizon_s", value_name="coefficient")
    table["horizon_s"] = table["horizon_s"].astype(float)
    return folded, entries, table, errors, pd.concat([fit_rows, check_rows], ignore_index=True)


@hydra.main(version_base="1.3", config_path="pkg://ahc.conf", config_name="fold")
def main(cfg: DictConfig) -> None:
    out = Path(HydraConfig.get().runtime.output_dir)
    write_run_record(out, cfg, int(cfg.fit.seed))
    start = time.perf_counter()
    folded, entries, coefficients, errors, draws = fold(cfg)
    atomic_write_csv(out / "predictor.csv", coefficients)
    atomic_write_csv(out / "prediction_error.csv", errors)
    atomic_write_csv(out / "histories.csv", draws)
    export_policy(folded, out / "policy", entries)
    pivot = errors.pivot_table(index="horizon_s", columns="set", values="nrmse", sort=False)
    print(f"the fixed predictor's normalised RMS error ({entries['fold']['lags']} lags):")
    print(pivot.round(4).to_string())
    print(f"folded in {time.perf_counter() - start:.1f} s; policy: {out / 'policy'}")


if __name__ == "__main__":
    main()
