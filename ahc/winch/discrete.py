"""Batched zero-order-hold winch stepper with swash saturation (torch)."""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np
import scipy.linalg
import torch
from torch import Tensor

from .model import continuous_matrices
from .params import WinchParams


def discrete_matrices(
    p: WinchParams, h: float, scaled: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact ZOH of (A, [B E]) over h [s]: Ad (4,4), Bd (4,1), Ed (4,1), float64.

    x(t+h) = Ad x(t) + Bd u + Ed a for u [-] and disturbance acceleration a
    [m/s^2] held over the interval (no saturation). From expm of the augmented
    matrix [[A, B, E], [0, 0, 0]] h.
    """
    A, B, E = continuous_matrices(p, scaled=scaled)
    M = np.zeros((6, 6))
    M[:4, :4], M[:4, 4:5], M[:4, 5:6] = A, B, E
    Phi = scipy.linalg.expm(M * h)
    return Phi[:4, :4], Phi[:4, 4:5], Phi[:4, 5:6]


class WinchStepper:
    """Advance a batch of scaled winch states (dp in MPa) by dt in n_substeps ZOH sub-steps.

    x_p obeys its own first-order law (row 1 of A), so its sub-step values are
    computed first and clamped: p_{j+1} = clamp(a p_j + b u_j, +-x_p_max) with
    a = exp(-h/T_w), b = 1 - a. The other states then take the exact ZOH step
    driven by the effective input u_eff = (p_{j+1} - a p_j) / b, i.e. the input
    that lands x_p on its clamped value: u_eff = u whenever the bound is not
    touched and x_p stays exactly at the bound while u pushes outward. Gravity
    (params.gravity_accel) is always applied; d adds an external acceleration.
    The sub-step recursion is linear given p, so it is pre-multiplied out: one step is
    c + W_x x + W_p p [+ W_d d], two or three matmuls of (4 or 4 n, .) @ (., B).
    The computation runs feature-major (x.T):
    the result is returned as the transpose of a contiguous (4, B) tensor, so feeding it back
    costs no copy.
    check_finite: reject non-finite u or d with a ValueError (one host sync).
    """

    def __init__(
        self,
        params: WinchParams = WinchParams(),
        dt: float = 0.1,
        n_substeps: int = 10,
        dtype: torch.dtype = torch.float32,
        device: torch.device | str | None = None,
        check_finite: bool = True,
    ) -> None:
        if isinstance(dt, bool) or not isinstance(dt, Real) or not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt = {dt!r} is out of range: must be a finite number > 0 [s]")
        if isinstance(n_substeps, bool) or not isinstance(n_substeps, Integral) or n_substeps < 1:
            raise ValueError(
                f"n_substeps = {n_substeps!r} is out of range: must be an integer >= 1"
            )
        self.params = params
        self._dt = float(dt)
        self._n = n = int(n_substeps)
        self.check_finite = bool(check_finite)
        self._lim = float(params.x_p_max)
        Ad, Bd, Ed = discrete_matrices(params, self.h)
        self._a, self._b = a, b = float(Ad[0, 0]), float(Bd[0, 0])
        # Sub-step (column form): x_{j+1} = M x_j + w p_{j+1} + e (g_acc + d_j), u Bd -> u_eff Bd.
        M = Ad.copy()
        M[0, :] = 0.0
        M[1:, 0] -= a * Bd[1:, 0] / b
        w = Bd[:, 0] / b
        w[0] = 1.0
        e = Ed[:, 0].copy()
        e[0] = 0.0
        self._sub = (M, w, e)
        self._kw = dict(dtype=dtype, device=device)
        self._maps = {False: self._build_maps(False)}  # the all-sub-steps maps are built on demand
        # Held u: p_j = clamp(a^j p_0 + b (1 + ... + a^(j-1)) u), j = 1..n (x_p is monotone).
        powers = a ** np.arange(1, n + 1)
        geo = b * np.cumsum(a ** np.arange(n))  # = 1 - a^j
        self._PG = torch.tensor(np.stack([powers, geo], axis=1), **self._kw)  # (n, 2)

    def _build_maps(self, substeps: bool) -> dict[int, tuple[Tensor, Tensor, Tensor | None, Tensor]]:
        """Feature-major maps (W_x, W_p, W_d, c) of one step, keyed by the columns of d (0 none,
        1 held, n per sub-step).

        Output sub-step j (all j, or only j = n): x_j = W_x x_0 + W_p p + W_d d + c with
        p_i -> M^(j-i) w, d_(i-1) -> M^(j-i) e for i <= j, W_x = M^j, c = g_acc sum_i M^(j-i) e
        (built in row form below, then transposed).
        """
        (M, w, e), n = self._sub, self._n
        Mpow = [np.eye(4)]
        for _ in range(n):
            Mpow.append(M @ Mpow[-1])
        V = np.stack([P @ w for P in Mpow[:n]])  # (n, 4): V[k] = M^k w
        U = np.stack([P @ e for P in Mpow[:n]])
        if substeps:  # block (i, j) = V[j - i] for j >= i (0-based input i, output j)
            K = np.arange(n)[None, :] - np.arange(n)[:, None]
            causal = (K >= 0)[..., None]
            W_p = np.where(causal, V[K.clip(0)], 0.0).reshape(n, 4 * n)
            W_d = np.where(causal, U[K.clip(0)], 0.0).reshape(n, 4 * n)
            W_x = np.concatenate([P.T for P in Mpow[1:]], axis=1)
        else:
            W_p, W_d, W_x = V[::-1], U[::-1], Mpow[n].T
        d_held = W_d.sum(0, keepdims=True)

        def col(a: np.ndarray) -> Tensor:  # row form -> feature-major tensor
            return torch.tensor(a.T.copy(), **self._kw)

        W_x, W_p, c = col(W_x), col(W_p), col(self.params.gravity_accel * d_held)
        W_d = {0: None, 1: col(d_held), n: col(W_d)}
        return {k: (W_x, W_p, W_d[k], c) for k in (0, 1, n)}

    def substep_matrices(self) -> dict[str, float | np.ndarray]:
        """The sub-step law in plain float64 numpy (column form), for other executors of this model:
        p' = clamp(a p + b u, +-x_p_max), x' = M x + w p' + e (gravity_accel + d) with x' [0] = p'.
        Keys a, b, M (4, 4), w (4,), e (4,), gravity_accel [m/s^2], x_p_max, h [s]."""
        M, w, e = self._sub
        return {
            "a": self._a, "b": self._b, "M": M.copy(), "w": w.copy(), "e": e.copy(),
            "gravity_accel": float(self.params.gravity_accel), "x_p_max": self._lim, "h": self.h,
        }

    def held_maps(self) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor]:
        """The step for u and d held over dt as feature-major tensors (the stepper's dtype/device):
        (PG (n, 2), W_x (4, 4), W_p (4, n), W_d (4, 1), c (4, 1)), with the swash after sub-step j
        p_j = clamp(PG[j, 0] clamp(x_p) + PG[j, 1] u, +-x_p_max) and x' = c + W_x x + W_p p + W_d d."""
        W_x, W_p, W_d, c = self._maps[False][1]
        return self._PG, W_x, W_p, W_d, c

    @property
    def dt(self) -> float:
        """Control step [s]."""
        return self._dt

    @property
    def n_substeps(self) -> int:
        """ZOH sub-steps per control step."""
        return self._n

    @property
    def h(self) -> float:
        """Sub-step length [s]."""
        return self._dt / self._n

    @property
    def dtype(self) -> torch.dtype:
        return self._PG.dtype

    @property
    def device(self) -> torch.device:
        return self._PG.device

    def to(self, device=None, dtype=None) -> "WinchStepper":
        """New stepper on device / with dtype (matrices recomputed in float64, then cast)."""
        return WinchStepper(
            self.params,
            self._dt,
            self._n,
            dtype=self.dtype if dtype is None else dtype,
            device=self.device if device is None else device,
            check_finite=self.check_finite,
        )

    def _input(self, name: str, v, batch: int) -> Tensor:
        """v as a feature-major (1 or n_substeps, batch) tensor of the stepper's dtype/device."""
        v = torch.as_tensor(v, dtype=self.dtype, device=self.device)
        if v.shape not in ((batch,), (batch, self._n)):
            raise ValueError(
                f"{name} has shape {tuple(v.shape)}, expected ({batch},) or ({batch}, {self._n})"
            )
        # The sum is NaN/inf iff an entry is (or, harmlessly, if |v| is near the dtype's max).
        if self.check_finite and not math.isfinite(v.sum().item()):
            raise ValueError(f"{name} contains NaN or inf")
        return v.reshape(batch, -1).T

    def _swash(self, p0: Tensor, u: Tensor) -> Tensor:
        """Clamped swash angle at the end of each sub-step (n, B) from p0 (1, B), u (1 or n, B)."""
        lim, a, b = self._lim, self._a, self._b
        if u.shape[0] == 1:  # p_j = clamp(a^j p0 + (1 - a^j) u): exact, x_p is monotone in a step
            return torch.mm(self._PG, torch.cat([p0.clamp(-lim, lim), u], 0)).clamp_(-lim, lim)
        bu, p, ps = u * b, p0[0], []
        for j in range(self._n):
            p = torch.add(bu[j], p, alpha=a).clamp_(-lim, lim)
            ps.append(p)
        return torch.stack(ps, dim=0)

    def step(
        self, x: Tensor, u: Tensor, d: Tensor | None = None, return_substeps: bool = False
    ) -> Tensor | tuple[Tensor, Tensor]:
        """Advance x (B, 4) by dt.

        u (B,) held over the step or (B, n_substeps) one value per sub-step [-];
        d likewise, external disturbance acceleration [m/s^2], or None.
        Returns x_next (B, 4) and, if return_substeps, the states at t + j h,
        j = 1..n_substeps, as (B, n_substeps, 4) (last one equals x_next).
        """
        if x.dim() != 2 or x.shape[1] != 4:
            raise ValueError(f"x has shape {tuple(x.shape)}, expected (B, 4)")
        if x.dtype != self.dtype or x.device != self.device:
            raise ValueError(
                f"x is {x.dtype} on {x.device}, stepper is {self.dtype} on {self.device}; use .to()"
            )
        batch, xt = x.shape[0], x.T
        d = None if d is None else self._input("d", d, batch)
        if return_substeps not in self._maps:
            self._maps[return_substeps] = self._build_maps(return_substeps)
        W_x, W_p, W_d, c = self._maps[return_substeps][0 if d is None else d.shape[0]]
        out = torch.addmm(c, W_x, xt).addmm_(W_p, self._swash(xt[:1], self._input("u", u, batch)))
        if d is not None:
            out.addmm_(W_d, d)  # (4 or 4 n, B)
        if return_substeps:
            subs = out.view(self._n, 4, batch).permute(2, 0, 1)
            return subs[:, -1], subs
        return out.T
