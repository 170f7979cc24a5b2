"""Physical parameters of the hydraulic winch (Zinage & Somayajula 2021, Table 2)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from numbers import Real

_NON_NEGATIVE = frozenset({"g", "k_1p", "k_1m"})


def check_param(name: str, value, prefix: str) -> None:
    """Refuse a Table 2 value that is not a finite real number > 0 (>= 0 for g and the leakages),
    naming ``prefix.name`` and what is allowed."""
    allowed = ">= 0" if name in _NON_NEGATIVE else "> 0"
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{prefix}.{name} must be a real number, got {value!r}")
    ok = value >= 0 if name in _NON_NEGATIVE else value > 0
    if not (math.isfinite(value) and ok):
        raise ValueError(f"{prefix}.{name} = {value!r} is out of range: must be finite and {allowed}")


@dataclass(frozen=True)
class WinchParams:
    """Winch parameters in SI units.

    g [m/s^2], K_oil bulk modulus [Pa], V_c line volume [m^3], D_p max pump
    displacement [m^3], D_m motor displacement [m^3], omega_p pump rate (used
    as the number 45, as in the paper, not 2*pi*45), k_1p / k_1m leakage
    constants, T_w swash time constant [s], k gear ratio [-], r drum radius [m],
    eta_m motor efficiency [-], J_w winch inertia [kg m^2], b viscous friction,
    m payload mass [kg], x_p_max swash saturation [-].
    """

    g: float = 9.8
    K_oil: float = 1.8e9
    V_c: float = 2e-3
    D_p: float = 40e-6
    D_m: float = 4e-6
    omega_p: float = 45.0
    k_1p: float = 0.0
    k_1m: float = 0.0
    T_w: float = 1.0
    k: float = 200.0
    r: float = 0.5
    eta_m: float = 0.65
    J_w: float = 150.0
    b: float = 1e4
    m: float = 1000.0
    x_p_max: float = 1.0

    def __post_init__(self) -> None:
        for f in fields(self):
            check_param(f.name, getattr(self, f.name), "WinchParams")

    @property
    def max_rope_speed(self) -> float:
        """Steady rope speed at |x_p| = 1 [m/s]: D_p omega_p r / (D_m k)."""
        return self.D_p * self.omega_p * self.r / (self.D_m * self.k)

    @property
    def gravity_accel(self) -> float:
        """Gravity acceleration of the reeled rope [m/s^2]: r^2 m g / (J_w + m r^2)."""
        return self.r**2 * self.m * self.g / (self.J_w + self.m * self.r**2)

    @property
    def holding_pressure(self) -> float:
        """Pressure difference that holds the payload at rest [Pa]: m g r / (D_m k eta_m)."""
        return self.m * self.g * self.r / (self.D_m * self.k * self.eta_m)
