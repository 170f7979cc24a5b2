"""LQI: linear-quadratic regulation with integral action and measured-heave feedforward.

Regulated motion eps = z_w + z_winch - r (= -e). Design model (continuous, deviations from rest with
the holding pressure): q = [x_p, dp (MPa), zdot_w, eps, xi = int eps dt], input u_p, and the measured
disturbance w = zdot_winch - rdot entering eps' = zdot_w + w. The winch's own sensors give x_p and dp
(noise-free here), z_w and zdot_w carry the measurement noise. For a steady w the winch must run at
zdot_w = -w, which takes x_p = -w / v_max and dp = dp_hold + b w / (r D_m k eta_m) (a steady state of
eqs. 7-13 with eps = 0); the law regulates about it:

    u = u_ss(w) - K (q - q_ss(w)),   K from the discrete Riccati equation at dt (ZOH model),

with back-calculation anti-windup on xi: xi_{k+1} = xi_k + dt (eps_k - (u_k - v_k) / (k_i t_t)),
k_i = K[xi]. Weights: docs/controllers.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ahc.controllers._checks import check_tuning
from ahc.controllers.law import LinearLaw, error_row, row
from ahc.winch import PRESSURE_SCALE, WinchParams, continuous_matrices


@dataclass(frozen=True)
class LQIConfig:
    """State weights q_* on [x_p, dp (MPa), zdot_w (m/s), eps (m), xi (m s)], input weight r_u,
    anti-windup time t_t [s], control step dt [s], bound u_max."""

    q_xp: float = 0.0
    q_dp: float = 0.0
    q_v: float = 1.0
    q_e: float = 1.0e5
    q_i: float = 1.0e4
    r_u: float = 1.0
    t_t: float = 0.5
    dt: float = 0.01
    u_max: float = 10.0

    def __post_init__(self) -> None:
        check_tuning(self, ("r_u", "t_t", "dt", "u_max"), ("q_xp", "q_dp", "q_v", "q_e", "q_i"))


def lqi_gain(cfg: LQIConfig, winch: WinchParams) -> np.ndarray:
    """K (5,) of the discrete LQR on the augmented ZOH model at cfg.dt."""
    A, B, _ = continuous_matrices(winch)  # states x_p, dp (MPa), zdot_w, z_w -> eps
    Aa = np.zeros((5, 5))
    Aa[:4, :4] = A
    Aa[4, 3] = 1.0
    Ba = np.zeros((5, 1))
    Ba[:4] = B
    Phi = scipy.linalg.expm(np.block([[Aa, Ba], [np.zeros((1, 6))]]) * cfg.dt)
    Ad, Bd = Phi[:5, :5], Phi[:5, 5:]
    Q = np.diag([cfg.q_xp, cfg.q_dp, cfg.q_v, cfg.q_e, cfg.q_i])
    R = np.array([[cfg.r_u]])
    P = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R)
    return np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)[0]


def lqi_law(cfg: LQIConfig = LQIConfig(), winch: WinchParams = WinchParams()) -> LinearLaw:
    K = lqi_gain(cfg, winch)
    v_max = winch.max_rope_speed
    dp_per_speed = winch.b / (winch.r * winch.D_m * winch.k * winch.eta_m) / PRESSURE_SCALE  # MPa per m/s
    w = row(zdot_winch=1.0, rdot=-1.0)
    q_dev = [  # q - q_ss(w) as rows of y, and the constant part (the holding pressure)
        row(x_p=1.0) + w / v_max,
        row(dp=1.0) - dp_per_speed * w,
        row(zdot_w_rel=1.0, rdot=1.0) + w,
        -error_row(),
    ]
    dp_hold = winch.holding_pressure / PRESSURE_SCALE
    D = -w / v_max - sum(k * r_ for k, r_ in zip(K[:4], q_dev))
    u0 = K[1] * dp_hold
    k_i = K[4]
    c = -k_i  # v = c xi + D y + u0
    g = cfg.dt / (k_i * cfg.t_t)  # xi' = xi + dt eps - g (u - v)
    return LinearLaw(
        name="lqi", dt=cfg.dt, u_max=cfg.u_max,
        A=[[1.0 + g * c]], B=(cfg.dt * -error_row() + g * D)[None, :], F=[-g], b0=[g * u0],
        C=[c], D=D, u0=u0,
        info={"K": K.tolist()},
    )
