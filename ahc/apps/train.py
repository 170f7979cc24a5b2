"""ahc-train: train DDPG (or TD3) on one sea state, select on held-out histories, report on fresh ones.

    ahc-train                                        # the paper's DDPG on the moderate sea
    ahc-train agent=td3 train.total_frames=100000 seed=1
    ahc-train agent=ddpg_paper_code                  # the paper's code's tau and critic
    ahc-train resume=runs/train/<date>/checkpoints   # continue a killed run
    ahc-train logger=tensorboard                     # or mlflow | wandb | none (default csv; docs/tracking.md)
    ahc-evaluate controller=policy controller.path=runs/train/<date>/policy
"""

from __future__ import annotations

import math
from pathlib import Path

import hydra
import numpy as np
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig, OmegaConf
from torchrl.checkpoint import resolve_checkpoint_path, resume_config

from ahc.agents import AgentConfig, load_policy, make_agent
from ahc.agents.training import TrainConfig, Trainer
from ahc.config import (
    build, build_disturbance, build_env_config, build_heave_model, build_noise, build_oracle, build_preview,
    build_sea_states, build_seeds, build_winch, to_dict,
)
from ahc.envs import RecordedHeave
from ahc.evaluation.harness import (
    Scenario, exogenous, metrics_table, run_actor, scored, signals, synthetic_heave, with_oracle,
)
from ahc.evaluation.traces import write_learning_curve
from ahc.ocean.ship_motion import WinchHeaveModel
from ahc.prediction.preview import PreviewConfig
from ahc.runinfo import atomic_write_csv, write_run_record
from ahc.tracking import build_logger_config, close_logger, final_scalars, log_hparams, log_scalars, run_name


def build_agent_config(node) -> AgentConfig:
    return build(AgentConfig, node, "agent")


def training_pool(
    model: WinchHeaveModel, cfg: TrainConfig, dt: float, seed: int, preview: PreviewConfig,
) -> RecordedHeave:
    """cfg.pool_records histories of cfg.pool_duration s at dt [s] from the training sea's model, each
    times its amplitude gain (log-uniform in cfg.pool_scale), with their perfect preview channels."""
    records = model.sample(cfg.pool_records, cfg.pool_duration, dt, torch.Generator().manual_seed(seed))
    lo, hi = cfg.pool_scale
    gain = torch.empty(cfg.pool_records, 1, dtype=records.z.dtype).uniform_(
        math.log(lo), math.log(hi), generator=torch.Generator().manual_seed(seed + 1)).exp()
    z, zdot = records.z * gain, records.zdot * gain
    ahead = None  # the pool's preview, from its noise-free records
    if preview.steps:
        z64 = z.double().numpy()
        ahead = torch.as_tensor(preview.channels(z64, z64, dt), dtype=z.dtype)
    return RecordedHeave(z, zdot, dt, random_window=True, preview=ahead)


def train(cfg: DictConfig, out: Path, resume_path: Path | None = None, choices: dict | None = None) -> dict:
    """Train, select and evaluate; returns {state, metrics}. choices: Hydra's group choices (noise,
    disturbance) for the metrics table. The ``logger`` group's tracker gets the training scalars, the
    config (logger.log_hparams) and the final metrics (logger.log_final)."""
    tracking = build_logger_config(cfg.get("logger"))  # absent (a run saved before the group): csv
    torch.set_num_threads(int(cfg.threads))
    torch.manual_seed(int(cfg.seed))
    np.random.seed(int(cfg.seed))
    winch, env_cfg = build_winch(cfg.winch), build_env_config(cfg.env)
    agent_cfg, train_cfg = build_agent_config(cfg.agent), build(TrainConfig, cfg.train, "train")
    waves = to_dict(cfg.waves)
    seas = build_sea_states(cfg.sea_state)
    train_sea = train_cfg.sea_state
    if train_sea not in seas:
        raise ValueError(f"train.sea_state = {train_sea!r} must be one of the sea_state entries {list(seas)}")
    models = {name: build_heave_model(sea, cfg.ship, waves) for name, sea in seas.items()}
    noise, dist = build_noise(cfg.noise, env_cfg.dt), build_disturbance(cfg.disturbance, env_cfg.dt)
    spectra = (None if noise is None else noise.spectrum, None if dist is None else dist.spectrum)

    def held_out(node, key):
        seeds = build_seeds(node.seeds, f"{key}.seeds")
        return exogenous(*synthetic_heave(models, seeds, float(node.duration), env_cfg.dt, env_cfg.dt), env_cfg.dt,
                         env_cfg.dt, *spectra)

    preview = build_preview(cfg.get("preview"))
    settle_s = cfg.get("settle_s", 0.0)  # a run recorded before the key scored whole histories
    for key in ("validation", "final"):  # refuse a settle time as long as a held-out history before training
        scored(settle_s, env_cfg.dt, int(float(cfg[key].duration) / env_cfg.dt) + 1)
    pool = training_pool(models[train_sea], train_cfg, env_cfg.dt, int(cfg.seed), preview)
    agent = make_agent(agent_cfg, env_cfg.u_max, train_cfg.envs, n_obs=4 + preview.steps)
    meta = {"dt": env_cfg.dt, "n_substeps": env_cfg.n_substeps, "u_max": env_cfg.u_max, "agent": agent_cfg.kind,
            "trained_on": train_sea, "pool_scale": list(train_cfg.pool_scale), "seed": int(cfg.seed),
            "heave_rate": env_cfg.heave_rate,
            "preview": preview.to_dict()}
    trainer = Trainer(
        agent, train_cfg, env_cfg, winch, pool, held_out(cfg.validation, "validation"), out, int(cfg.seed),
        noise=noise, disturbance=dist, resume_path=resume_path,
        run_config=OmegaConf.to_container(cfg, resolve=False), preview=preview, settle_s=settle_s,
        tracking=tracking, run_name=run_name(out),
    )
    failed = True
    try:
        if tracking.log_hparams:
            log_hparams(trainer.logger, cfg)
        state = trainer.run(meta, progress=bool(cfg.progress))
        write_learning_curve(out / "learning_curve.rrd", pd.read_csv(out / "learning_curve.csv"))
        policy, _ = load_policy(out / "policy")
        exo = held_out(cfg.final, "final")
        rollout = run_actor(policy, exo, winch, env_cfg.n_substeps, env_cfg.u_max, preview=preview)
        table = metrics_table(exo, signals(exo, rollout), agent_cfg.kind, Scenario(), winch, env_cfg.u_max, settle_s)
        table = with_oracle(table, exo, build_oracle(cfg.get("oracle"), env_cfg.dt, env_cfg.u_max, settle_s), winch)
        choices = choices or {}
        table.insert(4, "noise", choices.get("noise", str(cfg.noise.kind)))
        table.insert(5, "disturbance", choices.get("disturbance", str(cfg.disturbance.kind)))
        table.insert(6, "frames", state.best_frames)
        atomic_write_csv(out / "metrics.csv", table)
        if tracking.log_final:
            log_scalars(trainer.logger, final_scalars(table), step=state.frames)
        failed = False
    finally:
        close_logger(trainer.logger, failed)
    return {"state": state, "metrics": table}


@hydra.main(version_base="1.3", config_path="pkg://ahc.conf", config_name="train")
def main(cfg: DictConfig) -> None:
    out = Path(HydraConfig.get().runtime.output_dir)
    resume_path = None
    if cfg.resume:
        resume_path = resolve_checkpoint_path(to_absolute_path(str(cfg.resume)))
        cfg = resume_config(cfg, resume_path)
        out = resume_path.parent.parent  # the resumed run's directory: checkpoints/<checkpoint>
    write_run_record(out, cfg, int(cfg.seed))
    result = train(cfg, out, resume_path, dict(HydraConfig.get().runtime.choices))
    state = result["state"]
    print(f"frames {state.frames}, updates {state.updates}, episodes {state.episodes}; best validation "
          f"{cfg.train.select_on} {state.best:.2f} % at {state.best_frames} frames")
    with pd.option_context("display.width", 200):
        columns = ["sea_state", "seed", "compensation_pct", "u_saturated_pct"]
        print(result["metrics"][columns].round(3).to_string(index=False))
    print(f"policy: {out / 'policy'}; results: {out / 'metrics.csv'}")


if __name__ == "__main__":
    main()
