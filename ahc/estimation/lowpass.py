"""A causal Butterworth low-pass on the measured heave and rate: the plain filter the Kalman estimator is
compared with (it lags the waves by its group delay)."""

from __future__ import annotations

import math

import numpy as np
from scipy import signal


def lowpass(x: np.ndarray, dt: float, cutoff: float, order: int) -> np.ndarray:
    """x (B, K) at dt [s] through a digital Butterworth low-pass of ``order`` at cutoff [rad/s], from rest."""
    nyquist = math.pi / dt
    if cutoff >= nyquist:
        raise ValueError(f"estimator.cutoff = {cutoff} rad/s must be below the Nyquist frequency pi/dt = "
                         f"{nyquist:g} rad/s")
    sos = signal.butter(order, cutoff / nyquist, "lowpass", output="sos")
    return signal.sosfilt(sos, np.asarray(x, dtype=np.float64), axis=-1)
