"""One fixed linear heave predictor for every sea: ridge least squares pooled over many histories.

For each horizon h_j (steps) the prediction of z[k + h_j] is a fixed linear combination of the latest
``lags`` samples of the heave z and, optionally, of its rate zdot, oldest first,

    zhat[k + h_j | k] = sum_l C[l, j] z[k - lags + 1 + l] + sum_l C[lags + l, j] zdot[k - lags + 1 + l],

with C fitted once, on the windows of every training history together (the same ridge as `ARPredictor`'s,
relative to the Gram matrix's mean diagonal), instead of refitted online per history: the same weights then
serve every sea and heading, so that a network's first layer can hold them (`ahc.agents.fold`). A prediction
at k reads samples up to k only (causal).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view


def _check(lags: int, horizons: Sequence[int]) -> np.ndarray:
    if isinstance(lags, bool) or not isinstance(lags, (int, np.integer)) or lags < 1:
        raise ValueError(f"fixed predictor: lags must be an integer >= 1, got {lags!r}")
    h = np.asarray(horizons)
    if h.ndim != 1 or not len(h) or h.dtype.kind not in "iu" or (h < 1).any():
        raise ValueError(f"fixed predictor: horizons must be integers >= 1 [steps], got {list(horizons)!r}")
    return h.astype(int)


def _windows(z: np.ndarray, rate: np.ndarray | None, lags: int) -> np.ndarray:
    """(B, K - lags + 1, lags or 2 lags) the windows of z (and of rate) ending at every step from lags - 1."""
    parts = [sliding_window_view(np.atleast_2d(np.asarray(x, dtype=np.float64)), lags, axis=1)
             for x in (z, rate) if x is not None]
    if len(parts) == 2 and parts[0].shape != parts[1].shape:
        raise ValueError(f"fixed predictor: the rate's shape {np.shape(rate)} differs from the heave's {np.shape(z)}")
    return np.concatenate(parts, axis=-1)


def fit_fixed_predictor(z: np.ndarray, lags: int, horizons: Sequence[int], ridge: float = 1e-8,
                        stride: int = 1, hold: bool = False, rate: np.ndarray | None = None) -> np.ndarray:
    """(lags, len(horizons)) coefficients C from the (B, K) heave histories z [m], (2 lags, ...) with their (B, K)
    rates [m/s]: every window of every row whose target at the largest horizon exists (every ``stride``-th one),
    in one ridge least-squares solve; ridge in (0, 1]. ``hold``: per horizon the heave's weights sum to one and
    the rate's to zero (equality-constrained least squares), so that a constant history predicts that constant, as
    `ARPredictor` holds before its first fit. Waves carry no mean, so the unconstrained fit leaves that gain free
    (-1.7 at 5 s ahead from 64 heave samples), and a history still filling, padded with its first sample, is then
    predicted to move (docs/prediction.md)."""
    h = _check(lags, horizons)
    if not (isinstance(ridge, float | int) and math.isfinite(ridge) and 0 < ridge <= 1):
        raise ValueError(f"fixed predictor: ridge must be a number in (0, 1], got {ridge!r}")
    z = np.atleast_2d(np.asarray(z, dtype=np.float64))
    n = z.shape[1] - lags + 1 - h.max()  # windows ending at k = lags-1 .. K-1-max(h)
    if n < lags:
        raise ValueError(f"fixed predictor: histories of {z.shape[1]} samples give {max(n, 0)} windows of {lags} "
                         f"lags with a target {h.max()} steps ahead; at least {lags} are needed")
    windows = _windows(z, rate, lags)[:, :n:stride]
    ends = np.arange(lags - 1, lags - 1 + n, stride)
    x = windows.reshape(-1, windows.shape[-1])
    y = z[:, ends[:, None] + h].reshape(-1, len(h))
    width = x.shape[1]
    gram = x.T @ x
    gram += ridge * np.trace(gram) / width * np.eye(width)
    c = np.linalg.solve(gram, x.T @ y)
    if hold:  # min |X c - y|^2 subject to A^T c = b, per column: c + G^-1 A (A^T G^-1 A)^-1 (b - A^T c)
        a = np.zeros((width, width // lags))
        for i in range(a.shape[1]):
            a[i * lags:(i + 1) * lags, i] = 1.0
        b = np.zeros((a.shape[1], 1))
        b[0] = 1.0  # the heave's weights sum to one, the rate's to zero
        ga = np.linalg.solve(gram, a)
        c += ga @ np.linalg.solve(a.T @ ga, b - a.T @ c)
    return c


def fixed_prediction(z: np.ndarray, coefficients: np.ndarray, rate: np.ndarray | None = None) -> np.ndarray:
    """(B, K, H) predictions at every step of the (B, K) histories z (and their rates, for coefficients fitted with
    them); before ``lags`` samples exist, the first sample stands for the missing older ones (as `CatFrames`'
    padding "same" does)."""
    lags = coefficients.shape[0] // (1 if rate is None else 2)

    def padded(x):
        x = np.atleast_2d(np.asarray(x, dtype=np.float64))
        return np.concatenate([np.repeat(x[:, :1], lags - 1, axis=1), x], axis=1)

    return _windows(padded(z), None if rate is None else padded(rate), lags) @ coefficients


def fixed_prediction_error(z: np.ndarray, coefficients: np.ndarray, horizons: Sequence[int],
                           start: int = 0, rate: np.ndarray | None = None) -> np.ndarray:
    """(H,) normalised RMS error rms(zhat[k + h_j | k] - z[k + h_j]) / rms(z[k + h_j]) over the rows of z, at the
    steps k >= start whose target exists."""
    h = _check(coefficients.shape[0] // (1 if rate is None else 2), horizons)
    if coefficients.shape[1] != len(h):
        raise ValueError(f"fixed predictor: {coefficients.shape[1]} coefficient columns for {len(h)} horizons")
    z = np.atleast_2d(np.asarray(z, dtype=np.float64))
    pred = fixed_prediction(z, coefficients, rate)
    err = np.empty(len(h))
    for j, hj in enumerate(h):
        truth = z[:, start + hj:]
        err[j] = np.sqrt(((pred[:, start:z.shape[1] - hj, j] - truth) ** 2).mean() / (truth ** 2).mean())
    return err
