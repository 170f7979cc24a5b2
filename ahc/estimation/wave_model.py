"""The Kalman estimator's model of what the motion sensor measures: the heave as a bank of damped
oscillators, plus the sensor's band-limited noise on the heave and on its rate.

Continuous time, each part driven by its own white noise (intensity q, one-sided density (q / pi) |H|^2):
- mode i: p_i'' + 2 zeta w_i p_i' + w_i^2 p_i = w_i(t), intensity q_i (fitted, `fit_intensities`);
- the heave z: the modes' sum through a Butterworth low-pass at omega_max (so the rate falls off as fast
  as the heave above the sea's band), and its rate zdot = dz/dt, both read off the state;
- each noise channel: white noise of intensity pi S0 through a Butterworth high-pass at the band's lower
  edge and a first-order low-pass at its upper edge: density about S0 on the band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize, signal
from scipy.linalg import block_diag

from ahc.estimation.config import EstimatorConfig


def _rolloff(cfg: EstimatorConfig) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) of the wave model's analog Butterworth low-pass of rolloff_order at omega_max."""
    return signal.butter(cfg.rolloff_order, cfg.omega_max, "lowpass", analog=True)


def _noise_shape(order: int, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) of the noise's shaping filter: an analog Butterworth high-pass of ``order`` at lo [rad/s]
    times a first-order low-pass at hi [rad/s] (strictly proper)."""
    num, den = signal.butter(order, lo, "highpass", analog=True)
    return np.polymul(num, [hi]), np.polymul(den, [1.0, hi])


@dataclass(frozen=True)
class WaveModel:
    """ac (n, n) the continuous dynamics; mode_input (modes, n) each mode's noise input direction;
    noise_gq (n, n) the noise parts' intensity matrix; c (2, n) the measured channels [heave, rate]
    (signal + noise); signal (2, n) the signal part alone [z, zdot]; omegas [rad/s]; cfg."""

    cfg: EstimatorConfig
    omegas: np.ndarray
    ac: np.ndarray
    mode_input: np.ndarray
    noise_gq: np.ndarray
    c: np.ndarray
    signal: np.ndarray
    noise_density: float
    noise_band: tuple[float, float] | None

    @classmethod
    def build(cls, cfg: EstimatorConfig, noise_density: float = 0.0,
              noise_band: tuple[float, float] | None = None) -> WaveModel:
        """The model of cfg with a noise of density noise_density [unit^2 s/rad] on noise_band [rad/s]."""
        omegas = np.geomspace(cfg.omega_min, cfg.omega_max, cfg.modes)
        n_osc = 2 * cfg.modes
        osc = np.zeros((n_osc, n_osc))
        for i, w in enumerate(omegas):
            osc[2 * i, 2 * i + 1] = 1.0
            osc[2 * i + 1, 2 * i], osc[2 * i + 1, 2 * i + 1] = -w * w, -2 * cfg.damping * w
        af, bf, cf, _ = signal.tf2ss(*_rolloff(cfg))
        n_sig = n_osc + len(af)
        a_sig = np.zeros((n_sig, n_sig))
        a_sig[:n_osc, :n_osc], a_sig[n_osc:, n_osc:] = osc, af
        a_sig[n_osc:, 0:n_osc:2] = bf  # the low-pass is driven by the modes' sum
        z_row = np.concatenate([np.zeros(n_osc), cf[0]])
        zdot_row = z_row @ a_sig  # exact: the low-pass has relative degree >= 1 (C B = 0 from order 2)
        blocks, gq, noise_rows = [a_sig], [np.zeros((n_sig, n_sig))], []
        if noise_density > 0:
            if noise_band is None:
                raise ValueError("a noise density needs its band: estimator.noise_band = [lo, hi] rad/s")
            lo, hi = noise_band
            an, bn, cn, dn = signal.tf2ss(*_noise_shape(cfg.noise_order, lo, hi))
            if abs(dn).max() > 0:
                raise AssertionError("the noise model must be strictly proper")
            for _ in range(2):  # on the heave, on its rate
                blocks.append(an)
                gq.append(np.pi * noise_density * (bn @ bn.T))
                noise_rows.append(cn[0])
        ac = block_diag(*blocks)
        n = len(ac)
        c = np.zeros((2, n))
        c[0, :n_sig], c[1, :n_sig] = z_row, zdot_row
        if noise_rows:
            m = len(noise_rows[0])
            c[0, n_sig:n_sig + m], c[1, n_sig + m:] = noise_rows
        signal_rows = np.zeros((2, n))
        signal_rows[:, :n_sig] = c[:, :n_sig]
        mode_input = np.zeros((cfg.modes, n))
        mode_input[np.arange(cfg.modes), 2 * np.arange(cfg.modes) + 1] = 1.0
        return cls(cfg, omegas, ac, mode_input, block_diag(*gq), c, signal_rows, float(noise_density),
                   noise_band)

    def mode_psd(self, omega: np.ndarray) -> np.ndarray:
        """(len(omega), modes): each mode's one-sided heave density per unit intensity [m^2 s/rad]."""
        omega = np.asarray(omega, dtype=np.float64)
        cfg = self.cfg
        _, lowpass = signal.freqs(*_rolloff(cfg), omega)
        osc = 1.0 / ((self.omegas**2 - omega[:, None] ** 2) + 2j * cfg.damping * self.omegas * omega[:, None])
        return np.abs(lowpass[:, None] * osc) ** 2 / np.pi

    def noise_psd(self, omega: np.ndarray) -> np.ndarray:
        """The noise model's one-sided density [m^2 s/rad] at omega [rad/s] (0 without noise)."""
        omega = np.asarray(omega, dtype=np.float64)
        if self.noise_density == 0:
            return np.zeros_like(omega)
        lo, hi = self.noise_band
        _, h = signal.freqs(*_noise_shape(self.cfg.noise_order, lo, hi), omega)
        return self.noise_density * np.abs(h) ** 2

    def prior_intensities(self) -> np.ndarray:
        """Intensities that give each mode an equal share of prior_rms^2 [m^2]."""
        omega = np.linspace(0.0, 20 * self.cfg.omega_max, 40001)
        per_unit = np.trapezoid(self.mode_psd(omega), omega, axis=0)  # [m^2] per unit intensity
        return self.cfg.prior_rms**2 / self.cfg.modes / per_unit

    def fit_intensities(self, heave: np.ndarray, dt: float) -> np.ndarray:
        """Intensities (modes,) >= 0 whose heave density fits the Welch density of the measured heave
        samples (at dt [s]) less the noise model's, on (0, omega_max], by non-negative least squares.
        Each is at least 1e-6 of the largest, so no mode is switched off."""
        nper = min(len(heave), max(8, round(self.cfg.segment_s / dt)))
        f, p = signal.welch(heave, fs=1.0 / dt, nperseg=nper)
        omega, density = 2 * np.pi * f, p / (2 * np.pi)
        band = (omega > 0) & (omega <= self.cfg.omega_max)
        if band.sum() < 2:
            return self.prior_intensities()
        target = np.maximum(density[band] - self.noise_psd(omega[band]), 0.0)
        q, _ = optimize.nnls(self.mode_psd(omega[band]), target)
        if not np.isfinite(q).all() or q.max() <= 0:
            return self.prior_intensities()
        return np.maximum(q, 1e-6 * q.max())
