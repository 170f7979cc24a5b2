"""Benchmark: seconds per step of the gradient polish (`ahc.agents.polish`) for actors of 1, 16 and 64 frames.

    .venv/bin/python bench/polish_speed.py [--actor fold|residual] [--steps 10] [--threads 1] [--histories 1,16,64]
                                           [--profile] [--workers 1,2]

Each row is what ``ahc-train ... polish=gradient`` spends on one Adam step: ``polish.envs`` = 32 episodes of 30 s
(300 steps of 0.1 s, 10 sub-steps each) from rest, forward with gradients through the env's torch kernel and
TorchRL's ``CatFrames``, then the backward pass; and one no-gradient episode batch (a validation's quarter). The
actor, at a fresh initialisation, has the shape of

- ``fold`` (the default): the shipped ``ddpg_allsea`` since session 28, 512 x 512 with a linear path, error
  features and the drive's signals;
- ``residual``: session 27's ``ddpg_allsea``, 256 x 256 and bias-free with a linear path, the drive's signals, the
  load pressure and the LQI as its base law (the numbers of sessions 26-27).

The pool is 8 histories of three wave components (the timing does not depend on the sea). ``--profile`` prints
cProfile's 25 most expensive functions of the gradient steps. Last line: ``polish_s_per_step_h<H>=`` for each
history.

``--workers 1,2`` times instead the whole of ``polish_actor`` (``polish.workers`` = each count in turn, twice, the
counts alternating): ``--steps`` iterations with a validation before and after them. Last line:
``polish_s_per_iteration_w<W>_h<H>=``, the faster of the two runs' wall seconds per iteration.
"""

from __future__ import annotations

import argparse
import cProfile
import math
import pstats
import time

import torch
from torchrl.envs import Compose, TransformedEnv

from ahc.agents.networks import make_actor
from ahc.agents.polish import PolishConfig, episode_errors, polish_actor
from ahc.agents.training import observation_transforms
from ahc.config import base_law_spec, build_controller
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.envs.observation import ObservationLayout
from ahc.winch import WinchParams

DT, ENVS, STEPS, SETTLE = 0.1, 32, 300, 100


def wave_pool(records: int = 8, seconds: float = 400.0) -> RecordedHeave:
    """Sums of three wave components (0.5-1.1 rad/s, 0.2-0.6 m), one phase set per record [m, m/s]."""
    t = torch.arange(round(seconds / DT) + 1, dtype=torch.float64) * DT
    w, a = torch.tensor([0.5, 0.8, 1.1], dtype=torch.float64), torch.tensor([0.6, 0.4, 0.2], dtype=torch.float64)
    phase = 2 * math.pi * torch.rand(records, 3, 1, generator=torch.Generator().manual_seed(0), dtype=torch.float64)
    arg = w[None, :, None] * t + phase
    return RecordedHeave((a[None, :, None] * torch.cos(arg)).sum(1), (-(a * w)[None, :, None] * torch.sin(arg)).sum(1),
                         DT)


def setup(history: int, shape: str = "fold"):
    """(actor, make_env(seed)) as ``ahc-train``'s polish builds them for the ``shape`` of actor (module docstring)."""
    residual = shape == "residual"
    env_cfg = EnvConfig(episode_steps=STEPS, observe_drive=True, observe_pressure=residual, kernel="torch")
    winch = WinchParams()
    law = build_controller(base_law_spec("lqi", DT, env_cfg.u_max), winch) if residual else None
    layout = ObservationLayout(drive=True, pressure=residual, base=residual, history=history)
    if residual:
        actor = make_actor(env_cfg.u_max, layout=layout, features="error", bias=False, out_init=1e-4, skip=True)
    else:
        actor = make_actor(env_cfg.u_max, hidden=(512, 512), layout=layout, features="error", skip=True)
    pool = wave_pool()

    def make_env(seed: int, envs: int = ENVS):
        env = HeaveCompensationEnv(pool, env_cfg, winch, batch_size=envs, seed=seed)
        return TransformedEnv(env, Compose(*observation_transforms(env_cfg, history, law)))
    return actor, make_env


def seconds_per_step(history: int, steps: int, profile: bool, shape: str = "fold") -> tuple[float, float]:
    """(gradient step, no-gradient batch) wall seconds, each the mean over ``steps`` after one warm-up."""
    actor, make_env = setup(history, shape)
    episode_errors(actor, make_env(0), STEPS, SETTLE).mean().backward()  # warm-up
    profiler = cProfile.Profile() if profile else None
    start = time.perf_counter()
    if profiler:
        profiler.enable()
    for i in range(steps):
        actor.zero_grad(set_to_none=True)
        episode_errors(actor, make_env(i + 1), STEPS, SETTLE).sqrt().mean().backward()
    if profiler:
        profiler.disable()
        pstats.Stats(profiler).sort_stats("tottime").print_stats(25)
    grad = (time.perf_counter() - start) / steps
    start = time.perf_counter()
    with torch.no_grad():
        for i in range(steps):
            episode_errors(actor, make_env(1000 + i), STEPS, SETTLE)
    return grad, (time.perf_counter() - start) / steps


def seconds_per_iteration(history: int, steps: int, workers: int, shape: str = "fold") -> float:
    """Wall seconds per iteration of ``polish_actor`` with ``workers``: ``steps`` iterations and two validations."""
    actor, make_env = setup(history, shape)
    cfg = PolishConfig(kind="gradient", loss="compensation", iterations=steps, envs=ENVS, horizon_s=STEPS * DT,
                       settle_s=SETTLE * DT, validate_every=steps, workers=workers)
    start = time.perf_counter()
    polish_actor(actor, make_env, cfg, DT)
    return (time.perf_counter() - start) / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--actor", choices=("fold", "residual"), default="fold")
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--histories", default="1,16,64")
    parser.add_argument("--profile", action="store_true")
    parser.add_argument("--workers", default=None, help="comma-separated polish.workers to time polish_actor with")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    if args.workers:
        counts, best = [int(w) for w in args.workers.split(",")], {}
        for history in (int(h) for h in args.histories.split(",")):
            for _ in range(2):
                for w in counts:
                    seconds = seconds_per_iteration(history, args.steps, w, args.actor)
                    best[w, history] = min(seconds, best.get((w, history), math.inf))
                    print(f"history {history:3d}, {w} worker(s): {seconds:.3f} s per iteration", flush=True)
        print(" ".join(f"polish_s_per_iteration_w{w}_h{h}={s:.3f}" for (w, h), s in best.items()))
        return
    results = {}
    for history in (int(h) for h in args.histories.split(",")):
        grad, plain = seconds_per_step(history, args.steps, args.profile, args.actor)
        results[history] = grad
        print(f"history {history:3d}: {grad:.3f} s per gradient step, {plain:.3f} s per no-gradient batch "
              f"({ENVS} episodes of {STEPS * DT:g} s, {args.threads} thread(s))", flush=True)
    print(" ".join(f"polish_s_per_step_h{h}={s:.3f}" for h, s in results.items()))


if __name__ == "__main__":
    main()
