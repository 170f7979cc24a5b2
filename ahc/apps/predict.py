"""ahc-predict: the normalised RMS error of the causal heave predictor vs horizon -> prediction_error.csv.

    ahc-predict                                   # the paper's four seas, 10000 s, no noise
    ahc-predict noise=low 'seeds=[0,1,2]'
    ahc-predict sea_state=moderate predictor.order=256 'horizons_s=[1,5]'
"""

from __future__ import annotations

import math
import time
from numbers import Real
from pathlib import Path

import hydra
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from ahc.config import build, build_heave_model, build_noise, build_sea_states, build_seeds, to_dict
from ahc.evaluation.harness import exogenous, synthetic_heave
from ahc.prediction import ARConfig, ARPredictor, prediction_error
from ahc.runinfo import atomic_write_csv, write_run_record


def horizon_steps(horizons_s, dt: float) -> dict[int, float]:
    """{steps: seconds} of the configured horizons [s], each a positive multiple of dt [s]."""
    values = [horizons_s] if isinstance(horizons_s, Real) else list(horizons_s)

    def multiple(h) -> bool:
        return (isinstance(h, Real) and not isinstance(h, bool) and math.isfinite(h) and h > 0
                and math.isclose(round(h / dt) * dt, h, rel_tol=1e-9))

    if not values or not all(multiple(h) for h in values):
        raise ValueError(f"horizons_s must be a non-empty list of positive multiples of waves.dt = {dt} s, "
                         f"got {values!r}")
    return {round(h / dt): float(h) for h in values}


def predict(cfg: DictConfig, noise_name: str | None = None) -> tuple[pd.DataFrame, float]:
    """(table, seconds spent predicting): one row per sea state, seed and horizon (sea_state, seed,
    noise, horizon_s, nrmse), the predictor fed the measured heave and scored on the true one."""
    torch.set_num_threads(int(cfg.threads))
    ar = build(ARConfig, cfg.predictor, "predictor")
    waves = to_dict(cfg.waves)
    dt = float(waves["dt"])
    steps = horizon_steps(cfg.horizons_s, dt)
    seeds = build_seeds(cfg.seeds, "seeds")
    models = {name: build_heave_model(sea, cfg.ship, waves) for name, sea in build_sea_states(cfg.sea_state).items()}
    seas, runs, z, zdot = synthetic_heave(models, seeds, float(waves["duration"]), dt, dt)
    noise = build_noise(cfg.noise, dt)
    exo = exogenous(seas, runs, z, zdot, dt, dt, None if noise is None else noise.spectrum)
    measured = exo.measured_z
    predictor = ARPredictor(ar, max(steps), dt)
    t0 = time.perf_counter()
    tables = []
    for b, (sea, seed) in enumerate(zip(seas, runs)):  # one row at a time: (1, K, H) in memory
        err = prediction_error(predictor.predict(measured[b : b + 1]), z[b : b + 1], dt, float(cfg.warmup))
        err = err[err["horizon_steps"].isin(steps)]
        tables.append(pd.DataFrame({
            "sea_state": sea, "seed": seed, "noise": noise_name or str(cfg.noise.kind),
            "horizon_s": err["horizon_steps"].map(steps).to_numpy(), "nrmse": err["nrmse"].to_numpy(),
        }))
    return pd.concat(tables, ignore_index=True), time.perf_counter() - t0


@hydra.main(version_base="1.3", config_path="pkg://ahc.conf", config_name="predict")
def main(cfg: DictConfig) -> None:
    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    write_run_record(out, cfg, build_seeds(cfg.seeds, "seeds")[0])
    table, elapsed = predict(cfg, hc.runtime.choices.get("noise"))
    atomic_write_csv(out / "prediction_error.csv", table)
    pivot = table.pivot_table(index="horizon_s", columns="sea_state", values="nrmse", sort=False)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(f"nrmse (mean over seeds {list(cfg.seeds)}, noise {table['noise'].iloc[0]}):")
        print(pivot.round(4).to_string())
    print(f"predicted in {elapsed:.2f} s; results: {out / 'prediction_error.csv'}")


if __name__ == "__main__":
    main()
