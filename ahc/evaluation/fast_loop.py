"""Compiled closed loop of the winch and a `LinearLaw` controller (numba), for long batched evaluations.

The same plant as `WinchStepper` (exact ZOH sub-steps, swash clamp per sub-step) and the same law as
`LinearLaw.step`, in float64 and one pass over time: 4 sea states x 10000 s at 100 Hz take 0.17 s
(23 M steps/s; a torch loop of the same law pays tens of microseconds of op dispatch per step,
docs/benchmarks.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from ahc.controllers.law import LinearLaw
from ahc.winch import WinchParams, WinchStepper


@numba.njit(cache=True)
def _run(A, B, C, D, F, b0, u0, cs, ds, g, phi, u_max,
         a, b, Mx, w, e, g_acc, lim, n_sub, u_delay,
         x0, s0, z, zdot_obs, noise, dist, ref):  # pragma: no cover - compiled
    nb, nk = z.shape
    ns, nm = A.shape[0], D.shape[0]
    states = np.empty((nb, nk, 4))
    actions = np.empty((nb, nk))
    y = np.empty(nm)
    x, xn = np.empty(4), np.empty(4)
    s, sn = np.empty(ns), np.empty(ns)
    for i in range(nb):
        x[:] = x0[i]
        s[:] = s0[i]
        for k in range(nk):
            for j in range(4):
                states[i, k, j] = x[j]
            y[0] = x[3] + noise[i, k, 0] - ref[i, k, 0]
            y[1] = x[2] + noise[i, k, 1] - ref[i, k, 1]
            y[2] = z[i, k]
            y[3] = zdot_obs[i, k]
            y[4] = ref[i, k, 0]
            y[5] = ref[i, k, 1]
            y[6] = x[0]
            y[7] = x[1]
            v, sig = u0, 0.0
            for m in range(nm):
                v += D[m] * y[m]
                sig += ds[m] * y[m]
            for m in range(ns):
                v += C[m] * s[m]
                sig += cs[m] * s[m]
            if g != 0.0:
                v += g * min(1.0, max(-1.0, sig / phi))
            u = min(u_max, max(-u_max, v))
            actions[i, k] = u
            for r in range(ns):
                acc = b0[r] + F[r] * u
                for m in range(ns):
                    acc += A[r, m] * s[m]
                for m in range(nm):
                    acc += B[r, m] * y[m]
                sn[r] = acc
            s[:] = sn
            force = g_acc + dist[i, k]
            for j in range(n_sub):
                ua = u
                if u_delay > 0:  # the command the swash follows: issued u_delay sub-steps ago, 0 before the first
                    m = k * n_sub + j - u_delay
                    ua = actions[i, m // n_sub] if m >= 0 else 0.0
                p = min(lim, max(-lim, a * x[0] + b * ua))
                for r in range(1, 4):
                    acc = w[r] * p + e[r] * force
                    for m in range(4):
                        acc += Mx[r, m] * x[m]
                    xn[r] = acc
                xn[0] = p
                x[:] = xn
    return states, actions


@dataclass(frozen=True)
class LoopResult:
    """states (B, K, 4) [x_p, dp (MPa), zdot_w, z_w] at t_k and actions u_p (B, K) held over [t_k, t_k+1)."""

    states: np.ndarray
    actions: np.ndarray


def run_linear_law(
    law: LinearLaw,
    z: np.ndarray,
    zdot_obs: np.ndarray,
    winch: WinchParams = WinchParams(),
    n_substeps: int = 1,
    x0: np.ndarray | None = None,
    noise: np.ndarray | None = None,
    disturbance: np.ndarray | None = None,
    reference: np.ndarray | None = None,
    actuator_delay: int = 0,
) -> LoopResult:
    """Simulate B winches under ``law`` over K steps of law.dt.

    z (B, K) the winch heave the controller sees [m] at t_k; zdot_obs (B, K) the heave rate it sees [m/s];
    n_substeps: plant sub-steps per control step; x0 (B, 4) initial winch states (default: zero);
    noise (B, K, 2) on the measured z_w [m], zdot_w [m/s]; disturbance (B, K) acceleration [m/s^2]
    held over each step; reference (B, K, 2) [r, rdot] [m, m/s]; actuator_delay: sub-steps from a
    command to the swash (`ahc.plant.actuator`). The law's state starts at zero.
    """
    z = np.ascontiguousarray(z, dtype=np.float64)
    if z.ndim != 2:
        raise ValueError(f"z must be (B, K), got shape {z.shape}")
    nb, nk = z.shape

    def arr(v, shape, key):
        v = np.zeros(shape) if v is None else np.ascontiguousarray(v, dtype=np.float64)
        if v.shape != shape:
            raise ValueError(f"{key} must have shape {shape}, got {v.shape}")
        if not np.isfinite(v).all():
            raise ValueError(f"{key} contains NaN or inf")
        return v

    zdot_obs = arr(zdot_obs, (nb, nk), "zdot_obs")
    arr(z, (nb, nk), "z")
    x0 = arr(x0, (nb, 4), "x0")
    noise = arr(noise, (nb, nk, 2), "noise")
    dist = arr(disturbance, (nb, nk), "disturbance")
    ref = arr(reference, (nb, nk, 2), "reference")
    plant = WinchStepper(winch, law.dt, n_substeps).substep_matrices()
    s0 = np.zeros((nb, law.n_states))
    states, actions = _run(
        law.A, law.B, law.C, law.D, law.F, law.b0, float(law.u0), law.switch_state, law.switch_meas,
        float(law.switch_gain), float(law.switch_width), float(law.u_max),
        plant["a"], plant["b"], plant["M"], plant["w"], plant["e"], plant["gravity_accel"],
        plant["x_p_max"], int(n_substeps), int(actuator_delay), x0, s0, z, zdot_obs, noise, dist, ref,
    )
    return LoopResult(states, actions)
