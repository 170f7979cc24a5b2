"""The robustness study's wall time (issue target: the whole default grid in <= 10 min on the 2-core CPU).

Runs `ahc-evaluate --config-name robustness` (10 controllers x 16 perturbations, 4 seas x 3000 s, seed 6000)
with `n_jobs` workers of its joblib launcher, then prints each controller's jobs: their number and summed time
in `evaluate` (its `simulated in` line: the seas, the bound, the closed loop, the metrics; not Hydra's or the
workers' start-up).
Needs the CPU to itself: about 9 minutes on both cores.

    .venv/bin/python bench/robustness_grid.py [n_jobs] [sweep_dir]   # default 2, a temporary folder
Last line: grid_minutes=<wall time of the command>
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import yaml

JOB_LINE = re.compile(r"simulated in ([0-9.]+) s; results: (.+)/metrics.csv")


def main(n_jobs: int = 2, sweep_dir: str | None = None) -> None:
    out = Path(sweep_dir or tempfile.mkdtemp(prefix="ahc_grid_"))
    command = [str(Path(sys.executable).with_name("ahc-evaluate")), "--config-name", "robustness",
               f"hydra.launcher.n_jobs={n_jobs}", f"hydra.sweep.dir={out}"]
    t0 = time.perf_counter()
    proc = subprocess.run(command, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f"the grid failed (rc {proc.returncode}):\n{proc.stderr[-3000:]}")
    jobs, seconds = defaultdict(int), defaultdict(float)
    for elapsed, job in JOB_LINE.findall(proc.stdout):
        overrides = yaml.safe_load((Path(job) / ".hydra" / "overrides.yaml").read_text())
        controller = next(o.split("=", 1)[1] for o in overrides if o.startswith("controller="))
        jobs[controller] += 1
        seconds[controller] += float(elapsed)
    for controller in sorted(jobs):
        print(f"{controller}: {jobs[controller]} jobs, {seconds[controller]:.0f} s in evaluate")
    print(f"results: {out}; {sum(jobs.values())} jobs, {sum(seconds.values()):.0f} s in evaluate on {n_jobs} workers")
    print(f"grid_minutes={wall / 60:.2f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 2, sys.argv[2] if len(sys.argv) > 2 else None)
