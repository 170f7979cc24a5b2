"""Model-based feedforward + feedback: the winch is asked for the rope speed that cancels the heave.

Desired rope speed [m/s] v_d = rdot - zdot_winch + k_p e (e = r - z_w - z_winch), through the known
steady gain of the winch (rope speed = v_max x_p, v_max = D_p omega_p r / (D_m k) = 1.125 m/s) and
the inverse of the swash lag T_w, with a fast inner correction on the measured rope speed:

    u = v_d / v_max + (T_w / v_max) dv_d/dt + k_v (v_d - zdot_w)

dv_d/dt = -zddot_winch + k_p de/dt, with the heave acceleration from the measured heave rate through
a first-order derivative filter s / (1 + t_a s) (exact ZOH at dt). Gains: docs/controllers.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ahc.controllers._checks import check_tuning
from ahc.controllers.law import LinearLaw, error_rate_row, error_row, row
from ahc.winch import WinchParams


@dataclass(frozen=True)
class FeedforwardConfig:
    """k_p [1/s] position feedback, k_v [s/m] rope-speed correction, t_a [s] acceleration filter,
    dt [s] control step, u_max bound on |u_p|."""

    k_p: float = 5.0
    k_v: float = 10.0
    t_a: float = 0.05
    dt: float = 0.01
    u_max: float = 10.0

    def __post_init__(self) -> None:
        check_tuning(self, ("t_a", "dt", "u_max"), ("k_p", "k_v"))


def feedforward_law(cfg: FeedforwardConfig = FeedforwardConfig(), winch: WinchParams = WinchParams()) -> LinearLaw:
    v_max, t_w = winch.max_rope_speed, winch.T_w
    a = math.exp(-cfg.dt / cfg.t_a)
    v_d = row(rdot=1.0, zdot_winch=-1.0) + cfg.k_p * error_row()
    rope_speed = row(zdot_w_rel=1.0, rdot=1.0)
    # dv_d/dt = -(zdot_winch - q)/t_a + k_p de/dt with q = zdot_winch / (1 + t_a s)
    dv_d = row(zdot_winch=-1.0 / cfg.t_a) + cfg.k_p * error_rate_row()
    return LinearLaw(
        name="feedforward", dt=cfg.dt, u_max=cfg.u_max,
        A=[[a]], B=(1 - a) * row(zdot_winch=1.0)[None, :],
        C=[t_w / v_max / cfg.t_a],
        D=v_d / v_max + (t_w / v_max) * dv_d + cfg.k_v * (v_d - rope_speed),
        info={"k_p": cfg.k_p, "k_v": cfg.k_v, "t_a": cfg.t_a},
    )
