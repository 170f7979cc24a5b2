"""Probe: a recurrent actor (TorchRL's ``GRUModule``) imitating the MPC with its predicted preview, observing no
preview, only its own memory of the measured heave (issue 15's recurrent option for ``ddpg_allsea``).

Run from the repository root (the behaviour cloning, iteration 0, took 44 min on one core beside other jobs; each
DAgger iteration about as long)::

    .venv/bin/python scripts/imitate_recurrent.py [--seeds 4242 4243 ...] [--duration 1000] [--hidden 128]
        [--iterations 2000] [--dagger 1] [--out runs/imitation/recurrent]

The teacher is ``imitation=mpc``'s (``mpc_predicted`` at eps 1e-5): it runs its own closed loop on the paper's four
seas at 135 and 90 deg for each seed (``--duration`` s from rest), and at every step the actor's observation is
kept: one frame of ``run_actor``'s layout without preview, with the drive's signals ([z_w - r, zdot_w - rdot,
z_winch, zdot_winch, sat(x_p) / x_p_max, zdot_w / v_max]). The actor: that frame (scaled to order one) through a
GRU, its output and the frame through a ReLU MLP 256 x 256 to u_max tanh. It is fitted by truncated
back-propagation through time on random windows of 40 s (the first 15 s of each a burn-in without loss, from a
zero state; one in eight windows starts at rest and is scored whole), each step weighted by 1 / (its history's
mean square command) as ``imitation=mpc`` does. Each ``--dagger`` iteration runs the actor's closed loop on the
same histories, labels its states by the teacher, and fits again on all pairs (from the last weights, at half
the learning rate, ``--dagger-iterations`` updates). The actor is scored in closed loop, stepwise with its state
carried from rest, on ahc-train's validation histories (seed 1000, 1000 s, the same eight seas and headings).
Writes ``config.yaml`` / ``run.json``, ``fit.csv`` (loss per 100 updates), ``metrics.csv`` (compensation % after
each fit) and ``actor_<i>.pt``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np
import pandas as pd
import torch
from hydra import compose, initialize_config_module
from omegaconf import OmegaConf
from tensordict import TensorDict
from torch import nn
from torchrl.modules import MLP, GRUModule, set_recurrent_mode

from ahc.agents.imitation import mpc_teacher
from ahc.config import build_heave_model, build_mpc, build_sea_states, build_winch, to_dict
from ahc.evaluation.harness import Scenario, exogenous, metrics_table, run_actor, signals, synthetic_heave
from ahc.runinfo import atomic_write_csv, write_run_record

DT, U_MAX, N_SUBSTEPS, SETTLE_S = 0.1, 10.0, 10, 5.0
FRAME = 6  # 4 measurements + the drive's 2 signals
#: [m, m/s, m, m/s, -, -]: the frame's channels to order one
FRAME_SCALE = (0.2, 0.2, 1.0, 1.0, 1.0, 1.0)
WINDOW_S, BURN_IN_S, BATCH = 40.0, 15.0, 32


class RecurrentActor(nn.Module):
    """frame (..., 6) -> GRU (``recurrent_state``) -> [h, frame] -> MLP 256 x 256 -> u_max tanh: ``action``."""

    def __init__(self, hidden: int):
        super().__init__()
        self.register_buffer("scale", torch.tensor(FRAME_SCALE))
        self.gru = GRUModule(input_size=FRAME, hidden_size=hidden, in_keys=["x", "recurrent_state"],
                             out_keys=["h", ("next", "recurrent_state")])
        self.head = MLP(in_features=hidden + FRAME, out_features=1, num_cells=[256, 256], activation_class=nn.ReLU)

    def forward(self, td: TensorDict) -> TensorDict:
        td["x"] = td["observation"] / self.scale
        td = self.gru(td)
        td["action"] = U_MAX * torch.tanh(self.head(torch.cat([td["h"], td["x"]], -1)))
        return td


class Stepwise(nn.Module):
    """The actor as run_actor's plain module, observation (B, 6) -> u_p (B, 1), its GRU state carried from zero
    (rest) over the calls: a fresh one per closed loop."""

    n_inputs = FRAME

    def __init__(self, actor: RecurrentActor):
        super().__init__()
        self.actor, self.state = actor, None

    @torch.no_grad()
    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        b = observation.shape[0]
        if self.state is None:
            self.state = observation.new_zeros(b, 1, self.actor.gru.gru.hidden_size)
        td = TensorDict({"observation": observation, "recurrent_state": self.state,
                         "is_init": torch.zeros(b, 1, dtype=torch.bool)}, batch_size=[b])
        td = self.actor(td)
        self.state = td["next", "recurrent_state"]
        return td["action"]


def histories(models: dict, seeds: list[int], duration: float):
    """The four seas at 135 and 90 deg for each seed, from rest, as one batch."""
    names, runs, zs, zds, headings = [], [], [], [], []
    for seed in seeds:
        for heading in (135, 90):
            turned = {k: dataclasses.replace(m, heading_deg=heading) for k, m in models.items()}
            n, s, z, zd = synthetic_heave(turned, [seed], duration, DT, DT)
            names += n
            runs += s
            zs.append(z)
            zds.append(zd)
            headings += [heading] * len(n)
    return exogenous(names, runs, np.concatenate(zs), np.concatenate(zds), DT, DT, headings=headings)


def fit(actor: RecurrentActor, obs: torch.Tensor, lab: torch.Tensor, iterations: int, lr: float,
        generator: torch.Generator) -> list[dict]:
    """Weighted least squares on u_p over random windows (truncated BPTT); returns the loss every 100 updates."""
    weight = 1.0 / (lab.square().mean(1, keepdim=True) + 1e-4)
    b, k, _ = obs.shape
    length, burn = round(WINDOW_S / DT), round(BURN_IN_S / DT)
    optim = torch.optim.Adam(actor.parameters(), lr)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optim, iterations)
    rows_out = []
    with set_recurrent_mode(True):
        for it in range(iterations):
            rows = torch.randint(0, b, (BATCH,), generator=generator)
            starts = torch.randint(0, k - length + 1, (BATCH,), generator=generator)
            starts[: BATCH // 8] = 0
            idx = starts[:, None] + torch.arange(length)
            is_init = torch.zeros(BATCH, length, 1, dtype=torch.bool)
            is_init[:, 0] = True
            td = TensorDict({"observation": obs[rows[:, None], idx], "is_init": is_init}, batch_size=[BATCH, length])
            u = actor(td)["action"][..., 0]
            scored = (torch.arange(length)[None] >= burn) | (starts[:, None] == 0)
            loss = ((u - lab[rows[:, None], idx]).square() * weight[rows] * scored).sum() / scored.sum()
            optim.zero_grad(set_to_none=True)
            loss.backward()
            nn.utils.clip_grad_norm_(actor.parameters(), 1.0)
            optim.step()
            schedule.step()
            if it % 100 == 0 or it == iterations - 1:
                rows_out.append({"update": it, "loss": float(loss.detach())})
    return rows_out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(4242, 4250)))
    parser.add_argument("--duration", type=float, default=1000.0, help="s per imitation history")
    parser.add_argument("--hidden", type=int, default=128, help="GRU units")
    parser.add_argument("--iterations", type=int, default=2000, help="updates of the first fit")
    parser.add_argument("--dagger", type=int, default=1, help="DAgger iterations after behaviour cloning")
    parser.add_argument("--dagger-iterations", type=int, default=1500, help="updates of each later fit")
    parser.add_argument("--lr", type=float, default=1e-3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("runs/imitation/recurrent"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)
    with initialize_config_module("ahc.conf", version_base="1.3"):
        cfg = compose("train", overrides=["imitation=mpc", "sea_state=paper"])
    args.out.mkdir(parents=True, exist_ok=True)
    write_run_record(args.out, OmegaConf.create({"args": {k: (str(v) if isinstance(v, Path) else v)
                                                          for k, v in vars(args).items()},
                                                 "teacher": cfg.imitation.teacher}), args.seed)
    winch = build_winch(cfg.winch)
    models = {n: build_heave_model(s, cfg.ship, to_dict(cfg.waves)) for n, s in build_sea_states(cfg.sea_state).items()}
    train, val = histories(models, args.seeds, args.duration), histories(models, [1000], 1000.0)

    def closed_loop(actor, exo, teacher=None, follow=None):
        return run_actor(Stepwise(actor), exo, winch, N_SUBSTEPS, U_MAX, drive=True, teacher=teacher, follow=follow)

    actor, generator = RecurrentActor(args.hidden), torch.Generator().manual_seed(args.seed)
    obs, lab, fits, scores = [], [], [], []
    for iteration in range(args.dagger + 1):
        start = time.perf_counter()
        teacher = mpc_teacher(build_mpc(cfg.imitation.teacher, winch), train)
        rollout = closed_loop(actor, train, teacher, np.full(train.z.shape[0], iteration == 0))
        obs.append(torch.as_tensor(rollout.observations, dtype=torch.float32))
        lab.append(torch.as_tensor(rollout.teacher_actions, dtype=torch.float32))
        labelled = time.perf_counter() - start
        steps, lr = (args.iterations, args.lr) if iteration == 0 else (args.dagger_iterations, args.lr / 2)
        fits += [{"iteration": iteration, **row}
                 for row in fit(actor, torch.cat(obs), torch.cat(lab), steps, lr, generator)]
        torch.save(actor.state_dict(), args.out / f"actor_{iteration}.pt")
        table = metrics_table(val, signals(val, closed_loop(actor, val)), "gru", Scenario(), winch, U_MAX, SETTLE_S)
        scores.append(table[["sea_state", "heading_deg", "compensation_pct"]].assign(
            iteration=iteration, label_s=labelled, total_s=time.perf_counter() - start))
        print(f"iteration {iteration}: labels {labelled:.0f} s, fit and score {time.perf_counter() - start:.0f} s; "
              f"{table.compensation_pct.round(2).tolist()}", flush=True)
        atomic_write_csv(args.out / "fit.csv", pd.DataFrame(fits))
        atomic_write_csv(args.out / "metrics.csv", pd.concat(scores, ignore_index=True))


if __name__ == "__main__":
    main()
