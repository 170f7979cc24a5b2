"""The noise-aware floor: the least error of any causal estimate of the heave from its noisy measurement.

The measurement, sampled every dt [s] (y at t - latency - j dt, j = 0 .. L - 1, L = memory_s / dt):
y1 = scale z + n1 and y2 = scale zdot + n2, the heave z a stationary Gaussian process of one-sided density
S_z(omega), n1 and n2 independent of it and of each other, each flat at S0 on [lo, hi] (the noise group's
band, with its sharp edges). The best estimate of z(t) from them, linear and so optimal for Gaussian
signals, has the error variance

    e^2 = R_z(0) - r^T R^-1 r,

R the measurements' covariance (block Toeplitz: solved by block Levinson, `ahc.estimation.toeplitz`) and r
their covariance with z(t), from the spectra:
R_z(tau) = int S_z cos(omega tau) d omega, E[z(t) zdot(t + tau)] = -int S_z omega sin(omega tau) d omega,
E[zdot zdot] = int S_z omega^2 cos, R_n(tau) = S0 (sin(hi tau) - sin(lo tau)) / tau. A longer memory or a
finer step can only lower e^2; `noise_floor` reports it where doubling the memory and then halving the
step each move it by less than 0.1 points.

The noise's band has sharp edges, so the measured spectrum has gaps and, without a white floor, the noise
would be predictable from its past in principle and e -> 0 with the memory: the floor needs the white
measurement floor ``white`` [unit^2 s/rad] a real sensor has, depends on it, and bounds a sensor with
that floor only (the estimators assume 1e-3 of the band's density, `ahc.estimation.kalman.WHITE_FLOOR`).
`ahc.estimation.wiener` runs these weights on the measured spectrum.
A controller whose winch follows its estimate at once loses at least e of the heave: compensation at most
100 (1 - e / sigma_z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from ahc.estimation.toeplitz import solve_block_toeplitz
from ahc.ocean.ship_motion import WinchHeaveModel
from ahc.signals import FlatSpectrum

#: The heave's density is integrated up to this [rad/s]; a model is 0 above its RAO table (2 rad/s for the
#: KCS).
OMEGA_MAX = 4.0


@dataclass(frozen=True)
class HeaveSpectrum:
    """The heave's one-sided density [m^2 s/rad] on the grid omega [rad/s] (increasing, from 0 or above)."""

    omega: np.ndarray
    density: np.ndarray

    @classmethod
    def of(cls, model: WinchHeaveModel, omega_max: float = OMEGA_MAX, points: int = 8001) -> HeaveSpectrum:
        """The winch heave's density of a synthetic sea's model on [0, omega_max] [rad/s]."""
        omega = np.linspace(0.0, omega_max, points)
        return cls(omega, model.heave_density(omega))

    def variance(self) -> float:
        """int S_z d omega [m^2]."""
        return float(np.trapezoid(self.density, self.omega))

    def covariances(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(E[z z(+tau)], E[z zdot(+tau)], E[zdot zdot(+tau)]) at lags tau [s] (trapezoidal in omega); on a
        uniform omega grid and evenly spaced lags as one chirp z-transform (the same sums)."""
        w = self.omega
        weight = np.zeros_like(w)  # the trapezoid's weights, times the density
        weight[1:] += 0.5 * np.diff(w)
        weight[:-1] += 0.5 * np.diff(w)
        weight *= self.density
        tau = np.asarray(tau, dtype=np.float64)
        if _uniform(w) and tau.ndim == 1 and tau.size > 1 and _uniform(tau):
            return _chirp_covariances(w, weight, tau)
        out = np.empty((3, tau.size))
        for start in range(0, tau.size, 256):  # in blocks of lags: (256, len(omega)) at a time
            phase = np.outer(tau[start:start + 256], w)
            c = np.cos(phase)
            out[0, start:start + 256] = c @ weight
            out[1, start:start + 256] = -(np.sin(phase) @ (weight * w))
            out[2, start:start + 256] = c @ (weight * w * w)
        return out[0], out[1], out[2]


def _uniform(x: np.ndarray) -> bool:
    """Evenly spaced, to rounding."""
    d = np.diff(x)
    return x.size > 1 and bool(np.all(np.abs(d - d[0]) <= 1e-9 * abs(d[0])))


def _chirp_covariances(w: np.ndarray, weight: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, ...]:
    """`HeaveSpectrum.covariances`' sums sum_m weight_m omega_m^p exp(i omega_m tau_j), omega_m = w0 + m dw
    and tau_j = t0 + j dtau, as exp(i w0 tau_j) sum_m [weight_m omega_m^p exp(i m dw t0)] e^(i m j dw dtau):
    a chirp z-transform (`scipy.signal.czt`) in O((M + J) log) instead of O(M J)."""
    w0, dw, t0, dtau = w[0], w[1] - w[0], tau[0], tau[1] - tau[0]
    rot = np.exp(1j * np.arange(w.size) * dw * t0)
    x = np.stack([weight, weight * w, weight * w * w]) * rot
    sums = signal.czt(x, m=tau.size, w=np.exp(1j * dw * dtau), a=1.0, axis=-1) * np.exp(1j * w0 * tau)
    return sums[0].real, -sums[1].imag, sums[2].real


def _band_covariance(noise: FlatSpectrum, tau: np.ndarray) -> np.ndarray:
    """R_n(tau) of a flat band, exact: S0 (sin(hi tau) - sin(lo tau)) / tau, S0 (hi - lo) at 0."""
    tau = np.abs(np.asarray(tau, dtype=np.float64))
    lo, hi = noise.omega_min, noise.omega_max
    safe = np.where(tau > 0, tau, 1.0)
    return noise.density * np.where(tau > 0, (np.sin(hi * safe) - np.sin(lo * safe)) / safe, hi - lo)


def wiener_weights(heave: HeaveSpectrum, noise: FlatSpectrum, dt: float, memory_s: float,
                   latency_s: float = 0.0, scale: float = 1.0,
                   white: float = 0.0) -> tuple[np.ndarray, np.ndarray, float]:
    """(w_z, w_zdot, e^2): the weights (2 L,) of the best causal estimates of z(t) and zdot(t), each
    sum_j w[j] y1_j + w[L + j] y2_j over the measurements y at t - latency_s - j dt (j < L = memory_s /
    dt [s]), and the error variance e^2 [m^2] of the first (see the module)."""
    n = max(1, round(memory_s / dt))
    lags = np.arange(n) * dt
    rzz, rzd, rdd = heave.covariances(lags)  # at lags >= 0: R_z, R_dd are even, R_zd odd
    rn = _band_covariance(noise, lags) + np.where(lags == 0, white * math.pi / dt, 0.0)
    # block (i, j) of the measurements' covariance is G(i - j), sample i the earlier: G(d) = [[R_z + R_n,
    # R_zd], [-R_zd, R_dd + R_n]] at d dt >= 0 (E[z_i zdot_j] = R_zd((i - j) dt)), G(-d) = G(d)^T
    g = np.empty((n, 2, 2))
    g[:, 0, 0], g[:, 0, 1] = scale**2 * rzz + rn, scale**2 * rzd
    g[:, 1, 0], g[:, 1, 1] = -scale**2 * rzd, scale**2 * rdd + rn
    # s = latency + j dt: E[z(t) y1_j] = scale R_z(s), E[z(t) y2_j] = scale R_zd(-s) = -scale R_zd(s);
    # E[zdot(t) y1_j] = scale R_zd(s), E[zdot(t) y2_j] = scale R_dd(s)
    target_zz, target_zd, target_dd = (rzz, rzd, rdd) if latency_s == 0 else heave.covariances(latency_s + lags)
    rhs = scale * np.stack([np.stack([target_zz, -target_zd], 1), np.stack([target_zd, target_dd], 1)], -1)
    x = solve_block_toeplitz(g, rhs)  # (n, channel, target)
    w_z, w_zdot = x[:, :, 0].T.reshape(-1), x[:, :, 1].T.reshape(-1)  # [channel 1's n, channel 2's n]
    r_z = rhs[:, :, 0].T.reshape(-1)
    return w_z, w_zdot, float(heave.variance() - r_z @ w_z)


def causal_error_variance(heave: HeaveSpectrum, noise: FlatSpectrum, dt: float, memory_s: float,
                          latency_s: float = 0.0, scale: float = 1.0, white: float = 0.0) -> float:
    """e^2 [m^2]: the least error variance of an estimate of z(t) from the measured heave and rate at dt
    [s] over the last memory_s [s], latency_s [s] late, with a white floor of density ``white``."""
    return wiener_weights(heave, noise, dt, memory_s, latency_s, scale, white)[2]


@dataclass(frozen=True)
class NoiseFloor:
    """floor_pct: 100 (1 - e / sigma_z) [%]; error_m: e [m]; sigma_m: the heave's RMS [m]; dt, memory_s [s]
    the grid it converged on; change: the floor's change [points] from halving dt."""

    floor_pct: float
    error_m: float
    sigma_m: float
    dt: float
    memory_s: float
    change: float


def noise_floor(heave: HeaveSpectrum, noise: FlatSpectrum, white: float, latency_s: float = 0.0,
                scale: float = 1.0, dt: float = 0.1, memory_s: float = 15.0, tol_pct: float = 0.1,
                max_size: int = 1200) -> NoiseFloor:
    """The floor (`NoiseFloor`) with a white measurement floor of density ``white`` [unit^2 s/rad] on both
    channels: memory_s doubled at dt [s] until the floor moves by less than tol_pct points, then checked at
    dt / 2; a ValueError if a channel would need more than max_size samples, or dt / 2 moves it by tol_pct
    or more."""
    sigma = math.sqrt(heave.variance())

    def pct(dt: float, memory_s: float) -> float:
        e2 = causal_error_variance(heave, noise, dt, memory_s, latency_s, scale, white)
        return 100 * (1 - math.sqrt(max(e2, 0.0)) / sigma)

    floor = pct(dt, memory_s)
    while True:
        if round(2 * memory_s / dt) > max_size:
            raise ValueError(f"the noise floor did not converge to {tol_pct:g} points within {max_size} samples "
                             f"a channel (dt {dt:g} s, memory {2 * memory_s:g} s)")
        longer = pct(dt, 2 * memory_s)
        change, memory_s, floor = abs(longer - floor), 2 * memory_s, longer
        if change < tol_pct:
            break
    finer = pct(dt / 2, memory_s)
    if abs(finer - floor) >= tol_pct:
        raise ValueError(f"the noise floor moves by {finer - floor:.3f} points from dt {dt:g} s to {dt / 2:g} s")
    return NoiseFloor(finer, sigma * (1 - finer / 100), sigma, dt / 2, memory_s, finer - floor)
