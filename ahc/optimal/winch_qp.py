"""The winch's linear model over a horizon as a sparse convex QP (OSQP form).

Decision variables v = [u_0 .. u_(N-1), x_1 .. x_N]: the swash commands u_p held over each control
step dt (zero-order hold) and the scaled winch states x = [x_p, dp (MPa), zdot_w (m/s), z_w (m)] at
the step ends. The dynamics are the exact ZOH discretisation of eqs. (7)-(13),
x_(k+1) = Ad x_k + Bd u_k + Ed (gravity_accel + d_k), as equality rows; |u_k| <= u_max and
|x_p(t_k)| <= x_p_max as bounds. Inside a step x_p moves monotonically from x_p(t_k) towards u_k
(its own first-order law), so bounding it at the step ends bounds it everywhere: a solution is a
trajectory of the saturated plant, not only of the linear model.
Cost: sum_k w_k (z_winch(t_k) + z_w(t_k) - r(t_k))^2, k = 1..N (the compensated motion about the
reference, what the compensation metric measures; w_k = 1 unless given, 0 for samples the metric
leaves out) + r_u sum_k u_k^2 (a small regulariser).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ahc.winch import WinchParams
from ahc.winch.discrete import discrete_matrices

NX = 4
Z_W = 3  # index of the rope pay-out z_w in the winch state


@dataclass(frozen=True)
class HorizonQP:
    """P, A (CSC) and the maps that turn (x0, heave, reference, disturbance) into q, l, u.

    OSQP form: minimise 1/2 v'Pv + q'v subject to l <= A v <= u. Rows of A: 4 N dynamics equalities,
    then N bounds on u_k, then N bounds on x_p at t_1..t_N.
    """

    n: int
    dt: float
    u_max: float
    P: sp.csc_matrix
    A: sp.csc_matrix
    Ad: np.ndarray
    Bd: np.ndarray
    Ed: np.ndarray
    gravity_accel: float
    x_p_max: float
    weights: np.ndarray

    @property
    def n_var(self) -> int:
        return self.n * (1 + NX)

    def linear_cost(self, target: np.ndarray) -> np.ndarray:
        """q for a target (N,) = z_winch - r at t_1..t_N [m] (minimise sum (z_w + target)^2)."""
        q = np.zeros(self.n_var)
        q[self.n + Z_W::NX] = 2.0 * self.weights * np.asarray(target, dtype=np.float64)
        return q

    def bounds(self, x0: np.ndarray, disturbance: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(l, u) for the initial state x0 (4,) and a disturbance (N,) [m/s^2] (None: zero)."""
        n = self.n
        d = np.zeros(n) if disturbance is None else np.asarray(disturbance, dtype=np.float64)
        rhs = np.outer(self.gravity_accel + d, self.Ed[:, 0])  # (N, 4)
        rhs[0] += self.Ad @ np.asarray(x0, dtype=np.float64)
        lo = np.concatenate([rhs.reshape(-1), np.full(n, -self.u_max), np.full(n, -self.x_p_max)])
        hi = np.concatenate([rhs.reshape(-1), np.full(n, self.u_max), np.full(n, self.x_p_max)])
        return lo, hi

    def split(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u (N,), x (N, 4) at t_1..t_N) from a solution v."""
        return v[: self.n], v[self.n:].reshape(self.n, NX)


def horizon_qp(
    winch: WinchParams, dt: float, n: int, u_max: float, r_u: float = 1e-8, weights: np.ndarray | None = None,
) -> HorizonQP:
    """The QP of `n` control steps of dt [s] (exact ZOH model, pressure in MPa); weights (n,) >= 0 on the
    squared error at t_1..t_n (None: all 1)."""
    if n < 1:
        raise ValueError(f"horizon n = {n!r} is out of range: must be an integer >= 1")
    if not (np.isfinite(u_max) and u_max > 0):
        raise ValueError(f"u_max = {u_max!r} is out of range: must be a finite number > 0")
    if not (np.isfinite(r_u) and r_u >= 0):
        raise ValueError(f"r_u = {r_u!r} is out of range: must be a finite number >= 0")
    w = np.ones(n) if weights is None else np.asarray(weights, dtype=np.float64)
    if w.shape != (n,) or not np.isfinite(w).all() or (w < 0).any():
        raise ValueError(f"weights must be {n} finite numbers >= 0, got shape {w.shape}")
    Ad, Bd, Ed = discrete_matrices(winch, dt)
    # Dynamics rows: x_(k+1) - Ad x_k - Bd u_k = Ed (g + d_k) (+ Ad x0 for k = 0).
    eye_n = sp.identity(n, format="csc")
    shift = sp.diags(np.ones(n - 1), -1, shape=(n, n), format="csc")
    A_x = sp.kron(eye_n, sp.identity(NX)) - sp.kron(shift, sp.csc_matrix(Ad))
    A_u = -sp.kron(eye_n, sp.csc_matrix(Bd))
    dyn = sp.hstack([A_u, A_x])
    u_rows = sp.hstack([eye_n, sp.csc_matrix((n, NX * n))])
    xp_pick = sp.kron(eye_n, sp.csc_matrix(np.eye(1, NX, 0)))
    xp_rows = sp.hstack([sp.csc_matrix((n, n)), xp_pick])
    A = sp.vstack([dyn, u_rows, xp_rows], format="csc")
    state_w = np.zeros((n, NX))
    state_w[:, Z_W] = 2.0 * w
    P = sp.diags(np.concatenate([np.full(n, 2.0 * r_u), state_w.reshape(-1)]), format="csc")
    return HorizonQP(n, float(dt), float(u_max), sp.triu(P, format="csc"), A, Ad, Bd, Ed,
                     float(winch.gravity_accel), float(winch.x_p_max), w)
