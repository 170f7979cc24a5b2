"""The Wiener heave estimator: the best causal linear filter of the heave and its rate from their noisy
measurement, on the measured spectrum and the noise's data sheet, with the noise band's sharp edges.

At each fit (`EstimatorConfig.fit_indices`, as the Kalman filter's) the heave's density is the Welch
density of the measured heave on the latest fit_window_s less the noise's flat band, clipped at 0, and 0
from the band's lower edge up (the waves lie below the noise). Before the first fit it is the wave model's
prior (`WaveModel.prior_intensities`). The weights are `ahc.estimation.floor.wiener_weights` over
memory_s of samples tap_step_s apart (a whole number of sensor samples), on the noise plus the Kalman
filter's white floor (`WHITE_FLOOR` of its density), and run as FIR filters on both channels (FFT): the
estimate at t_k uses the samples up to t_k only (before t = 0 the measurement counts as 0).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import fft, signal

from ahc.estimation.config import EstimatorConfig
from ahc.estimation.floor import HeaveSpectrum, wiener_weights
from ahc.estimation.kalman import FIT_STEP_S, WHITE_FLOOR
from ahc.estimation.measurement import checked_measurement
from ahc.estimation.wave_model import WaveModel
from ahc.signals import FlatSpectrum

#: The heave's density grid [rad/s] points from 0 to the noise band's lower edge.
SPECTRUM_POINTS = 2001


class WienerHeaveEstimator:
    """The heave and rate [m, m/s] from their measurement at dt [s] under a flat noise of density
    noise_density [unit^2 s/rad] on noise_band [rad/s]."""

    def __init__(self, cfg: EstimatorConfig, dt: float, noise_density: float, noise_band: tuple[float, float]):
        self.cfg, self.dt = cfg, float(dt)
        self.noise = FlatSpectrum(noise_density, *noise_band)
        self.taps = max(1, round(cfg.tap_step_s / dt))
        self.step = self.taps * self.dt
        if math.pi / self.step < noise_band[1]:
            raise ValueError(f"estimator.tap_step_s = {cfg.tap_step_s:g} s gives taps {self.step:g} s apart, whose "
                             f"Nyquist frequency {math.pi / self.step:.3g} rad/s is below the noise band's upper "
                             f"edge {noise_band[1]:g} rad/s: use at most {math.pi / noise_band[1]:.3g} s")
        self.omega = np.linspace(0.0, noise_band[0], SPECTRUM_POINTS)
        self.fit_stride = max(1, int(FIT_STEP_S / dt + 1e-9))
        model = WaveModel.build(cfg)
        self.prior = HeaveSpectrum(self.omega, model.mode_psd(self.omega) @ model.prior_intensities())

    def spectrum(self, heave: np.ndarray, dt: float) -> HeaveSpectrum:
        """The heave's density from measured samples at dt [s]: Welch less the noise, clipped, 0 in and
        above the noise band."""
        nper = min(len(heave), max(8, round(self.cfg.segment_s / dt)))
        f, p = signal.welch(heave, fs=1.0 / dt, nperseg=nper)
        omega, density = 2 * np.pi * f, p / (2 * np.pi)
        density = np.maximum(density - self.noise.density_at(omega), 0.0)
        return HeaveSpectrum(self.omega, np.interp(self.omega, omega, density, right=0.0))

    def weights(self, heave: HeaveSpectrum) -> tuple[np.ndarray, np.ndarray]:
        """(w_z, w_zdot) (2, L) each: the taps on the heave and on the rate channel, newest first."""
        w_z, w_zdot, _ = wiener_weights(heave, self.noise, self.step, self.cfg.memory_s,
                                        white=WHITE_FLOOR * self.noise.density)
        return w_z.reshape(2, -1), w_zdot.reshape(2, -1)

    def run(self, z: np.ndarray, zdot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(z_hat, zdot_hat) (B, K) from the measured heave z [m] and rate zdot [m/s] (B, K): at t_k from
        the samples up to t_k only."""
        z, zdot = checked_measurement(z, zdot)
        b, k = z.shape
        out = np.zeros((2, b, k))
        prior = self.weights(self.prior)
        window = round(self.cfg.fit_window_s / self.dt)
        for row in range(b):
            y = (z[row], zdot[row])
            for k0, k1 in self.cfg.fit_spans(self.dt, k):
                if k0 == 0:
                    taps = prior
                else:
                    past = z[row, max(0, k0 - window):k0 + 1][::-self.fit_stride][::-1]
                    taps = self.weights(self.spectrum(past, self.dt * self.fit_stride))
                lo = max(0, k0 - (taps[0].shape[1] - 1) * self.taps)  # the samples the span's first output needs
                kernels = np.zeros((2, 2, (taps[0].shape[1] - 1) * self.taps + 1))
                kernels[..., ::self.taps] = np.stack(taps)
                out[:, row, k0:k1] = _fir(np.stack([y[0][lo:k1], y[1][lo:k1]]), kernels)[:, k0 - lo:]
        return out[0], out[1]


def _fir(y: np.ndarray, kernels: np.ndarray) -> np.ndarray:
    """(2, n): output t = sum over channels c of kernels[t, c] convolved with y[c] ((2, n), causal, the first
    n samples), by one FFT of each channel and each output (the four filters share them)."""
    n = y.shape[1]
    nfft = fft.next_fast_len(n + kernels.shape[-1] - 1, real=True)
    spectrum = np.einsum("tcf,cf->tf", fft.rfft(kernels, nfft), fft.rfft(y, nfft))
    return fft.irfft(spectrum, nfft)[:, :n]
