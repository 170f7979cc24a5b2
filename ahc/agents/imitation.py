"""Imitation before reinforcement learning (the ``imitation`` group): DAgger (Ross, Gordon & Bagnell, AISTATS
2011) distils a teacher, the MPC with its heave preview predicted from the measured heave, into the actor.

Iteration 0 runs the teacher's own closed loop on the imitation histories and keeps, at every step, what the
actor would have observed (`run_actor`'s observation, so the layout is the evaluation's) and the teacher's
command. Each later iteration runs the actor's closed loop and asks the teacher what it would command in every
state the actor visited: the MPC's QP depends on the measured winch state and its preview only, so it labels
any state. The actor is fitted to all pairs so far by weighted least squares on its command u_p, each pair
weighted by 1 / (the teacher's mean square command on its history), so that a calm sea's small commands count
as much as a rough sea's large ones (the compensation % is relative).

By default the teacher sees nothing the actor could not: its preview is predicted from the same measured heave.
``privileged_s`` gives it the true future over the first seconds of each history, while its predictor starts up
(and ``teacher.preview: perfect`` everywhere): privileged labels (Chen et al., "Learning by cheating", CoRL 2019).
The actor still observes only its own inputs; least squares fits it to the mean of the privileged command over
what it cannot tell apart, which is what an actor with its inputs can best do against the true future.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictSequential

from ahc.agents.networks import DeterministicPolicy
from ahc.agents.parallel import run_blocks
from ahc.config_keys import check_count
from ahc.controllers._checks import check_tuning
from ahc.evaluation.harness import Rollout
from ahc.evaluation.metrics import heave_compensation_pct

IMITATION_KINDS = ("none", "dagger")
#: Teacher state (B, 4) [x_p, dp (MPa), zdot_w, z_w] at step k -> its command u_p (B,).
Teacher = Callable[[int, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class ImitationConfig:
    """kind: none | dagger; teacher: the controller-group mapping of the teacher (``kind: mpc``); iterations:
    DAgger iterations (the first follows the teacher); records: the first this many training-pool histories,
    duration [s]: the first this many seconds of each (a label costs one QP solve: about 0.5 ms at the teacher's
    eps 1e-5 with one QP per history, bench/mpc_qp.py); privileged_s [s]: the teacher's preview is the true future
    over the first this many seconds of each history; epochs, lr, batch_size: the least-squares fit after each
    iteration (Adam, cosine-annealed lr); workers: processes each iteration's closed loops are split among, in
    contiguous blocks of the histories (`ahc.agents.parallel`; with the teacher's ``qp: batch`` each block is its
    own QP, so its labels depend on them; with dense or per_run only by float rounding)."""

    kind: str = "none"
    teacher: dict | None = None
    iterations: int = 1
    records: int = 16
    duration: float = 1000.0
    privileged_s: float = 0.0
    epochs: int = 30
    lr: float = 1e-3
    batch_size: int = 256
    workers: int = 1

    def __post_init__(self) -> None:
        if self.kind not in IMITATION_KINDS:
            raise ValueError(f"imitation.kind must be one of {list(IMITATION_KINDS)}, got {self.kind!r}")
        for key in ("iterations", "records", "epochs", "batch_size", "workers"):
            check_count(getattr(self, key), f"imitation.{key}")
        check_tuning(self, ("duration", "lr"), ("privileged_s",), prefix="imitation")
        if self.kind == "dagger":
            teacher = self.teacher if isinstance(self.teacher, dict) else {}
            if teacher.get("kind") != "mpc":
                raise ValueError("imitation.teacher must be an MPC (a mapping with kind: mpc, as the controller "
                                 f"group's mpc_predicted), got {self.teacher!r}")


def mpc_teacher(mpc, exo, privileged_s: float = 0.0) -> Teacher:
    """The MPC's command at step k in state x, its preview of ``exo``'s heave as `run_mpc` gives it (predicted
    from the measured heave for ``predicted``), the true future instead over the first privileged_s [s]."""
    from ahc.prediction.preview import heave_preview

    cfg = mpc.cfg
    target = heave_preview(cfg.preview, exo.z, exo.measured_z, cfg.horizon, exo.dt, cfg.predictor)
    privileged = min(int(round(privileged_s / exo.dt)), target.shape[1])
    if privileged:
        target[:, :privileged] = heave_preview("perfect", exo.z, exo.measured_z, cfg.horizon, exo.dt)[:, :privileged]
    mpc.reset(exo.z.shape[0])
    return lambda k, x: mpc.act(x, target[:, k])


def fit_actor(actor: TensorDictSequential, obs: np.ndarray, target: np.ndarray, weight: np.ndarray,
              cfg: ImitationConfig, generator: torch.Generator) -> float:
    """Fit ``actor``'s ``action`` to ``target`` (N,) on ``obs`` (N, n_obs), weighted least squares; returns the
    last epoch's weighted mean square error [u_p^2]."""
    x = torch.as_tensor(obs, dtype=torch.float32)
    y = torch.as_tensor(target, dtype=torch.float32)[:, None]
    w = torch.as_tensor(weight, dtype=torch.float32)[:, None]
    params = [p for p in actor.parameters() if p.requires_grad]
    optim = torch.optim.Adam(params, lr=cfg.lr)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optim, cfg.epochs)
    for _ in range(cfg.epochs):
        order, loss_sum = torch.randperm(len(x), generator=generator), 0.0
        for start in range(0, len(x), cfg.batch_size):
            idx = order[start:start + cfg.batch_size]
            u = actor(TensorDict({"observation": x[idx]}, batch_size=[len(idx)]))["action"]
            loss = (w[idx] * (u - y[idx]).square()).mean()
            optim.zero_grad(set_to_none=True)
            loss.backward()
            optim.step()
            loss_sum += float(loss.detach()) * len(idx)
        schedule.step()
    return loss_sum / len(x)


def rollout_compensation_pct(rollout, z: np.ndarray, start: int) -> np.ndarray:
    """Per run (B,): the heave compensation % of a rollout on heave z (B, K) [m], scored from step start."""
    return heave_compensation_pct(z[:, start:], rollout.states[:, start:, 3] + z[:, start:])


def imitate(actor: TensorDictSequential, exo, teacher: Callable[[object], Teacher], run: Callable,
            cfg: ImitationConfig, u_max: float, settle_steps: int, generator: torch.Generator) -> pd.DataFrame:
    """Train ``actor`` by DAgger on the histories ``exo``: ``teacher(exo)`` gives a fresh `Teacher` per rollout
    (per block of ``cfg.workers``), ``run(policy, exo, teacher, follow)`` the closed loop (`run_actor` with this
    run's layout and plant). One table row per iteration: who was followed, the pairs so far, the fit's loss, the
    rollout's mean compensation % (scored from settle_steps), the rollout's seconds (the labels) and the
    iteration's."""
    b = exo.z.shape[0]
    observations, targets, weights, rows = [], [], [], []
    for iteration in range(cfg.iterations):
        start = time.perf_counter()
        follow, policy = np.full(b, iteration == 0), DeterministicPolicy.from_actor(actor, u_max)

        def block(runs: slice):  # one worker's histories, their teacher and whom they follow
            part = exo.rows(runs)
            return run(policy, part, teacher(part), follow[runs])

        rollout = Rollout.concatenate(run_blocks(block, b, cfg.workers))
        rollout_seconds = time.perf_counter() - start
        taught = rollout.teacher_actions  # (B, K)
        observations.append(rollout.observations.reshape(-1, rollout.observations.shape[-1]))
        targets.append(taught.reshape(-1))
        scale = (taught ** 2).mean(axis=1, keepdims=True) + 1e-6 * u_max ** 2  # a still sea: no 1 / 0
        weights.append(np.broadcast_to(1.0 / scale, taught.shape).reshape(-1))
        loss = fit_actor(actor, np.concatenate(observations), np.concatenate(targets), np.concatenate(weights),
                         cfg, generator)
        rows.append({"iteration": iteration, "followed": "teacher" if iteration == 0 else "actor",
                     "pairs": sum(len(t) for t in targets), "loss": loss,
                     "rollout_compensation_pct": float(rollout_compensation_pct(rollout, exo.z, settle_steps).mean()),
                     "rollout_seconds": rollout_seconds, "seconds": time.perf_counter() - start})
        print(f"imitation {iteration + 1}/{cfg.iterations}: {rows[-1]['followed']} followed, "
              f"{rows[-1]['pairs']} pairs, loss {loss:.3g}, rollout {rows[-1]['rollout_compensation_pct']:.2f} %, "
              f"{rows[-1]['seconds']:.0f} s ({rollout_seconds:.0f} s of them the rollout)", flush=True)
    return pd.DataFrame(rows)
