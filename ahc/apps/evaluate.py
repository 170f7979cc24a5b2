"""ahc-evaluate: one controller in one case over sea states x seeds -> metrics.csv, psd.csv, traces.rrd.

    ahc-evaluate                                            # PD, compensation, the paper's four seas
    ahc-evaluate controller=feedforward scenario=noise_high seeds=[0,1,2]
    ahc-evaluate scenario=offset_tracking sea_state=moderate waves.duration=1000
    ahc-evaluate heave=file heave.path=/data/mru.csv heave.dt=0.1
    rerun runs/evaluate/<date>/traces.rrd                   # open the traces in the viewer
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import hydra
import numpy as np
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig

from ahc.config import (
    build_controller, build_disturbance, build_heave_model, build_mpc, build_noise, build_oracle, build_preview,
    build_scenario, build_sea_states, build_seeds, build_traces, build_winch, refuse_unknown, to_dict,
)
from ahc.agents.export import BUILTIN, load_policy
from ahc.envs.observation import ObservationLayout
from ahc.evaluation.harness import (
    Exogenous, Rollout, check_stride, exogenous, metrics_table, psd_table, resample_record, run_actor, run_law,
    run_mpc, scored, signals, synthetic_heave, trace_dict, with_oracle,
)
from ahc.winch import WinchParams
from ahc.evaluation.traces import write_traces
from ahc.ocean.recorded import load_heave_file
from ahc.runinfo import atomic_write_csv, completed_run, write_run_record
from ahc.tracking import build_logger_config, log_once, require, table_scalars

HEAVE_SOURCES = ("synthetic", "file")


@dataclass(frozen=True)
class Runner:
    """A controller ready to run: its name, control step dt [s], bound u_max and closed loop."""

    name: str
    dt: float
    u_max: float
    run: Callable[[Exogenous], Rollout]


def build_runner(node, winch: WinchParams, n_substeps: int) -> Runner:
    """A classical law (`build_controller`), the MPC (``kind: mpc``) or, with ``kind: policy``, a trained
    policy from ``controller.path`` (a training run's ``policy`` folder), run at the step it was trained at."""
    values = to_dict(node)
    if values.get("kind") == "mpc":
        mpc = build_mpc(values, winch)
        return Runner(mpc.name, mpc.dt, mpc.u_max, lambda exo: run_mpc(mpc, exo, winch, n_substeps))
    if values.get("kind") != "policy":
        law = build_controller(values, winch)
        return Runner(law.name, law.dt, law.u_max, lambda exo: run_law(law, exo, winch, n_substeps))
    refuse_unknown(values, ("kind", "path", "name"), "controller")
    path = str(values.get("path"))
    policy, meta = load_policy(path if path.startswith(BUILTIN) else to_absolute_path(path))
    steps, u_max = int(meta["n_substeps"]), float(meta["u_max"])
    preview, layout = build_preview(meta.get("preview")), ObservationLayout.from_meta(meta)
    # controller.name, else a shipped policy by its name (ddpg, ddpg_noise, ...), a trained one by its agent
    name = values.get("name") or (path[len(BUILTIN):] if path.startswith(BUILTIN) else str(meta.get("agent", "policy")))
    return Runner(name, float(meta["dt"]), u_max,
                  lambda exo: run_actor(policy, exo, winch, steps, u_max, preview=preview, drive=layout.drive,
                                        history=layout.history))


def evaluate(cfg: DictConfig, choices: dict[str, str] | None = None) -> dict:
    """Run the configured evaluation; returns {metrics, psd, traces, time_s, elapsed_s}."""
    torch.set_num_threads(int(cfg.threads))
    winch = build_winch(cfg.winch)
    controller = build_runner(cfg.controller, winch, int(cfg.n_substeps))
    scenario = build_scenario(cfg.scenario)
    dt = controller.dt
    noise, dist = build_noise(cfg.noise, dt), build_disturbance(cfg.disturbance, dt)
    if cfg.heave.source not in HEAVE_SOURCES:
        raise ValueError(f"heave.source must be one of {HEAVE_SOURCES}, got {cfg.heave.source!r}")
    seeds = build_seeds(cfg.seeds, "seeds")
    t0 = time.perf_counter()
    if cfg.heave.source == "file":
        h, report = load_heave_file(cfg.heave)
        if report.gaps:
            print(report)
        record_dt = h.dt
        z, zdot = resample_record(h.z.double().numpy(), h.zdot.double().numpy(), record_dt, dt)
        seas, runs, headings = (str(cfg.heave.name),) * len(seeds), tuple(seeds), None
        z, zdot = z.repeat(len(seeds), 0), zdot.repeat(len(seeds), 0)
    else:
        waves = to_dict(cfg.waves)
        record_dt = float(waves["dt"])
        seas_cfg = build_sea_states(cfg.sea_state)
        models = {name: build_heave_model(sea, cfg.ship, waves) for name, sea in seas_cfg.items()}
        seas, runs, z, zdot = synthetic_heave(models, seeds, float(waves["duration"]), record_dt, dt)
        headings = [next(iter(models.values())).heading_deg] * len(seas)
    settle_s = cfg.settle_s
    n_record = (z.shape[1] - 1) // check_stride(record_dt, dt) + 1
    scored(settle_s, record_dt, n_record)  # before the runs
    time_s = np.arange(n_record) * record_dt
    kept = build_traces(cfg.traces).indices(time_s)  # a window outside the history is refused before the runs
    exo = exogenous(
        seas, runs, z, zdot, record_dt, dt,
        None if noise is None else noise.spectrum, None if dist is None else dist.spectrum, scenario.reference,
        headings,
    )
    sig = signals(exo, controller.run(exo))
    table = metrics_table(exo, sig, controller.name, scenario, winch, controller.u_max, settle_s)
    table = with_oracle(table, exo, build_oracle(cfg.oracle, record_dt, controller.u_max, settle_s), winch)
    choices = choices or {}
    table.insert(4, "noise", choices.get("noise", str(cfg.noise.kind)))
    table.insert(5, "disturbance", choices.get("disturbance", str(cfg.disturbance.kind)))
    return {
        "metrics": table, "psd": psd_table(exo, sig, controller.name, scenario, settle_s),
        "traces": {label: {k: v[kept] for k, v in run.items()} for label, run in trace_dict(exo, sig).items()},
        "time_s": time_s[kept],
        "elapsed_s": time.perf_counter() - t0,
    }


@hydra.main(version_base="1.3", config_path="pkg://ahc.conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    if cfg.skip_existing and completed_run(out, cfg, "metrics.csv"):
        print(f"skipped: {out / 'metrics.csv'} exists from the same config")
        return
    traces, tracking = build_traces(cfg.traces), build_logger_config(cfg.get("logger"), default="none")
    require(tracking.kind)  # a missing tracker package is named before the evaluation, not after it
    write_run_record(out, cfg, build_seeds(cfg.seeds, "seeds")[0])
    result = evaluate(cfg, dict(hc.runtime.choices))
    # Traces and PSDs first, metrics.csv last: a run with metrics.csv is complete.
    if traces.enabled:
        write_traces(out / "traces.rrd", result["time_s"], result["traces"], recording_name=out.name)
    atomic_write_csv(out / "psd.csv", result["psd"])
    atomic_write_csv(out / "metrics.csv", result["metrics"])
    # logger=mlflow | tensorboard | ...: one scalar per (sea_state, seed, metric), docs/tracking.md
    log_once(tracking, out, table_scalars(result["metrics"]), "ahc-evaluate", hparams=cfg)
    columns = ["sea_state", "seed", "controller", "scenario", "compensation_pct", "compensated_rms_m",
               "u_saturated_pct", "swash_saturated_pct"]
    columns += [c for c in ("tracking_rms_m", "snr_db", "oracle_pct", "fraction_of_oracle") if c in result["metrics"]]
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(result["metrics"][columns].round(3).to_string(index=False))
    print(f"simulated in {result['elapsed_s']:.2f} s; results: {out / 'metrics.csv'}")
    if traces.enabled:
        print(f"traces: rerun {out / 'traces.rrd'}")


if __name__ == "__main__":
    main()
