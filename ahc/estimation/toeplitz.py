"""Solve a symmetric block-Toeplitz system with 2 x 2 blocks in O(L^2): block Levinson recursion.

The Wiener filter's normal equations (`ahc.estimation.floor.wiener_weights`) are the covariance of two
stationary channels sampled at L lags: block (i, j) is G(i - j), G(-d) = G(d)^T. Cholesky costs L^3 / 3 of
the 2L x 2L matrix (1200 x 1200 for 30 s of 0.05 s taps: 80 ms); the recursion builds the solution of the
leading n blocks from that of n - 1 with the forward and backward vectors f, b (T_n f = [I, 0, ...],
T_n b = [..., 0, I]), about 30 L^2 flops.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _inv2(a00, a01, a10, a11):  # pragma: no cover - compiled
    det = a00 * a11 - a01 * a10
    return a11 / det, -a01 / det, -a10 / det, a00 / det


@numba.njit(cache=True)
def _levinson(g, r):  # pragma: no cover - compiled
    """x (L, 2, m) with sum_j G(i - j) x_j = r_i for every i; g (L, 2, 2): G(d) at d = 0 .. L - 1. The 2 x 2
    products are written out: f, b, nf, nb hold the blocks' entries (00, 01, 10, 11) per block."""
    n_blocks, m = g.shape[0], r.shape[2]
    f, b = np.zeros((n_blocks, 4)), np.zeros((n_blocks, 4))
    nf, nb = np.zeros((n_blocks, 4)), np.zeros((n_blocks, 4))
    x = np.zeros((n_blocks, 2, m))
    i00, i01, i10, i11 = _inv2(g[0, 0, 0], g[0, 0, 1], g[0, 1, 0], g[0, 1, 1])
    f[0, 0], f[0, 1], f[0, 2], f[0, 3] = i00, i01, i10, i11
    b[0] = f[0]
    for c in range(m):
        x[0, 0, c] = i00 * r[0, 0, c] + i01 * r[0, 1, c]
        x[0, 1, c] = i10 * r[0, 0, c] + i11 * r[0, 1, c]
    step = np.zeros((2, m))
    for n in range(1, n_blocks):
        # the extended vectors' overhangs: T [f; 0] = [I; 0 ..; ef], T [0; b] = [eb; 0 ..; I]
        ef0 = ef1 = ef2 = ef3 = 0.0
        eb0 = eb1 = eb2 = eb3 = 0.0
        for j in range(n):
            a = g[n - j]  # G(n - j) f_j
            ef0 += a[0, 0] * f[j, 0] + a[0, 1] * f[j, 2]
            ef1 += a[0, 0] * f[j, 1] + a[0, 1] * f[j, 3]
            ef2 += a[1, 0] * f[j, 0] + a[1, 1] * f[j, 2]
            ef3 += a[1, 0] * f[j, 1] + a[1, 1] * f[j, 3]
            a = g[j + 1]  # G(-(j + 1)) b_j = G(j + 1)^T b_j
            eb0 += a[0, 0] * b[j, 0] + a[1, 0] * b[j, 2]
            eb1 += a[0, 0] * b[j, 1] + a[1, 0] * b[j, 3]
            eb2 += a[0, 1] * b[j, 0] + a[1, 1] * b[j, 2]
            eb3 += a[0, 1] * b[j, 1] + a[1, 1] * b[j, 3]
        # alpha = (I - eb ef)^-1, delta = (I - ef eb)^-1
        al0, al1, al2, al3 = _inv2(1.0 - (eb0 * ef0 + eb1 * ef2), -(eb0 * ef1 + eb1 * ef3),
                                   -(eb2 * ef0 + eb3 * ef2), 1.0 - (eb2 * ef1 + eb3 * ef3))
        de0, de1, de2, de3 = _inv2(1.0 - (ef0 * eb0 + ef1 * eb2), -(ef0 * eb1 + ef1 * eb3),
                                   -(ef2 * eb0 + ef3 * eb2), 1.0 - (ef2 * eb1 + ef3 * eb3))
        fa0, fa1 = -(ef0 * al0 + ef1 * al2), -(ef0 * al1 + ef1 * al3)  # -ef alpha
        fa2, fa3 = -(ef2 * al0 + ef3 * al2), -(ef2 * al1 + ef3 * al3)
        bd0, bd1 = -(eb0 * de0 + eb1 * de2), -(eb0 * de1 + eb1 * de3)  # -eb delta
        bd2, bd3 = -(eb2 * de0 + eb3 * de2), -(eb2 * de1 + eb3 * de3)
        for j in range(n + 1):
            p0 = p1 = p2 = p3 = 0.0  # f_j (0 past the end)
            q0 = q1 = q2 = q3 = 0.0  # b_j-1 (0 before the start)
            if j < n:
                p0, p1, p2, p3 = f[j, 0], f[j, 1], f[j, 2], f[j, 3]
            if j > 0:
                q0, q1, q2, q3 = b[j - 1, 0], b[j - 1, 1], b[j - 1, 2], b[j - 1, 3]
            nf[j, 0] = p0 * al0 + p1 * al2 + q0 * fa0 + q1 * fa2  # [f; 0] alpha + [0; b] (-ef alpha)
            nf[j, 1] = p0 * al1 + p1 * al3 + q0 * fa1 + q1 * fa3
            nf[j, 2] = p2 * al0 + p3 * al2 + q2 * fa0 + q3 * fa2
            nf[j, 3] = p2 * al1 + p3 * al3 + q2 * fa1 + q3 * fa3
            nb[j, 0] = p0 * bd0 + p1 * bd2 + q0 * de0 + q1 * de2  # [f; 0] (-eb delta) + [0; b] delta
            nb[j, 1] = p0 * bd1 + p1 * bd3 + q0 * de1 + q1 * de3
            nb[j, 2] = p2 * bd0 + p3 * bd2 + q2 * de0 + q3 * de2
            nb[j, 3] = p2 * bd1 + p3 * bd3 + q2 * de1 + q3 * de3
        f[:n + 1], b[:n + 1] = nf[:n + 1], nb[:n + 1]
        for c in range(m):  # T [x; 0] = [r_0 .. r_n-1; ex]: x += b (r_n - ex)
            e0 = e1 = 0.0
            for j in range(n):
                a = g[n - j]
                e0 += a[0, 0] * x[j, 0, c] + a[0, 1] * x[j, 1, c]
                e1 += a[1, 0] * x[j, 0, c] + a[1, 1] * x[j, 1, c]
            step[0, c], step[1, c] = r[n, 0, c] - e0, r[n, 1, c] - e1
        for j in range(n + 1):
            for c in range(m):
                x[j, 0, c] += b[j, 0] * step[0, c] + b[j, 1] * step[1, c]
                x[j, 1, c] += b[j, 2] * step[0, c] + b[j, 3] * step[1, c]
    return x


def solve_block_toeplitz(g: np.ndarray, r: np.ndarray) -> np.ndarray:
    """x (L, 2, m) solving sum_j G(i - j) x_j = r_i (i < L) for the symmetric positive definite block-Toeplitz
    matrix of g (L, 2, 2), G(d) at lags d = 0 .. L - 1 (G(-d) = G(d)^T); r (L, 2, m)."""
    g, r = np.ascontiguousarray(g, dtype=np.float64), np.ascontiguousarray(r, dtype=np.float64)
    if g.ndim != 3 or g.shape[1:] != (2, 2) or r.ndim != 3 or r.shape[:2] != (g.shape[0], 2):
        raise ValueError(f"solve_block_toeplitz takes g (L, 2, 2) and r (L, 2, m), got {g.shape} and {r.shape}")
    return _levinson(g, r)
