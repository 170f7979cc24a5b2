"""Polishing an actor by the gradient of its compensation through the batched env (the ``polish`` group).

Each iteration runs ``envs`` episodes of ``horizon_s`` from rest, each on a window of the training pool and (robust
training) its own drawn plant, with gradients kept through the winch, the drive's delay and the observations (back-
propagation through time: the env's dynamics are torch operations), and takes one Adam step on the mean over the
episodes, scored from ``settle_s``, of ``loss``: ``log``, ln(e_rms^2 / z_rms^2), the log of each episode's relative
squared error, so that a calm sea's millimetres weigh as a rough one's decimetres and the design model as much as a
heavy payload; or ``compensation``, e_rms / z_rms = 1 - compensation % / 100, so that a point of compensation weighs
alike in every episode (where the rope limit binds, the points to gain are many); or ``power``, (e_rms / z_rms)^power
with 0 < power <= 1, between the two (its gradient weighs an episode by (e_rms / z_rms)^(power - 1): power 1 is
``compensation``, and towards 0 the weights approach ``log``'s). An episode above ``max_error`` relative RMS error
(an unstable loop, whose gradient grows exponentially through time) is left out of the step; a step whose gradient
is not finite is skipped; the gradient norm is clipped at ``clip``. Every ``validate_every``
iterations the actor runs a fixed batch of ``envs`` x 4 episodes (their own seeds) without gradients, and the actor
of the best such validation is kept. With ``workers`` > 1 each step's episodes are split into that many blocks,
each run in its own process (`ahc.agents.parallel.Workers`, forked once per polish and sent the actor's current
weights), and the step is the blocks' gradients weighted by their kept episodes: the step of one process, on more
cores. Each block after the first draws its episodes from its own seed, so the steps' episodes depend on
``workers``; the validation's batches are split whole, so it does not. A first-order policy gradient of a
differentiable simulator (analytic policy gradients, as in Freeman et al., "Brax", 2021); the actor sees only its
observation (behind the env's transforms: a base law's command, the frames TorchRL's ``CatFrames`` stacks, all on
the graph)."""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from tensordict.nn import TensorDictSequential
from torchrl.envs import EnvBase

from ahc.agents.parallel import Workers, blocks
from ahc.config_keys import check_count, is_number

POLISH_KINDS = ("none", "gradient")
POLISH_LOSSES = ("log", "compensation", "power")
#: Validation episodes, in batches of ``envs``, and the seed offset of their envs (training uses 0, 1, ...).
VALIDATION_BATCHES, VALIDATION_SEED = 4, 1_000_000
#: The seed offset of a step's b-th block of episodes with ``workers`` > 1: block b of step i draws from seed
#: i + b * BLOCK_SEED (block 0 from i, as with one worker).
BLOCK_SEED = 2_000_000


@dataclass(frozen=True)
class PolishConfig:
    """kind: none | gradient; loss: log | compensation | power (the module's docstring); power [-]: loss power's
    exponent; iterations: Adam steps; lr: Adam's learning rate; envs: episodes per step; horizon_s [s]: an
    episode's length; settle_s [s]: its start-up left out of the score; max_error [-]: the relative RMS error above
    which an episode is left out of the step; clip: the gradient norm's bound; validate_every: iterations between
    validations; workers: the processes a step's episodes and a validation's batches are split among."""

    kind: str = "none"
    loss: str = "log"
    iterations: int = 600
    lr: float = 1e-4
    envs: int = 32
    horizon_s: float = 30.0
    settle_s: float = 10.0
    max_error: float = 0.5
    clip: float = 1.0
    validate_every: int = 25
    power: float = 0.5
    workers: int = 1

    def __post_init__(self) -> None:
        if self.kind not in POLISH_KINDS:
            raise ValueError(f"polish.kind must be one of {list(POLISH_KINDS)}, got {self.kind!r}")
        if self.loss not in POLISH_LOSSES:
            raise ValueError(f"polish.loss must be one of {list(POLISH_LOSSES)}, got {self.loss!r}")
        for key in ("iterations", "envs", "validate_every", "workers"):
            check_count(getattr(self, key), f"polish.{key}")
        for key in ("lr", "horizon_s", "max_error", "clip"):
            v = getattr(self, key)
            if not (is_number(v) and math.isfinite(v) and v > 0):
                raise ValueError(f"polish.{key} must be a finite number > 0, got {v!r}")
        if not (is_number(self.power) and 0 < self.power <= 1):
            raise ValueError(f"polish.power must be a number in (0, 1], got {self.power!r}")
        s = self.settle_s
        if not (is_number(s) and math.isfinite(s) and 0 <= s < self.horizon_s):
            raise ValueError(f"polish.settle_s must be a number in [0, polish.horizon_s = {self.horizon_s}) s, "
                             f"got {s!r}")


def episode_errors(actor: TensorDictSequential, env: EnvBase, steps: int, settle: int) -> torch.Tensor:
    """(B,) each env's relative squared error e_rms^2 / z_rms^2 over steps [settle, steps) of one episode from
    its reset, e = z_w + z_winch; differentiable in the actor's parameters when gradients are enabled."""
    td = env.reset()
    err, heave = [], []
    for k in range(steps):
        nxt = env.step(actor(td))["next"]
        if k >= settle:
            err.append(nxt["winch_state"][:, 3] + nxt["heave"][:, 0])
            heave.append(nxt["heave"][:, 0])
        td = nxt
    return torch.stack(err).square().mean(0) / torch.stack(heave).square().mean(0)


def polish_actor(actor: TensorDictSequential, make_env: Callable[[int, int], EnvBase], cfg: PolishConfig,
                 dt: float, report: Callable[[dict], None] | None = None) -> pd.DataFrame:
    """Polish ``actor`` in place (it ends as its best validated iterate); make_env(seed, envs): a fresh env of
    ``envs`` episodes whose draws follow from ``seed``; dt [s]: the env's step. Returns one row per step
    (stage ``step``: iteration, loss, kept episodes, median and worst compensation % of its episodes, gradient
    norm) and per validation (stage ``validation``: validation_loss, the loss the best is kept by,
    validation_log_error, its mean, median and worst compensation %, and whether it is kept); ``report``, if given,
    is called with each validation's row as it is made."""
    steps, settle = round(cfg.horizon_s / dt), round(cfg.settle_s / dt)
    params = list(actor.parameters())
    optim = torch.optim.Adam(params, lr=cfg.lr)
    rows, best = [], (math.inf, copy.deepcopy(actor.state_dict()))
    episode_loss = {"log": lambda rel: rel.log().mean(), "compensation": lambda rel: rel.sqrt().mean(),
                    "power": lambda rel: rel.pow(cfg.power / 2).mean()}[cfg.loss]
    count = len(blocks(cfg.envs, cfg.workers))
    step_parts, validation_parts = blocks(cfg.envs, count), blocks(VALIDATION_BATCHES, count)

    def validation_errors(batches: slice) -> np.ndarray:
        with torch.no_grad():
            return np.concatenate([episode_errors(actor, make_env(VALIDATION_SEED + i, cfg.envs), steps, settle).numpy()
                                   for i in range(batches.start, batches.stop)])

    def block_gradient(iteration: int, block: int) -> tuple[np.ndarray, list[np.ndarray] | None]:
        """The relative squared errors of the step's block of episodes and the gradient of its kept episodes' mean
        loss (None: none kept)."""
        part = step_parts[block]
        rel = episode_errors(actor, make_env(iteration + BLOCK_SEED * block, part.stop - part.start), steps, settle)
        keep = rel.detach() < cfg.max_error ** 2
        grads = torch.autograd.grad(episode_loss(rel[keep]), params) if keep.any() else None
        return rel.detach().numpy(), None if grads is None else [g.numpy() for g in grads]

    def work(worker: int, kind: str, iteration: int, weights: list[np.ndarray]):
        """One worker's share of a validation or a step, on the parent's current ``weights``."""
        if worker:
            with torch.no_grad():
                for p, w in zip(params, weights):
                    p.copy_(torch.from_numpy(w))
        if kind == "validation":  # more workers than the validation's batches: the last have none
            return validation_errors(validation_parts[worker]) if worker < len(validation_parts) else None
        return block_gradient(iteration, worker)

    def weights() -> list[np.ndarray]:
        return [p.detach().numpy() for p in params]

    def validate(iteration: int) -> None:
        nonlocal best
        rel = torch.from_numpy(np.concatenate([r for r in workers.call("validation", iteration, weights())
                                               if r is not None]))
        score, comp = float(episode_loss(rel)), 100 * (1 - rel.sqrt())
        kept = score < best[0]
        if kept:
            best = (score, copy.deepcopy(actor.state_dict()))
        rows.append({"stage": "validation", "iteration": iteration, "validation_loss": score,
                     "validation_log_error": float(rel.log().mean()), "validation_mean_pct": float(comp.mean()),
                     "validation_median_pct": float(comp.median()), "validation_worst_pct": float(comp.min()),
                     "kept": kept})
        if report is not None:
            report(rows[-1])

    with Workers(work, count) as workers:
        validate(0)
        for it in range(1, cfg.iterations + 1):
            results = workers.call("step", it, weights())
            rel = torch.from_numpy(np.concatenate([r for r, _ in results]))
            keep = rel < cfg.max_error ** 2
            comp = 100 * (1 - rel.sqrt())
            row = {"stage": "step", "iteration": it, "kept_episodes": int(keep.sum()),
                   "median_pct": float(comp.median()), "worst_pct": float(comp.min())}
            if keep.any():
                weighted = [(int(keep[part].sum()), g) for part, (_, g) in zip(step_parts, results) if g is not None]
                grads = weighted[0][1] if len(weighted) == 1 else [  # the mean over all kept episodes
                    sum(n * g[j] for n, g in weighted) / int(keep.sum()) for j in range(len(params))]
                for p, g in zip(params, grads):
                    p.grad = torch.from_numpy(g)
                norm = torch.nn.utils.clip_grad_norm_(params, cfg.clip)
                if torch.isfinite(norm):
                    optim.step()
                row.update(loss=float(episode_loss(rel[keep])), grad_norm=float(norm))
            rows.append(row)
            if it % cfg.validate_every == 0 or it == cfg.iterations:
                validate(it)
    actor.load_state_dict(best[1])
    return pd.DataFrame(rows)
