"""MPC with heave preview: compensation versus horizon, and the solve time per control step.

For each horizon H (steps of 0.1 s) and preview kind (perfect, predicted, none) the MPC runs the
four paper sea states (seed 0, `duration` s each, the default `qp: dense` as `ahc-evaluate` runs it; OSQP before
session 25) beside the optimal bound on the same histories. Then one run alone (B = 1, moderate sea) is timed
per step, the figure a real-time controller on one winch must meet (the control step is 100 ms).

    .venv/bin/python bench/mpc_horizon.py [duration_s]       # default 2000
Last line: solve_ms_p99_h50=<99th percentile of one run's solve time at H = 50, in ms>
"""

from __future__ import annotations

import sys
import time

import numpy as np
import pandas as pd
import torch

from ahc.config import build_heave_model
from ahc.controllers.mpc import MPCConfig, ModelPredictiveController
from ahc.evaluation.harness import exogenous, oracle_table, run_mpc, signals, synthetic_heave
from ahc.evaluation.metrics import heave_compensation_pct
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.optimal.oracle import OracleConfig
from ahc.winch import WinchParams

HORIZONS = (10, 20, 30, 50, 100)
PREVIEWS = ("perfect", "predicted", "none")


def main(duration: float = 2000.0) -> None:
    torch.set_num_threads(1)
    winch = WinchParams()
    models = {name: build_heave_model(sea, {}, {}) for name, sea in PAPER_SEA_STATES.items()}
    exo = exogenous(*synthetic_heave(models, [0], duration, 0.1, 0.1), 0.1, 0.1)
    t0 = time.perf_counter()
    bound = oracle_table(exo, OracleConfig(), winch)["oracle_pct"].to_numpy()
    print(f"oracle: {np.round(bound, 3).tolist()} ({time.perf_counter() - t0:.1f} s)")
    rows = [{"horizon": "oracle", "preview": "", **dict(zip(exo.sea_states, bound))}]
    for preview in PREVIEWS:
        for h in HORIZONS:
            mpc = ModelPredictiveController(MPCConfig(horizon=h, preview=preview), winch)
            t0 = time.perf_counter()
            sig = signals(exo, run_mpc(mpc, exo, winch))
            pct = heave_compensation_pct(sig["z_winch"], sig["compensated"])
            rows.append({"horizon": h, "preview": preview, **dict(zip(exo.sea_states, pct.tolist())),
                         "batch_solve_ms_mean": 1e3 * float(np.mean(mpc.solve_times)),
                         "wall_s": time.perf_counter() - t0})
            print(", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in rows[-1].items()),
                  flush=True)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(pd.DataFrame(rows).round(3).to_string(index=False))

    one = exogenous(("moderate",), (0,), exo.z[1:2, :3001], exo.zdot[1:2, :3001], 0.1, 0.1)
    timing = []
    for h in HORIZONS:
        mpc = ModelPredictiveController(MPCConfig(horizon=h), winch)
        run_mpc(mpc, one, winch)
        t = 1e3 * np.array(mpc.solve_times[10:])
        timing.append({"horizon": h, "mean_ms": t.mean(), "p99_ms": np.percentile(t, 99), "max_ms": t.max()})
    table = pd.DataFrame(timing)
    print("one run (B = 1), moderate sea, 300 s:")
    print(table.round(3).to_string(index=False))
    print(f"solve_ms_p99_h50={table.loc[table['horizon'] == 50, 'p99_ms'].iloc[0]:.3f}")


if __name__ == "__main__":
    main(*(float(a) for a in sys.argv[1:]))
