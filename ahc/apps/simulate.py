"""ahc-simulate: synthesise the winch heave of each configured sea state and report statistics.

    ahc-simulate                                  # the paper's four sea states, 10000 s each
    ahc-simulate sea_state=custom sea_state.custom.hs=5 sea_state.custom.tp=10 realisations=4
    ahc-simulate heave=file heave.path=/data/mru.csv heave.dt=0.2
"""

from __future__ import annotations

import time
from pathlib import Path

import hydra
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from ahc.config import build_heave_model, build_sea_states, build_winch, to_dict
from ahc.config_keys import check_count
from ahc.evaluation.metrics import max_abs, rms
from ahc.ocean.recorded import load_heave_file
from ahc.runinfo import atomic_write_csv, write_run_record


def heave_statistics(z: torch.Tensor, zdot: torch.Tensor, max_rope_speed: float) -> dict[str, float]:
    """RMS and maxima of winch heave z [m] and rate zdot [m/s] (B, K) over all histories, and the
    percentage of time the rate exceeds the winch's maximum rope speed [m/s]."""
    z, zdot = z.reshape(-1), zdot.reshape(-1)
    return {
        "rms_m": rms(z),
        "max_abs_m": max_abs(z),
        "rate_rms_m_s": rms(zdot),
        "rate_max_abs_m_s": max_abs(zdot),
        "pct_time_rate_above_max_rope_speed": float(100 * (zdot.abs() > max_rope_speed).double().mean()),
    }


HEAVE_SOURCES = ("synthetic", "file")


def recorded_statistics(cfg: DictConfig) -> pd.DataFrame:
    """One row: statistics of the recorded history of the ``heave`` group."""
    h, report = load_heave_file(cfg.heave)
    if report.gaps:
        print(report)
    winch = build_winch(cfg.winch)
    return pd.DataFrame([{
        "sea_state": cfg.heave.name, "source": str(cfg.heave.path),
        "duration_s": (h.z.shape[1] - 1) * h.dt, **heave_statistics(h.z, h.zdot, winch.max_rope_speed),
    }])


def simulate(cfg: DictConfig) -> pd.DataFrame:
    """One row per sea state (or for the recorded history): statistics of the winch heave."""
    torch.set_num_threads(int(cfg.threads))
    if cfg.heave.source not in HEAVE_SOURCES:
        raise ValueError(f"heave.source must be one of {HEAVE_SOURCES}, got {cfg.heave.source!r}")
    if cfg.heave.source == "file":
        return recorded_statistics(cfg)
    check_count(cfg.realisations, "realisations")
    waves = to_dict(cfg.waves)
    duration, dt = float(waves["duration"]), float(waves["dt"])
    winch = build_winch(cfg.winch)
    rows = []
    for i, (name, sea) in enumerate(build_sea_states(cfg.sea_state).items()):
        model = build_heave_model(sea, cfg.ship, waves)
        gen = torch.Generator().manual_seed(int(cfg.seed) * 1000 + i)
        t0 = time.perf_counter()
        h = model.sample(int(cfg.realisations), duration, dt, gen, device=cfg.device, dtype=torch.float64)
        elapsed = time.perf_counter() - t0
        rows.append({
            "sea_state": name, "hs_m": sea.hs, "tp_s": sea.tp, "spectrum": sea.spectrum,
            "realisations": int(cfg.realisations), "duration_s": duration,
            "spectral_rms_m": model.spectral_rms(),
            **heave_statistics(h.z, h.zdot, winch.max_rope_speed),
            "synthesis_s": elapsed,
        })
    return pd.DataFrame(rows)


@hydra.main(version_base="1.3", config_path="pkg://ahc.conf", config_name="simulate")
def main(cfg: DictConfig) -> None:
    out = Path(HydraConfig.get().runtime.output_dir)
    write_run_record(out, cfg, int(cfg.seed))
    table = simulate(cfg)
    atomic_write_csv(out / "heave_stats.csv", table)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(table.round(4).to_string(index=False))
    print(f"results: {out / 'heave_stats.csv'}")


if __name__ == "__main__":
    main()
