"""The MPC's QP solved exactly per run (`qp: dense`, DAQP) against OSQP's one block-diagonal problem
(`qp: batch`) and one problem per run (`qp: per_run`).

The four paper sea states at 135 and 90 deg together (B = 8, seed 4242, `duration` s each, no sensor
noise), the MPC with its predicted preview at tolerance `eps` (OSQP's; DAQP's primal), one thread: the closed
loop's wall time and each run's compensation % scored from 5 s.

    .venv/bin/python bench/mpc_qp.py [duration_s] [eps]       # default 600, 1e-5 (the imitation's teacher)
Last line: per_run_speedup=<batch wall s / per_run wall s> dense_speedup=<per_run wall s / dense wall s>
"""

from __future__ import annotations

import sys
import time

import numpy as np
import torch

from ahc.config import build_heave_model
from ahc.controllers.mpc import QP_KINDS, MPCConfig, ModelPredictiveController
from ahc.evaluation.harness import exogenous, run_mpc, synthetic_heave
from ahc.evaluation.metrics import heave_compensation_pct
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.winch import WinchParams

SEAS = ("slight", "moderate", "rough", "very_rough")
HEADINGS = (135.0, 90.0)


def main(duration: float = 600.0, eps: float = 1e-5) -> None:
    torch.set_num_threads(1)
    z, zdot = [], []
    for heading in HEADINGS:
        models = {s: build_heave_model(PAPER_SEA_STATES[s], {"heading_deg": heading}, {}) for s in SEAS}
        _, _, z_h, zdot_h = synthetic_heave(models, [4242], duration, 0.1, 0.1)
        z.append(z_h)
        zdot.append(zdot_h)
    runs = len(SEAS) * len(HEADINGS)
    exo = exogenous(SEAS * len(HEADINGS), (4242,) * runs, np.concatenate(z), np.concatenate(zdot), 0.1, 0.1)
    wall = {}
    for qp in QP_KINDS:
        mpc = ModelPredictiveController(MPCConfig(preview="predicted", eps=eps, qp=qp))
        t0 = time.perf_counter()
        rollout = run_mpc(mpc, exo, WinchParams(), 10)
        wall[qp] = time.perf_counter() - t0
        pct = np.round(heave_compensation_pct(exo.z[:, 50:], exo.z[:, 50:] + rollout.states[:, 50:, 3]), 3)
        print(f"{qp}: {wall[qp]:.1f} s; 135 deg {pct[:4].tolist()}; 90 deg {pct[4:].tolist()}")
    print(f"per_run_speedup={wall['batch'] / wall['per_run']:.2f} dense_speedup={wall['per_run'] / wall['dense']:.2f}")


if __name__ == "__main__":
    main(*(float(a) for a in sys.argv[1:3]))
