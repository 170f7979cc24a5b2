"""Classical controllers in one discrete-time form: a saturated linear law with one switching term.

At each control step t_k = k dt the law reads the measurement vector y_k (`MEASUREMENTS`) and its state s_k:

    v_k     = C s_k + D y_k + u0 + g sat((c_s s_k + d_s y_k) / phi)     (sat: clip to [-1, 1])
    u_k     = clip(v_k, -u_max, u_max)                                   (the applied u_p, held over the step)
    s_{k+1} = A s_k + B y_k + F u_k + b0

PD, feedforward + feedback and LQI are linear (g = 0); sliding-mode control uses the boundary-layer
switching term. One description serves both executors: the TorchRL policy (`ahc.controllers.policy`)
and the compiled closed-loop kernel of the evaluation (`ahc.evaluation.fast_loop`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: The measurement vector y: the env's observation [z_w - r, zdot_w - rdot, z_winch, zdot_winch]
#: (z_w, zdot_w with measurement noise), its reference [r, rdot] (the commanded payload offset
#: [m] and its rate [m/s]), and the winch's own sensors [x_p (-), dp (MPa)] (noise-free).
MEASUREMENTS = ("z_w_rel", "zdot_w_rel", "z_winch", "zdot_winch", "r", "rdot", "x_p", "dp")
M = len(MEASUREMENTS)


def row(**weights: float) -> np.ndarray:
    """The (M,) row of a linear combination of measurements, e.g. row(z_winch=1.0, r=-1.0)."""
    out = np.zeros(M)
    for name, weight in weights.items():
        out[MEASUREMENTS.index(name)] = weight
    return out


def error_row() -> np.ndarray:
    """y -> e = r - (z_w + z_winch) [m]: the paper's e(t) (eq. 28) about the reference."""
    return row(z_w_rel=-1.0, z_winch=-1.0)


def error_rate_row() -> np.ndarray:
    """y -> de/dt = rdot - (zdot_w + zdot_winch) [m/s]."""
    return row(zdot_w_rel=-1.0, zdot_winch=-1.0)


@dataclass(frozen=True)
class LinearLaw:
    """A controller in the form of the module docstring, at the step dt [s] with |u_p| <= u_max.

    A (n, n), B (n, M), F (n,), b0 (n,), C (n,), D (M,), u0; switching term: c_s (n,), d_s (M,),
    gain g, boundary-layer width phi (> 0). n = 0 is a static law.
    """

    name: str
    dt: float
    u_max: float
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    F: np.ndarray | None = None
    b0: np.ndarray | None = None
    u0: float = 0.0
    switch_state: np.ndarray | None = None
    switch_meas: np.ndarray | None = None
    switch_gain: float = 0.0
    switch_width: float = 1.0
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        for key in ("dt", "u_max", "switch_width"):
            v = getattr(self, key)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{self.name}: {key} must be a finite number > 0, got {v!r}")
        A = np.atleast_2d(np.asarray(self.A, dtype=np.float64))
        n = 0 if A.size == 0 else A.shape[0]
        A = A.reshape(n, n)

        def vec(v, size, key):
            v = np.zeros(size) if v is None else np.asarray(v, dtype=np.float64).reshape(-1)
            if v.shape != (size,):
                raise ValueError(f"{self.name}: {key} must have {size} entries, got shape {v.shape}")
            return v

        B = np.asarray(self.B, dtype=np.float64).reshape(n, M)
        values = dict(
            A=A, B=B, C=vec(self.C, n, "C"), D=vec(self.D, M, "D"), F=vec(self.F, n, "F"),
            b0=vec(self.b0, n, "b0"), switch_state=vec(self.switch_state, n, "switch_state"),
            switch_meas=vec(self.switch_meas, M, "switch_meas"),
        )
        for key, v in values.items():
            if not np.isfinite(v).all():
                raise ValueError(f"{self.name}: {key} contains NaN or inf")
            object.__setattr__(self, key, v)
        for key in ("u0", "switch_gain"):
            if not math.isfinite(getattr(self, key)):
                raise ValueError(f"{self.name}: {key} must be finite, got {getattr(self, key)!r}")

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    def step(self, s: np.ndarray, y: np.ndarray) -> tuple[float, np.ndarray]:
        """One step of the law for one env in plain numpy: (u_k, s_{k+1}); the reference semantics."""
        sw = np.clip((self.switch_state @ s + self.switch_meas @ y) / self.switch_width, -1.0, 1.0)
        v = self.C @ s + self.D @ y + self.u0 + self.switch_gain * sw
        u = float(np.clip(v, -self.u_max, self.u_max))
        return u, self.A @ s + self.B @ y + self.F * u + self.b0
