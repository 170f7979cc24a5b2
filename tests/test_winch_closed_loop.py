"""The winch under the paper's PD law, driven by the paper's own heave histories (Table 3's PD column).

An independent check of the whole chain (winch model of Table 2, exact discretisation, saturation, the
product's PD law, harness and compiled loop) against published numbers: at 100 Hz the PD of eqs.
(27)-(28) must compensate within 2 points of the paper's Table 3 PD column, and within 1 point of an
independent re-implementation measured on the same files (../shared/reference/README.md:
87.9 / 90.3 / 92.0 / 83.8 %). A plain test-side PD (torch stepper, its own filter) must agree with
the product's to 1e-9 on the first 1000 s.
"""

import math

import numpy as np
import torch

from ahc.controllers import pd_law
from ahc.evaluation.harness import Scenario, exogenous, metrics_table, resample_record, run_law, signals
from ahc.ocean.recorded import load_heave_csv
from ahc.winch import WinchParams, WinchStepper

from conftest import reference_path

SEAS = ("slight", "moderate", "rough", "very_rough")
TABLE3_PD = (86.6, 89.8, 92.1, 83.26)
REIMPLEMENTATION = (87.9, 90.3, 92.0, 83.8)


def _paper_exogenous():
    records = [load_heave_csv(reference_path(f"net_heave_{s}.csv"), 0.1) for s in SEAS]
    z = np.concatenate([h.z.double().numpy() for h in records])
    zdot = np.concatenate([h.zdot.double().numpy() for h in records])
    return exogenous(SEAS, (0,) * 4, *resample_record(z, zdot, 0.1, 0.01), 0.1, 0.01)


def _test_side_pd(heave: torch.Tensor, h=0.01, kp=5.86, kd=5.46, tf=0.03, u_max=10.0) -> torch.Tensor:
    """z_w (K, B) under PD at step h on heave (K, B): exact ZOH of 1/(1 + tf s), from rest."""
    stepper = WinchStepper(WinchParams(), h, 1, dtype=torch.float64, check_finite=False)
    a = math.exp(-h / tf)
    x = torch.zeros(heave.shape[1], 4, dtype=torch.float64)
    f = torch.zeros(heave.shape[1], dtype=torch.float64)
    z_w = torch.empty_like(heave)
    for k in range(heave.shape[0]):
        z_w[k] = x[:, 3]
        e = -(x[:, 3] + heave[k])
        u = ((kp + kd / tf) * e - (kd / tf) * f).clamp_(-u_max, u_max)  # Kp e + Kd (e - f)/tf
        f = a * f + (1 - a) * e
        x = stepper.step(x, u)
    return z_w


def test_pd_reproduces_table_3_on_the_papers_histories():
    exo = _paper_exogenous()
    law = pd_law()
    rollout = run_law(law, exo)
    table = metrics_table(exo, signals(exo, rollout), "pd", Scenario(), WinchParams(), law.u_max)
    for sea, got, paper, other in zip(SEAS, table["compensation_pct"], TABLE3_PD, REIMPLEMENTATION):
        assert abs(got - paper) < 2.0, (sea, got, paper)
        assert abs(got - other) < 1.0, (sea, got, other)
    n = 100001  # the first 1000 s at 100 Hz
    plain = _test_side_pd(torch.tensor(exo.z[:, :n].T.copy()))
    np.testing.assert_allclose(rollout.states[:, :n, 3], plain.T.numpy(), atol=1e-9)
