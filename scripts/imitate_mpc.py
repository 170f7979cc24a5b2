"""Distil the perfect-preview MPC into the preview actor's network by behaviour cloning.

A probe for docs/optimal.md ("A longer discount, a larger budget, and imitating the MPC"): can the
network of ``ahc-train agent=td3_error preview=perfect`` represent the near-optimal preview law, and
does a training set from one sea teach it for the others? Run from the repository root::

    .venv/bin/python scripts/imitate_mpc.py --sea moderate [--gain 1 3.5] [--records 16]
        [--duration 1000] [--epochs 40] [--seed 0] [--out runs/imitate/moderate]

The MPC (`controller=mpc`: H = 50 steps, perfect preview) runs closed loop from rest on ``--records``
histories of ``--duration`` s of ``--sea``, each times an amplitude gain log-uniform in ``--gain``
(as ``train.pool_scale``). The actor (error features, ``--obs-scale``, ReLU 256 x 256 with biases,
u_max tanh, its output layer at +-3e-3) is fitted to the MPC's commands at the states the MPC
visited (mean-squared error in u_p, Adam, cosine learning rate, batches of 512), then run closed loop
on ahc-train's final histories (seeds 2000 and 2001, 10000 s, the paper's four seas, scored from
5 s on) beside the bound. Writes ``config.yaml``/``run.json``, ``fit.csv`` (loss per epoch),
``metrics.csv`` and ``policy/`` (``ahc-evaluate controller=policy controller.path=<out>/policy``).
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
import pandas as pd
import torch
from hydra import compose, initialize_config_module
from omegaconf import OmegaConf

from ahc.agents.export import export_policy
from ahc.agents.networks import DeterministicPolicy, make_actor
from ahc.config import (
    build_env_config, build_heave_model, build_oracle, build_preview, build_sea_states, build_seeds, build_winch,
    to_dict,
)
from ahc.controllers.mpc import MPCConfig, ModelPredictiveController
from ahc.envs.observation import ObservationLayout
from ahc.evaluation.harness import (
    Scenario, exogenous, metrics_table, run_actor, run_mpc, signals, synthetic_heave, with_oracle,
)
from ahc.runinfo import atomic_write_csv, write_run_record


def observations(exo, states: np.ndarray, preview) -> np.ndarray:
    """(B, K, 4 + P): [z_w, zdot_w, z_winch, zdot_winch, preview] at the visited states, as run_actor builds them."""
    base = np.stack([states[..., 3], states[..., 2], exo.z, exo.zdot], axis=-1)
    return np.concatenate([base, preview.channels(exo.z, exo.measured_z, exo.dt)], axis=-1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sea", default="moderate", help="training sea: one of the paper's four")
    parser.add_argument("--gain", type=float, nargs=2, default=(1.0, 1.0), metavar=("LO", "HI"))
    parser.add_argument("--records", type=int, default=16)
    parser.add_argument("--duration", type=float, default=1000.0, help="s per training history")
    parser.add_argument("--obs-scale", type=float, nargs=4, default=(0.05, 0.05, 1.5, 1.5))
    parser.add_argument("--epochs", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=None, help="default runs/imitate/<sea>_<lo>_<hi>")
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)
    with initialize_config_module("ahc.conf", version_base="1.3"):
        cfg = compose("train", overrides=["preview=perfect", f"seed={args.seed}", "final.seeds=[2000,2001]"])
    seas = build_sea_states(cfg.sea_state)
    if args.sea not in seas:
        raise SystemExit(f"--sea {args.sea!r}: must be one of {list(seas)}")
    lo, hi = args.gain
    if not 0 < lo <= hi:
        raise SystemExit(f"--gain {lo} {hi}: must satisfy 0 < LO <= HI")
    out = args.out or Path(f"runs/imitate/{args.sea}_{lo:g}_{hi:g}")
    out.mkdir(parents=True, exist_ok=True)
    write_run_record(out, OmegaConf.create({"args": {k: (str(v) if isinstance(v, Path) else v)
                                                     for k, v in vars(args).items()}, "train": cfg}), args.seed)
    winch, preview, env = build_winch(cfg.winch), build_preview(cfg.preview), build_env_config(cfg.env)
    dt, u_max, settle_s = env.dt, env.u_max, float(cfg.settle_s)
    models = {name: build_heave_model(sea, cfg.ship, to_dict(cfg.waves)) for name, sea in seas.items()}

    records = models[args.sea].sample(args.records, args.duration, dt, torch.Generator().manual_seed(args.seed),
                                      dtype=torch.float64)
    gain = np.exp(np.random.default_rng(args.seed + 1).uniform(math.log(lo), math.log(hi), (args.records, 1)))
    exo = exogenous([args.sea] * args.records, list(range(args.records)), records.z.numpy() * gain,
                    records.zdot.numpy() * gain, dt, dt)
    start = time.perf_counter()
    expert = run_mpc(ModelPredictiveController(MPCConfig(horizon=50, dt=dt, u_max=u_max), winch), exo, winch,
                     env.n_substeps)
    print(f"MPC on {args.records} x {args.duration:g} s: {time.perf_counter() - start:.0f} s; swash at its "
          f"limit {100 * np.mean(np.abs(expert.states[..., 0]) > 0.999):.2f} % of the steps", flush=True)

    layout = ObservationLayout(preview=preview.steps)
    n_obs = layout.width
    x = torch.as_tensor(observations(exo, expert.states, preview).reshape(-1, n_obs), dtype=torch.float32)
    y = torch.as_tensor(expert.actions.reshape(-1, 1), dtype=torch.float32)
    actor = make_actor(u_max, args.obs_scale, layout=layout, features="error", bias=True, out_init=3e-3)
    net = actor[0].module
    opt = torch.optim.Adam(net.parameters(), 1e-3)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(opt, args.epochs)
    fit = []
    for epoch in range(args.epochs):
        total = 0.0
        for idx in torch.randperm(len(x)).split(512):
            loss = (u_max * torch.tanh(net(x[idx])) - y[idx]).square().mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += loss.item() * len(idx)
        schedule.step()
        fit.append({"epoch": epoch, "mse_u": total / len(x)})
        print(f"epoch {epoch}: mse {total / len(x):.4g}", flush=True)
    atomic_write_csv(out / "fit.csv", pd.DataFrame(fit))

    policy = DeterministicPolicy.from_actor(actor, u_max)
    export_policy(policy, out / "policy", {"dt": dt, "n_substeps": env.n_substeps, "u_max": u_max, "agent": "bc_mpc",
                                           "trained_on": args.sea, "pool_scale": [lo, hi], "seed": args.seed,
                                           "heave_rate": "analytic", "preview": preview.to_dict()})
    seeds = build_seeds(cfg.final.seeds, "final.seeds")
    final = exogenous(*synthetic_heave(models, seeds, float(cfg.final.duration), dt, dt), dt, dt)
    rollout = run_actor(policy, final, winch, env.n_substeps, u_max, preview=preview)
    table = metrics_table(final, signals(final, rollout), "bc_mpc", Scenario(), winch, u_max, settle_s)
    table = with_oracle(table, final, build_oracle(cfg.oracle, dt, u_max, settle_s), winch)
    atomic_write_csv(out / "metrics.csv", table)
    print(table.groupby("sea_state", sort=False)[["compensation_pct", "oracle_pct"]].mean().round(2).to_string())


if __name__ == "__main__":
    main()
