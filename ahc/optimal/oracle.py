"""The optimal bound: the best compensation any controller could reach on a known heave history.

Given the whole history (heave, reference and disturbance known in advance), the swash commands
that minimise sum_k (z_winch + z_w - r)^2 at t_k under the winch dynamics, |u_p| <= u_max and
|x_p| <= x_p_max (`ahc.optimal.winch_qp`), from the controllers' initial state (rest). Long
histories are solved by windows: each QP spans `window` seconds, its first `window - overlap`
seconds are kept and the next window starts from the state reached there. The winch forgets its
past in about a second (the slowest stable pole is the swash's 1 s), so an overlap of tens of
seconds makes the windowed solution equal the one-shot solution (tested). With ``settle`` > 0 the
error before t = settle is left out of the objective, as it is out of the metric (the start-up from
rest while the ship is mid-wave), so the bound is the best score under that metric.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp

from ahc.controllers._checks import check_tuning
from ahc.optimal.winch_qp import HorizonQP, horizon_qp
from ahc.winch import WinchParams


def settle_steps(settle: float, dt: float) -> int:
    """Index of the first sample t_k = k dt at or after the settle time [s] (the first one scored)."""
    return math.ceil(settle / dt - 1e-9)


@dataclass(frozen=True)
class OracleConfig:
    """dt: control step of the bound [s] (u_p held over it); window, overlap [s]; u_max on |u_p|;
    r_u: weight on u_p^2 [m^2] (a regulariser: the solution is unique); settle: start-up time [s]
    whose error the objective (and the score) leaves out."""

    dt: float = 0.1
    window: float = 1000.0
    overlap: float = 50.0
    u_max: float = 10.0
    r_u: float = 1e-8
    settle: float = 0.0

    def __post_init__(self) -> None:
        check_tuning(self, ("dt", "window", "u_max"), ("overlap", "r_u", "settle"), prefix="oracle")
        if self.overlap >= self.window:
            raise ValueError(f"oracle.overlap = {self.overlap} must be smaller than oracle.window = {self.window}")


@dataclass(frozen=True)
class OracleResult:
    """states (K, 4) [x_p, dp (MPa), zdot_w, z_w] at t_k = k dt; actions (K,) u_p over [t_k, t_k+1)
    (the last one NaN); iterations: interior-point iterations per window."""

    states: np.ndarray
    actions: np.ndarray
    iterations: tuple[int, ...]


def _solve(qp: HorizonQP, x0, target, disturbance) -> tuple[np.ndarray, np.ndarray, int]:
    """One window by Clarabel (interior point: about 10-15 iterations whatever the sea; OSQP needed
    thousands of iterations and 6x the time on the very rough sea, docs/optimal.md)."""
    lo, hi = qp.bounds(x0, disturbance)
    neq = 4 * qp.n
    bounded = qp.A[neq:]
    A = sp.vstack([qp.A[:neq], bounded, -bounded], format="csc")  # A v + s = b, s in the cones
    b = np.concatenate([lo[:neq], hi[neq:], -lo[neq:]])
    cones = [clarabel.ZeroConeT(neq), clarabel.NonnegativeConeT(2 * bounded.shape[0])]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    sol = clarabel.DefaultSolver(qp.P, qp.linear_cost(target), A, b, cones, settings).solve()
    if sol.status != clarabel.SolverStatus.Solved:
        raise RuntimeError(f"oracle QP not solved: Clarabel status {sol.status}")
    u, x = qp.split(np.asarray(sol.x))
    return u, x, int(sol.iterations)


def oracle_rollout(
    z: np.ndarray, cfg: OracleConfig = OracleConfig(), winch: WinchParams = WinchParams(),
    reference: np.ndarray | None = None, disturbance: np.ndarray | None = None,
    x0: np.ndarray | None = None,
) -> OracleResult:
    """The optimal closed loop for one heave history z (K,) [m] at cfg.dt, from x0 (default rest).

    reference r (K,) [m] (the compensated motion is driven to r), disturbance (K,) [m/s^2] acting
    over [t_k, t_k+1); both known to the oracle.
    """
    z = np.asarray(z, dtype=np.float64)
    k_total = z.shape[0]
    if z.ndim != 1 or k_total < 2 or not np.isfinite(z).all():
        raise ValueError(f"oracle: z must be a finite 1-D history of >= 2 samples, got shape {z.shape}")
    r = np.zeros(k_total) if reference is None else np.asarray(reference, dtype=np.float64)
    d = np.zeros(k_total) if disturbance is None else np.asarray(disturbance, dtype=np.float64)
    steps = k_total - 1
    n_win = min(steps, max(1, round(cfg.window / cfg.dt)))
    keep = max(1, n_win - round(cfg.overlap / cfg.dt))
    settle = settle_steps(cfg.settle, cfg.dt)
    qps: dict[int, HorizonQP] = {}
    states = np.zeros((k_total, 4))
    states[0] = np.zeros(4) if x0 is None else x0
    actions = np.full(k_total, np.nan)
    iterations = []
    k = 0
    while k < steps:
        n = min(n_win, steps - k)
        if k < settle:  # a window with samples before the settle time: weight 0 on them
            qp = horizon_qp(winch, cfg.dt, n, cfg.u_max, cfg.r_u, (np.arange(k + 1, k + 1 + n) >= settle) * 1.0)
        else:
            if n not in qps:
                qps[n] = horizon_qp(winch, cfg.dt, n, cfg.u_max, cfg.r_u)
            qp = qps[n]
        u, x, it = _solve(qp, states[k], z[k + 1:k + 1 + n] - r[k + 1:k + 1 + n], d[k:k + n])
        iterations.append(it)
        m = n if k + n == steps else min(keep, n)
        actions[k:k + m] = u[:m]
        states[k + 1:k + 1 + m] = x[:m]
        k += m
    return OracleResult(states, actions, tuple(iterations))
