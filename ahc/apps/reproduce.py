"""ahc-reproduce: the paper in one command: train DDPG on the moderate sea, evaluate it and the PD in
the five cases and the four sea states, and write the report.

    ahc-reproduce                          # full: 60k training frames, 10000 s evaluations (~12 min, 2 cores)
    ahc-reproduce --preset quick           # smoke version (~2 min)
    ahc-reproduce --out runs/paper/mine    # default: runs/paper/<date_time>

Each stage is the ordinary app (its own run directory, config and run record):
<out>/train (ahc-train, with its progress bar), <out>/evaluate/pd and <out>/evaluate/ddpg (ahc-evaluate
sweeps over the cases), then <out>/report (ahc-report). A line before each stage shows the pipeline's
progress; at the end the report's path and its headline table (Table 3 beside the paper's) are printed.
The full preset keeps traces of the first and last 600 s of each history at full rate.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
from tqdm import tqdm

CASES = "compensation,offset_tracking,disturbance_rejection,noise_low,noise_high"
PRESETS = {
    "full": {
        "train": ["agent=ddpg_error", "train.total_frames=60000", "train.eval_every=5000",
                  "train.checkpoint_every=20000"],
        "evaluate": ["waves.duration=10000", "seeds=[0]", "traces.window_s=[[0,600],[-600,null]]"],
        # each stage's duration [s] on 2 cores (docs/reports.md), the weights of the progress line
        "seconds": {"train": 420.0, "evaluate PD": 110.0, "evaluate DDPG": 150.0, "report": 40.0},
    },
    "quick": {
        "train": ["agent=ddpg_error", "train.total_frames=4000", "train.envs=4", "train.frames_per_batch=400",
                  "train.init_random_frames=400", "train.eval_every=2000", "train.checkpoint_every=4000",
                  "validation.duration=200", "final.duration=500", "env.episode_steps=500"],
        "evaluate": ["waves.duration=500", "seeds=[0]", "traces=false"],
        "seconds": {"train": 130.0, "evaluate PD": 35.0, "evaluate DDPG": 60.0, "report": 25.0},
    },
}


def stages(out: Path, preset: str, threads: int) -> list[tuple[str, str, list[str]]]:
    """The pipeline: (stage name, app, arguments) in order."""
    steps = PRESETS[preset]
    common = [f"threads={threads}"]
    evaluate = [f"scenario={CASES}", *common, *steps["evaluate"]]  # after "-m": Hydra wants flags first
    return [
        ("train", "train", [f"hydra.run.dir={out / 'train'}", "progress=true", *common, *steps["train"]]),
        ("evaluate PD", "evaluate", ["-m", f"hydra.sweep.dir={out / 'evaluate' / 'pd'}", "controller=pd", *evaluate]),
        ("evaluate DDPG", "evaluate", ["-m", f"hydra.sweep.dir={out / 'evaluate' / 'ddpg'}", "controller=policy",
                                       f"controller.path={out / 'train' / 'policy'}", *evaluate]),
        ("report", "report", [str(out), "--out", str(out / "report")]),
    ]


def progress_line(done: list[str], todo: list[str], elapsed: float, seconds: dict[str, float]) -> str:
    """The pipeline's progress before a stage: a bar weighted by the stages' expected ``seconds``, elapsed
    and estimated remaining time (rescaled by how long the finished stages took against their weights)."""
    weight = sum(seconds[s] for s in done)
    total = weight + sum(seconds[s] for s in todo)
    pace = elapsed / weight if weight else 1.0
    remaining = (total - weight) * pace
    bar = tqdm.format_meter(weight, total, elapsed, ncols=40, bar_format="{bar}")
    stage = f"stage {len(done) + 1}/{len(done) + len(todo)}: {todo[0]}" if todo else "done"
    return (f"[{stage}] |{bar}| {100 * weight / total:3.0f} % "
            f"[{tqdm.format_interval(elapsed)} elapsed, ~{tqdm.format_interval(remaining)} left]")


def reproduce(out: Path, preset: str, threads: int = 2) -> Path:
    """Run the pipeline into ``out``; returns the report's path."""
    pipeline, t0, seconds = stages(out, preset, threads), time.perf_counter(), PRESETS[preset]["seconds"]
    names = [name for name, _, _ in pipeline]
    for i, (_, app, args) in enumerate(pipeline):
        print(progress_line(names[:i], names[i:], time.perf_counter() - t0, seconds), flush=True)
        print("+ ahc-" + app + " " + " ".join(args), flush=True)
        subprocess.run([sys.executable, "-m", f"ahc.apps.{app}", *args], check=True)
    print(progress_line(names, [], time.perf_counter() - t0, seconds), flush=True)
    return out / "report" / "report.md"


def headline(report: Path) -> str:
    """The report's compensation table (Table 3 beside the paper's) as text."""
    table = pd.read_csv(report.parent / "table_compensation.csv", dtype=str, keep_default_na=False)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        return table.to_string(index=False)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="ahc-reproduce", description=__doc__.splitlines()[0])
    parser.add_argument("--preset", choices=sorted(PRESETS), default="full")
    parser.add_argument("--out", default=None, help="output directory (default: runs/paper/<date_time>)")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args(argv)
    out = Path(args.out or f"runs/paper/{time.strftime('%Y-%m-%d_%H-%M-%S')}").resolve()
    t0 = time.perf_counter()
    try:
        path = reproduce(out, args.preset, args.threads)
    except subprocess.CalledProcessError as err:
        parser.exit(1, f"ahc-reproduce: step failed ({' '.join(err.cmd[2:4])}, exit {err.returncode})\n")
    print(f"\nHeave compensation % (mean +- std (n) over seeds), compensation case:\n{headline(path)}\n")
    print(f"report: {path} ({time.perf_counter() - t0:.0f} s), its figures in {path.parent / 'figures'}")
    traces = out / "evaluate" / "ddpg" / "0" / "traces.rrd"  # job 0 of the sweep: the compensation case
    if traces.is_file():
        print(f"DDPG's traces in the viewer: rerun {traces}")


if __name__ == "__main__":
    main()
