"""Metrics on time histories (..., K): K samples on the last axis, one value per leading index.

Inputs are numpy arrays or torch tensors; results are floats for a single history (1-D input), else
numpy arrays of the leading shape. RMS is the root mean square about zero (not the standard deviation).
"""

from __future__ import annotations

import math

import numpy as np
import torch
from scipy.signal import welch

#: Default Welch segment: 4096 samples (409.6 s at dt = 0.1 s, resolution 2 pi/409.6 = 0.0153 rad/s;
#: 47 half-overlapping segments in the paper's 10000 s history).
PSD_NPERSEG = 4096


def _array(x) -> np.ndarray:
    if isinstance(x, torch.Tensor):
        x = x.detach().cpu().numpy()
    return np.asarray(x, dtype=np.float64)


def _result(v: np.ndarray):
    return float(v) if np.ndim(v) == 0 else v


def rms(x):
    """sqrt(mean(x^2)) over the samples, in the unit of x."""
    x = _array(x)
    return _result(np.sqrt(np.mean(x**2, axis=-1)))


def max_abs(x):
    """max |x| over the samples, in the unit of x."""
    return _result(np.max(np.abs(_array(x)), axis=-1))


def heave_compensation_pct(uncompensated, compensated):
    """Paper section 5.1: 100 (RMS(uncompensated) - RMS(compensated)) / RMS(uncompensated) [%].

    uncompensated: the net heave at the winch z_winch; compensated: z_w + z_winch (same unit, e.g. m).
    """
    ref, out = _array(rms(uncompensated)), _array(rms(compensated))
    if np.any(ref == 0):
        raise ValueError("heave_compensation_pct: the uncompensated heave has zero RMS")
    return _result(100 * (ref - out) / ref)


def psd(x, dt: float, nperseg: int = PSD_NPERSEG) -> tuple[np.ndarray, np.ndarray]:
    """Welch estimate (Hann window, half overlap, mean removed per segment) -> (omega [rad/s], S [unit^2 s/rad]).

    One-sided in rad/s, the convention of the wave spectra: sum(S) * d_omega is the variance of x.
    dt [s]; nperseg is capped at the record length; the resolution is d_omega = 2 pi/(nperseg dt).
    """
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"psd: dt must be a finite number > 0 s, got {dt!r}")
    x = _array(x)
    f, s = welch(x, fs=1 / dt, nperseg=min(nperseg, x.shape[-1]), axis=-1)
    return 2 * np.pi * f, s / (2 * np.pi)


def snr_db(signal, noise):
    """Eq. (29): 20 log10(RMS(signal)/RMS(noise)) [dB]."""
    return _result(20 * np.log10(_array(rms(signal)) / _array(rms(noise))))


def saturation_fraction(x_p, limit: float = 1.0, tol: float = 1e-6):
    """Fraction in [0, 1] of samples with |x_p| >= limit - tol (x_p the normalised swash angle, limit x_p_max)."""
    return _result(np.mean(np.abs(_array(x_p)) >= limit - tol, axis=-1))


def rms_control_effort(u):
    """RMS of the control input u_p (normalised swash-angle command, dimensionless)."""
    return rms(u)


def gain_and_timing_error(heave, heave_rate, compensated):
    """(gain error [-], timing error [s]) of the compensating motion m = heave - compensated against the heave:
    the least-squares fit m ~ a z + b zdot over the samples, gain error a - 1 and timing error -b / a, since a motion
    g z(t - tau) is g z - g tau zdot to first order in tau (exact to (omega tau)^2 / 2: 5e-5 at 10 ms and 1 rad/s).
    A positive timing error is a motion that comes late; with a reference, pass compensated - reference. NaN for
    a history whose heave and rate are not independent (a still sea, or a rate not given).

    heave, compensated: z_winch and z_w + z_winch [m]; heave_rate: zdot_winch [m/s], on the same samples."""
    z, zdot, c = _array(heave), _array(heave_rate), _array(compensated)
    m = z - c
    zz, zr, rr = (z * z).sum(-1), (z * zdot).sum(-1), (zdot * zdot).sum(-1)
    mz, mr = (m * z).sum(-1), (m * zdot).sum(-1)
    det = zz * rr - zr * zr
    ok = det > 1e-12 * np.maximum(zz * rr, np.finfo(float).tiny)
    det = np.where(ok, det, np.nan)
    a, b = (mz * rr - mr * zr) / det, (mr * zz - mz * zr) / det
    return _result(a - 1), _result(-b / a)


def tracking_rms_error(actual, reference):
    """RMS(actual - reference), in their unit (e.g. m for a payload offset)."""
    return rms(_array(actual) - _array(reference))
