"""Sliding-mode control with a boundary layer, designed on the reduced winch model.

Reduced model: rope speed zdot_w = v_max x_p (the hydraulics are fast: poles at -12.5 +- 41.4j rad/s)
and T_w x_p' = u - x_p, so the regulated motion eps = z_w + z_winch - r obeys
eps'' = v_max (u - x_p) / T_w + w' with the unknown w' = zddot_winch - rddot. Sliding variable
sigma = eps' + lambda eps (measured: rates from the sensors, x_p from the swash-angle sensor):

    u = x_p - (T_w / v_max) (lambda eps' + k sat(sigma / phi))

reaches sigma = 0 while k > |w'| (the heave acceleration, up to ~3 m/s^2 in the very rough sea), and
on it eps decays at the rate lambda. The boundary layer phi [m/s] trades chattering for accuracy.
"""

from __future__ import annotations

from dataclasses import dataclass

from ahc.controllers._checks import check_tuning
from ahc.controllers.law import LinearLaw, error_rate_row, error_row, row
from ahc.winch import WinchParams


@dataclass(frozen=True)
class SlidingModeConfig:
    """lam [1/s] surface slope, k [m/s^2] switching gain, phi [m/s] boundary layer, dt [s], u_max."""

    lam: float = 2.0
    k: float = 1.0
    phi: float = 0.05
    dt: float = 0.01
    u_max: float = 10.0

    def __post_init__(self) -> None:
        check_tuning(self, ("lam", "phi", "dt", "u_max"), ("k",))


def sliding_mode_law(cfg: SlidingModeConfig = SlidingModeConfig(), winch: WinchParams = WinchParams()) -> LinearLaw:
    gain = winch.T_w / winch.max_rope_speed
    eps, eps_rate = -error_row(), -error_rate_row()
    return LinearLaw(
        name="sliding_mode", dt=cfg.dt, u_max=cfg.u_max,
        A=[], B=[], C=[], D=row(x_p=1.0) - gain * cfg.lam * eps_rate,
        switch_meas=eps_rate + cfg.lam * eps, switch_gain=-gain * cfg.k, switch_width=cfg.phi,
        info={"lam": cfg.lam, "k": cfg.k, "phi": cfg.phi},
    )
