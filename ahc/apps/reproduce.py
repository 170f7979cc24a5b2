"""ahc-reproduce: the paper in one command: train DDPG on the moderate sea, evaluate it and the PD in
the four cases and the four sea states, and write the report.

    ahc-reproduce                          # full: 60k training frames, 10000 s evaluations (~15 min, 2 cores)
    ahc-reproduce --preset quick           # smoke version (~2 min)
    ahc-reproduce --out runs/paper/mine    # default: runs/paper/<date_time>

Each step is the ordinary app (its own run directory, config and run record):
<out>/train (ahc-train), <out>/evaluate/pd and <out>/evaluate/ddpg (ahc-evaluate sweeps over the
cases), then <out>/report (ahc-report).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

CASES = "compensation,offset_tracking,disturbance_rejection,noise_low,noise_high"
PRESETS = {
    "full": {
        "train": ["agent=ddpg_error", "train.total_frames=60000", "train.eval_every=5000",
                  "train.checkpoint_every=20000"],
        "evaluate": ["waves.duration=10000", "seeds=[0]"],
    },
    "quick": {
        "train": ["agent=ddpg_error", "train.total_frames=4000", "train.envs=4", "train.frames_per_batch=400",
                  "train.init_random_frames=400", "train.eval_every=2000", "train.checkpoint_every=4000",
                  "validation.duration=200", "final.duration=500", "env.episode_steps=500"],
        "evaluate": ["waves.duration=500", "seeds=[0]", "traces=false"],
    },
}


def _run(app: str, *args: str) -> None:
    cmd = [sys.executable, "-m", f"ahc.apps.{app}", *args]
    print("+ ahc-" + app + " " + " ".join(args), flush=True)
    subprocess.run(cmd, check=True)


def reproduce(out: Path, preset: str, threads: int = 2) -> Path:
    """Run the pipeline into ``out``; returns the report's path."""
    steps = PRESETS[preset]
    common = [f"threads={threads}"]
    _run("train", f"hydra.run.dir={out / 'train'}", "progress=false", *common, *steps["train"])
    evaluate = [f"scenario={CASES}", *common, *steps["evaluate"]]  # after "-m": Hydra wants flags first
    _run("evaluate", "-m", f"hydra.sweep.dir={out / 'evaluate' / 'pd'}", "controller=pd", *evaluate)
    _run("evaluate", "-m", f"hydra.sweep.dir={out / 'evaluate' / 'ddpg'}", "controller=policy",
         f"controller.path={out / 'train' / 'policy'}", *evaluate)
    _run("report", str(out), "--out", str(out / "report"))
    return out / "report" / "report.md"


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
    print(f"report: {path} ({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
