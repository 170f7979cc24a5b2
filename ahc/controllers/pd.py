"""The paper's PD law, eqs. (27)-(28): U(s) = (Kp + Kd s / (1 + Tf s)) E(s), e = r - (z_w + z_winch)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ahc.controllers._checks import check_tuning
from ahc.controllers.law import LinearLaw, error_row


@dataclass(frozen=True)
class PDConfig:
    """Kp [1/m], Kd [s/m], Tf [s] (eq. 27); dt [s] the control step (the law is continuous: use
    dt <= Tf / 3, i.e. >= 100 Hz); u_max the bound on |u_p|."""

    kp: float = 5.86
    kd: float = 5.46
    tf: float = 0.03
    dt: float = 0.01
    u_max: float = 10.0

    def __post_init__(self) -> None:
        check_tuning(self, ("tf", "dt", "u_max"), ("kp", "kd"))
        if self.dt > self.tf / 3:
            raise ValueError(
                f"controller.dt = {self.dt} s is too coarse for the continuous PD law with tf = {self.tf} s: "
                f"use dt <= tf/3 = {self.tf / 3:.4g} s (the paper's gains at 10 Hz are unstable)"
            )


def pd_law(cfg: PDConfig = PDConfig()) -> LinearLaw:
    """Exact zero-order-hold discretisation of the derivative filter f = e / (1 + Tf s) at dt:
    f_{k+1} = a f_k + (1 - a) e_k, a = exp(-dt/Tf); u = Kp e + (Kd/Tf)(e - f)."""
    a = math.exp(-cfg.dt / cfg.tf)
    e = error_row()
    return LinearLaw(
        name="pd", dt=cfg.dt, u_max=cfg.u_max,
        A=[[a]], B=(1 - a) * e[None, :], C=[-cfg.kd / cfg.tf], D=(cfg.kp + cfg.kd / cfg.tf) * e,
        info={"kp": cfg.kp, "kd": cfg.kd, "tf": cfg.tf},
    )
