"""Benchmark: the wall time of training ``ddpg_allsea`` from scratch, stage by stage (issue 15's goal 4).

    .venv/bin/python bench/train_ddpg_allsea.py [--chain shipped|direct] [--workers N] [--polish-workers N]
        [--width W] [--out DIR]

Runs a chain of ``ahc-train`` and ``ahc-fold`` commands one after the other, each on one thread, each stage in its
own folder under ``--out`` and starting from the one before (docs/training.md, "The whole chain from scratch"):

- ``shipped``, the chain of the shipped policy: ``imitation`` (``imitation=mpc``: the MPC with the predicted
  preview distilled into a one-frame preview actor, its labels solved as in session 18, ``qp: batch``),
  ``polish_log`` (400 steps of the log loss: session 22's), ``polish_beam`` (400 steps of the compensation loss at
  90-135 deg: session 25's; the two give ``td3_preview``), ``fold`` (``ahc-fold``: a fixed predictor from the last 64
  frames folded into the first layer) and ``polish_fold`` (200 steps of the power loss, the start-up scored);
- ``direct``: ``imitation`` with the teacher's QPs solved exactly (``qp: dense``), ``fold``, and ``polish_fold`` of
  400 steps at lr 5e-5.

``--workers N`` (default 1) splits the imitation's closed loops among N processes (``imitation.workers``); with
``qp: batch`` each block of histories is its own QP, so the labels depend on N. ``--polish-workers N`` (default 1)
splits each polish step's episodes and validation among N processes (``polish.workers``); each block of episodes after
the first draws from its own seed, so the steps depend on N. ``--width W`` (default 512, the
shipped actors') sets both hidden layers of the actor in every stage (session 31 measured 256).

None runs its 800-2,400 TD3 frames (they only warmed a critic that nothing used) and every final report is on
3000 s histories. Each stage goes to a row of ``<out>/stages.csv``:

- ``seconds``: its wall time;
- ``report_seconds``: its final report's part, from the stage's ``timing.csv`` (``ahc-fold`` has none);
- ``host_matmul_us``: the host's speed just before the stage, the median microseconds of a 32 x 512 by 512 x 512
  product on one thread;
- ``command``.

The last lines print ``minutes_<stage>=`` for each and ``minutes_total=``, then ``trained_<stage>=``: the minutes
from the chain's start to that stage's policy, the final reports left out (goal 4 counts the training, not the
evaluation after it). ``<out>/polish_fold/policy`` is the policy; ``ahc-evaluate --config-name suite
controller=policy controller.path=<out>/polish_fold/policy`` scores it. The host's speed moves within a day by up to
2.3x (docs/benchmarks.md): compare runs made together, or by their ``host_matmul_us``.
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import torch

BIN = Path(sys.executable).parent
COMMON = ("agent.obs_scale=[1,1,1,1] agent.actor_hidden=[512,512] agent.actor_skip=true env.observe_drive=true "
          "train_seas=all_seas train.init_random_frames=0 train.select_on=all validation.headings=[135,90] "
          "final.headings=[135,90] final.duration=3000 train.pool_records=32 train.total_frames=0 threads=1 "
          "progress=false")
IMITATION = ("agent=td3_error preview=predicted imitation=mpc imitation.iterations=1 imitation.epochs=30 "
             "agent.actor_lr=1e-5 agent.actor_warmup=5000 agent.expl_sigma=0.02 agent.policy_noise=0.02 "
             "agent.noise_clip=0.05 " + COMMON)
PREVIEW_POLISH = ("agent=td3_error preview=predicted preview.predictor.startup_order=6 agent.actor_warmup=10000 "
                  "polish=gradient polish.iterations=400 " + COMMON)
FOLD_POLISH = ("agent=td3 agent.features=error agent.history=64 train_seas.heading_deg=[90,135] final.seeds=[2000] "
               "polish=gradient polish.max_error=100 polish.loss=power polish.power=0.5 polish.settle_s=5 " + COMMON)
#: chain -> its stages: (name, app, the overrides, the stage whose policy it starts from, the key that names it)
CHAINS = {
    "shipped": [
        ("imitation", "ahc-train", IMITATION + " imitation.teacher.qp=batch", None, None),
        ("polish_log", "ahc-train", PREVIEW_POLISH, "imitation", "agent.init_policy"),
        ("polish_beam", "ahc-train", PREVIEW_POLISH + " polish.loss=compensation train_seas.heading_deg=[90,135]",
         "polish_log", "agent.init_policy"),
        ("fold", "ahc-fold", "", "polish_beam", "policy"),
        ("polish_fold", "ahc-train", FOLD_POLISH + " polish.lr=3e-5 polish.iterations=200", "fold",
         "agent.init_policy"),
    ],
    "direct": [
        ("imitation", "ahc-train", IMITATION + " imitation.teacher.qp=dense", None, None),
        ("fold", "ahc-fold", "", "imitation", "policy"),
        ("polish_fold", "ahc-train", FOLD_POLISH + " polish.lr=5e-5 polish.iterations=400", "fold",
         "agent.init_policy"),
    ],
}


def commands(chain: str, out: Path, workers: int = 1, width: int = 512, polish_workers: int = 1
             ) -> list[tuple[str, list[str]]]:
    """The (stage, command) pairs of ``chain``, each writing into ``out / stage``; workers: the imitation's;
    polish_workers: each polish's; width: the actor's hidden layers."""
    result = []
    for stage, app, overrides, source, key in CHAINS[chain]:
        overrides = overrides.replace("agent.actor_hidden=[512,512]", f"agent.actor_hidden=[{width},{width}]")
        start = [f"{key}={out / source / 'policy'}"] if source else []
        if stage == "imitation" and workers != 1:
            start.append(f"imitation.workers={workers}")
        if stage.startswith("polish") and polish_workers != 1:
            start.append(f"polish.workers={polish_workers}")
        result.append((stage, [str(BIN / app), *overrides.split(), *start, f"hydra.run.dir={out / stage}"]))
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--chain", choices=sorted(CHAINS), default="shipped")
    parser.add_argument("--workers", type=int, default=1, help="the imitation's processes (imitation.workers)")
    parser.add_argument("--polish-workers", type=int, default=1, help="each polish's processes (polish.workers)")
    parser.add_argument("--width", type=int, default=512, help="the actor's hidden layers (agent.actor_hidden)")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    out = (args.out or Path(f"runs/bench/ddpg_allsea_{args.chain}")).resolve()
    rows = []
    for stage, command in commands(args.chain, out, args.workers, args.width, args.polish_workers):
        speed = host_matmul_us()
        print(f"{stage}: {shlex.join(command)} (host: {speed:.0f} us per product)", flush=True)
        start = time.perf_counter()
        subprocess.run(command, check=True)
        rows.append({"stage": stage, "seconds": time.perf_counter() - start, "report_seconds": report_seconds(
            out / stage), "host_matmul_us": speed, "command": shlex.join(command)})
        print(f"{stage}: {rows[-1]['seconds'] / 60:.2f} min", flush=True)
        pd.DataFrame(rows).to_csv(out / "stages.csv", index=False)
    table = pd.DataFrame(rows)
    print(" ".join(f"minutes_{r.stage}={r.seconds / 60:.2f}" for r in table.itertuples())
          + f" minutes_total={table.seconds.sum() / 60:.2f}")
    trained = (table.seconds - table.report_seconds).cumsum() / 60
    print(" ".join(f"trained_{stage}={minutes:.2f}" for stage, minutes in zip(table.stage, trained)))


def host_matmul_us(repeats: int = 300) -> float:
    """The host's speed: the median microseconds of a 32 x 512 by 512 x 512 float32 product on one thread (the
    512-wide actor's hidden layer on a polish batch); 196 us in the fastest hour seen, 662 us in the slowest."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    a, b = torch.randn(32, 512), torch.randn(512, 512)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        a @ b
        times.append(time.perf_counter() - start)
    torch.set_num_threads(threads)
    return 1e6 * sorted(times)[repeats // 2]


def report_seconds(run: Path) -> float:
    """The final report's wall seconds in an ``ahc-train`` run (its ``timing.csv``); 0 for a run without one."""
    timing = run / "timing.csv"
    if not timing.is_file():
        return 0.0
    phases = pd.read_csv(timing).set_index("phase")["seconds"]
    return float(phases.get("final_report", 0.0))


if __name__ == "__main__":
    main()
