"""Model predictive control with heave preview: a receding-horizon QP solved at every step.

At t_k the controller measures the winch state x_k = [x_p, dp (MPa), zdot_w, z_w] (swash sensor,
pressure transducer, drum encoder) and receives a preview of the winch heave z_winch(t_k+j),
j = 1..H: perfect (the true future, an explicit oracle input), predicted (`ahc.prediction`, from
past measurements only) or none (the last measured heave held). It minimises
sum_j (z_winch + z_w - r)^2 (t_k+j) + r_u sum_j u_j^2 over u_0..u_(H-1) under the exact ZOH
winch model (gravity included, the disturbance unknown), |u_p| <= u_max and |x_p| <= x_p_max,
applies u_0 over [t_k, t_k+1) and repeats. The QP is condensed (H variables per run); P and A never
change, only q and the bounds, and each solve is warm-started from the previous one.

``qp: dense`` (the default) solves each run's QP exactly with DAQP, a dual active-set solver for small
dense QPs, hot-started from the run's last active set: tens of microseconds per run and step at H = 50,
and the command of a run does not depend on its batch. The OSQP kinds (ADMM, stopped at ``eps``):
``qp: batch`` solves the runs of a batch as one block-diagonal problem (one OSQP call); its stopping
test is on the whole problem's residuals, so a calm sea batched with a rough one is solved to the
rough one's scale and every run iterates as long as the slowest. ``qp: per_run`` gives each run its
own OSQP problem (2-3x faster than ``batch`` on the four seas at 135 and 90 deg; DAQP 10x and more,
bench/mpc_qp.py).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import daqp
import numpy as np
import osqp
import scipy.sparse as sp

from ahc.config_keys import check_count
from ahc.controllers._checks import check_tuning
from ahc.prediction.autoregressive import ARConfig
from ahc.prediction.preview import PREVIEW_KINDS
from ahc.winch import WinchParams
from ahc.winch.discrete import discrete_matrices

QP_KINDS = ("dense", "batch", "per_run")


@dataclass(frozen=True)
class MPCConfig:
    """horizon: preview and prediction steps H; dt: control step [s]; u_max: bound on |u_p|;
    r_u: weight on u_p^2 [m^2]; preview: one of `PREVIEW_KINDS`; predictor: the heave predictor of
    preview ``predicted``; eps: OSQP's absolute/relative tolerance (DAQP's primal tolerance); max_iter: the
    solver's iterations per solve; qp: one of `QP_KINDS` (DAQP per run; OSQP, one block-diagonal problem for the
    batch or one problem per run)."""

    horizon: int = 50
    dt: float = 0.1
    u_max: float = 10.0
    r_u: float = 1e-6
    preview: str = "perfect"
    predictor: ARConfig = ARConfig()
    eps: float = 1e-6
    max_iter: int = 4000
    qp: str = "dense"

    def __post_init__(self) -> None:
        check_tuning(self, ("dt", "u_max", "eps"), ("r_u",))
        for key in ("horizon", "max_iter"):
            check_count(getattr(self, key), f"controller.{key}")
        if self.preview not in PREVIEW_KINDS:
            raise ValueError(f"controller.preview must be one of {PREVIEW_KINDS}, got {self.preview!r}")
        if self.qp not in QP_KINDS:
            raise ValueError(f"controller.qp must be one of {QP_KINDS}, got {self.qp!r}")


class ModelPredictiveController:
    """The receding-horizon law for a batch of B runs (`reset(B)` before the first `act`)."""

    name = "mpc"

    def __init__(self, cfg: MPCConfig = MPCConfig(), winch: WinchParams = WinchParams()):
        self.cfg, self.winch = cfg, winch
        self.dt, self.u_max = cfg.dt, cfg.u_max
        h = cfg.horizon
        Ad, Bd, Ed = discrete_matrices(winch, cfg.dt)
        # x_j = Ad^j x0 + sum_(i<j) Ad^(j-1-i) (Bd u_i + c), c = Ed g_acc, j = 1..H.
        powers = [np.eye(4)]
        for _ in range(h):
            powers.append(Ad @ powers[-1])
        c = Ed[:, 0] * winch.gravity_accel
        self._free_x = np.stack(powers[1:])  # (H, 4, 4): x0 -> x_j
        self._free_c = np.cumsum(np.stack([powers[j] @ c for j in range(h)]), axis=0)  # (H, 4)
        impulse = np.stack([powers[j] @ Bd[:, 0] for j in range(h)])  # (H, 4): u_i -> x_(i+1+j)
        lag = np.arange(h)[:, None] - np.arange(h)[None, :]
        S = np.where((lag >= 0)[..., None], impulse[lag.clip(0)], 0.0)  # (H, H, 4)
        self._S_z, self._S_p = S[..., 3], S[..., 0]
        self._solvers: list = []  # osqp.OSQP or daqp.Model
        self._dense: tuple = ()
        self._batch = 0
        self.solve_times: list[float] = []

    def reset(self, batch: int) -> None:
        """Set up the QP(s) of `batch` runs (matrices factorised once)."""
        h, r_u = self.cfg.horizon, self.cfg.r_u
        P = 2.0 * (self._S_z.T @ self._S_z + r_u * np.eye(h))
        lo, hi = self._bounds(np.zeros((batch, 4)))
        self._solvers = []
        if self.cfg.qp == "dense":  # u bounds as DAQP's simple bounds, then the rows of x_p
            # DAQP reads A and the bounds through pointers to these arrays: they live as long as the solvers,
            # and act() writes each step's q and bounds into them in place.
            A, f, upper, lower = np.ascontiguousarray(self._S_p), np.zeros((batch, h)), hi.reshape(batch, -1), \
                lo.reshape(batch, -1)
            self._dense = P, A, f, upper, lower
            for b in range(batch):
                solver = daqp.Model()
                flag, _ = solver.setup(P, f[b], A, upper[b], lower[b])
                if flag < 0:
                    raise RuntimeError(f"MPC QP set-up failed: DAQP exit flag {flag}")
                solver.settings = {**solver.settings, "primal_tol": self.cfg.eps, "iter_limit": self.cfg.max_iter}
                self._solvers.append(solver)
        else:
            blocks = batch if self.cfg.qp == "batch" else 1
            eye = sp.identity(blocks, format="csc")
            P_all = sp.kron(eye, sp.csc_matrix(P), format="csc")
            A = sp.kron(eye, sp.csc_matrix(np.vstack([np.eye(h), self._S_p])), format="csc")
            for lo_i, hi_i in zip(lo.reshape(batch // blocks, -1), hi.reshape(batch // blocks, -1)):
                solver = osqp.OSQP()
                solver.setup(sp.triu(P_all, format="csc"), np.zeros(blocks * h), A, lo_i, hi_i,
                             eps_abs=self.cfg.eps, eps_rel=self.cfg.eps, max_iter=self.cfg.max_iter,
                             warm_starting=True, polishing=False, verbose=False)
                self._solvers.append(solver)
        self._batch = batch
        self.solve_times = []

    def _free(self, x0: np.ndarray) -> np.ndarray:
        """Free response (B, H, 4) of the states at t_1..t_H from x0 (B, 4) with u = 0."""
        return np.einsum("jkl,bl->bjk", self._free_x, x0) + self._free_c

    def _bounds(self, x0: np.ndarray, free: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        free = self._free(x0) if free is None else free
        b, h, lim = x0.shape[0], self.cfg.horizon, self.winch.x_p_max
        u = np.full((b, h), self.u_max)
        lo = np.concatenate([-u, -lim - free[..., 0]], axis=1)
        hi = np.concatenate([u, lim - free[..., 0]], axis=1)
        # With |x_p(t_k)| <= x_p_max the free response stays inside the bounds (u = 0 is feasible);
        # min/max only absorbs float rounding at the limit.
        return np.minimum(lo, 0.0).reshape(-1), np.maximum(hi, 0.0).reshape(-1)

    def act(self, x0: np.ndarray, target: np.ndarray) -> np.ndarray:
        """u_p (B,) for winch states x0 (B, 4) and the previewed target z_winch - r at t_1..t_H (B, H) [m]."""
        if x0.shape[0] != self._batch:
            self.reset(x0.shape[0])
        free = self._free(x0)
        q = 2.0 * np.einsum("ji,bj->bi", self._S_z, target + free[..., 3])
        lo, hi = self._bounds(x0, free)
        t0 = time.perf_counter()
        u = self._solve_dense(q, lo, hi) if self.cfg.qp == "dense" else self._solve_osqp(q, lo, hi)
        self.solve_times.append(time.perf_counter() - t0)
        return np.clip(u.reshape(self._batch, -1)[:, 0], -self.u_max, self.u_max)

    def _solve_dense(self, q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Each run's u_0..u_(H-1), exact (DAQP, hot-started from its last active set)."""
        _, _, f, upper, lower = self._dense
        f[:], upper[:], lower[:] = q, hi.reshape(upper.shape), lo.reshape(lower.shape)
        u = []
        for solver, f_i, upper_i, lower_i in zip(self._solvers, f, upper, lower):
            solver.update(f=f_i, bupper=upper_i, blower=lower_i)
            x, _, flag, _ = solver.solve()
            if flag < 0:
                raise RuntimeError(f"MPC QP failed: DAQP exit flag {flag}")
            u.append(x)
        return np.concatenate(u)

    def _solve_osqp(self, q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """u_0..u_(H-1) of the batch's block-diagonal problem, or of each run's (OSQP, warm-started)."""
        n = len(self._solvers)  # 1 block-diagonal problem, or one per run
        u = []
        for solver, q_i, lo_i, hi_i in zip(self._solvers, q.reshape(n, -1), lo.reshape(n, -1), hi.reshape(n, -1)):
            solver.update(q=q_i, l=lo_i, u=hi_i)
            res = solver.solve(raise_error=False)  # an iteration cap still gives a usable command
            if res.x is None or not np.isfinite(res.x).all():
                raise RuntimeError(f"MPC QP failed: OSQP status {res.info.status}")
            u.append(res.x)
        return np.concatenate(u)
