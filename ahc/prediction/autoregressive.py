"""Causal heave preview: a direct multi-step autoregressive (AR) predictor refitted on a sliding window.

For every horizon h = 1..H steps the prediction of z[k + h] from the latest `order` samples is

    zhat[k + h | k] = sum_j a_j^(h) z[k - j],  j = 0..order-1,

with the H coefficient vectors fitted together by ridge least squares (one normal-equation solve
with H right-hand sides) on the pairs (z[i-order+1..i], z[i+1..i+H]) of the latest `fit_window`
seconds whose targets are all known at the fit time k_f (i + H <= k_f). A fit at k_f serves the
predictions at k_f .. k_f + refit - 1. Before the first fit the last measured value is held, or, with
``startup_order`` q > 0, a predictor of order q is fitted the same way on the samples so far, needing only
15 q rows, and refitted every ``startup_refit_every`` s until the full-order fit takes over.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from numbers import Integral, Real

import numpy as np
import pandas as pd
from numpy.lib.stride_tricks import sliding_window_view

#: Fitting rows a fit needs besides the regressor and target spans: max(MIN_ROWS, 4 * order).
MIN_ROWS = 300
#: Fitting rows per coefficient a startup fit needs (`ARConfig.startup_order`): with 4 per coefficient, order 6
#: predicted a rough sea's first seconds 5 times too large (docs/prediction.md).
STARTUP_ROWS_PER_ORDER = 15


@dataclass(frozen=True)
class ARConfig:
    """Direct AR predictor settings.

    order: past samples per prediction (>= 1); fit_window [s]: span of past data per fit (> 0);
    refit_every [s]: time between fits (> 0); ridge: Tikhonov weight relative to the mean diagonal
    of the Gram matrix, in (0, 1]. The default 1e-8 bounds the condition number of the normal
    equations (<= order / ridge) and biases an exact AR process by ~1e-9; order and fit_window were
    tuned on synthetic seas (docs/prediction.md). startup_order: the order of the fits before the first
    full-order one (0: hold the last value until then; else an integer in [1, order)); startup_refit_every
    [s]: time between those fits (> 0).
    """

    order: int = 128
    fit_window: float = 1200.0
    refit_every: float = 60.0
    ridge: float = 1e-8
    startup_order: int = 0
    startup_refit_every: float = 5.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "order":
                ok, allowed = _integer(value) and value >= 1, "an integer >= 1"
            elif f.name == "startup_order":  # after order, which is valid by then
                ok = _integer(value) and 0 <= value < self.order
                allowed = f"an integer in [0, order = {self.order}) (0: hold the last value before the first fit)"
            elif f.name == "ridge":
                ok, allowed = _real(value) and 0 < value <= 1, "a real number in (0, 1]"
            else:
                ok, allowed = _real(value) and value > 0, "a finite real number > 0 [s]"
            if not ok:
                raise ValueError(f"ARConfig.{f.name} must be {allowed}, got {value!r}")


def _integer(value) -> bool:
    return isinstance(value, Integral) and not isinstance(value, bool)


def _real(value) -> bool:
    return isinstance(value, Real) and not isinstance(value, bool) and math.isfinite(value)


class ARPredictor:
    """Strictly causal preview of `horizon` steps of a signal sampled every dt [s], per batch row."""

    def __init__(self, cfg: ARConfig, horizon: int, dt: float) -> None:
        if not (isinstance(horizon, Integral) and not isinstance(horizon, bool) and horizon >= 1):
            raise ValueError(f"horizon must be an integer >= 1 [steps], got {horizon!r}")
        if not (_real(dt) and dt > 0):
            raise ValueError(f"dt must be a finite real number > 0 [s], got {dt!r}")
        self.cfg, self.horizon, self.dt = cfg, int(horizon), float(dt)
        self.window = round(cfg.fit_window / dt)  # samples per fit
        self.refit = max(1, round(cfg.refit_every / dt))  # steps between fits
        self.min_rows = max(MIN_ROWS, 4 * cfg.order)
        #: the first fit time index: order + horizon + min_rows - 1 samples give min_rows fitting rows
        self.first_fit_index = cfg.order + self.horizon + self.min_rows - 2
        q = cfg.startup_order
        #: the first step whose prediction is fitted (a startup fit's, on STARTUP_ROWS_PER_ORDER q rows, or the
        #: first full fit's)
        startup = q + self.horizon + STARTUP_ROWS_PER_ORDER * q - 2
        self.first_prediction_index = min(self.first_fit_index, startup) if q else self.first_fit_index
        self.startup_refit = max(1, round(cfg.startup_refit_every / dt))
        if self.window < self.first_fit_index + 1:
            raise ValueError(
                f"ARConfig.fit_window = {cfg.fit_window} s holds {self.window} samples, fewer than the "
                f"{self.first_fit_index + 1} (order + horizon + {self.min_rows} - 1) a fit needs"
            )

    def fit_times(self, n_samples: int) -> np.ndarray:
        """The fit time indices of a record of n_samples: first_fit_index, then every refit steps."""
        return np.arange(self.first_fit_index, n_samples, self.refit)

    def coefficients(self, z: np.ndarray, fit_times: np.ndarray, order: int | None = None) -> np.ndarray:
        """(F, order, horizon) coefficients fitted at each of fit_times on z[:k_fit + 1] of one row (K,),
        of the configured order or ``order``. Row j multiplies z[k - order + 1 + j] (the sliding window's
        order, oldest first).

        A fit at k_f takes the rows v_i = z[i-order+1 .. i+horizon] of the samples z[lo .. k_f],
        lo = max(0, k_f - window + 1), as [regressors | targets]: the first `order` rows of their
        Gram matrix, sum_i v_i v_i^T, are [X^T X | X^T Y]. Its entry (a, a + d) is a window sum of
        the lagged products z[t] z[t + d], read off their prefix sums: a fit costs O(order (order +
        horizon)) after O(K (order + horizon)) prefix sums shared by all fits."""
        p = self.cfg.order if order is None else order
        m = p + self.horizon
        lo = np.maximum(0, fit_times - self.window + 1)
        n = (fit_times - lo - m + 2)[:, None]  # rows per fit
        gram = np.empty((len(fit_times), p, m))  # [X^T X | X^T Y]
        for d in range(m):
            prefix = np.concatenate(([0.0], np.cumsum(z[: len(z) - d] * z[d:])))  # sum over u < t
            a = np.arange(min(p, m - d))
            first = lo[:, None] + a  # each entry's first t
            gram[:, a, a + d] = window_sum = prefix[first + n] - prefix[first]
            low = a[: max(0, p - d)]  # and the lower triangle of X^T X
            gram[:, low + d, low] = window_sum[:, : len(low)]
        xtx, xty = gram[:, :, :p], gram[:, :, p:]
        diag = np.arange(p)
        xtx[:, diag, diag] += self.cfg.ridge * np.trace(xtx, axis1=1, axis2=2)[:, None] / p
        return np.linalg.solve(xtx, xty)

    def predict(self, z: np.ndarray) -> np.ndarray:
        """(B, K, horizon) float64 predictions: out[b, k, h-1] of z[b, k+h] from z[b, :k+1] only."""
        z = np.asarray(z, dtype=np.float64)
        if z.ndim != 2 or not np.isfinite(z).all():
            raise ValueError(f"z must be a finite (B, K) array of heave [m], got shape {z.shape}")
        n_rows, k = z.shape
        out = np.empty((n_rows, k, self.horizon))
        hold = min(k, self.first_prediction_index)
        out[:, :hold] = z[:, :hold, None]  # held last value before the first fit
        full = min(k, self.first_fit_index)
        if hold < full:
            startup = np.arange(self.first_prediction_index, full, self.startup_refit)
            self._fill(out, z, self.cfg.startup_order, startup, self.startup_refit, full)
        self._fill(out, z, self.cfg.order, self.fit_times(k), self.refit, k)
        return out

    def _fill(self, out: np.ndarray, z: np.ndarray, order: int, times: np.ndarray, refit: int, end: int) -> None:
        """out[b, k_f : min(end, k_f + refit)] from the fit of ``order`` at each k_f of times, per row b."""
        if not len(times):
            return
        for b in range(z.shape[0]):
            windows = sliding_window_view(z[b], order)  # windows[k - order + 1] = z[k-order+1 .. k]
            for k_fit, coef in zip(times, self.coefficients(z[b], times, order)):
                stop = min(end, k_fit + refit)
                out[b, k_fit:stop] = windows[k_fit - order + 1 : stop - order + 1] @ coef


def prediction_error(
    pred: np.ndarray,
    truth: np.ndarray,
    dt: float,
    start: float = ARConfig.fit_window,
    labels: Sequence | None = None,
) -> pd.DataFrame:
    """Normalised RMS error per batch row and horizon: rms(pred - truth) / rms(truth) over the
    predictions made at t_k >= start [s] whose target z[k + h] exists.

    pred: (B, K, H) from `ARPredictor.predict` (fed measured, possibly noisy, heave); truth: (B, K)
    true heave [m] at dt [s]. The default start, the default fit_window, leaves out the fits on
    a partly filled window. Columns: run (labels[b], or b), horizon_steps, horizon_s, nrmse.
    """
    pred, truth = np.asarray(pred, dtype=np.float64), np.asarray(truth, dtype=np.float64)
    if pred.ndim != 3 or pred.shape[:2] != truth.shape:
        raise ValueError(f"pred must be (B, K, H) and truth (B, K); got {pred.shape} and {truth.shape}")
    n_rows, k, n_h = pred.shape
    k0 = math.ceil(start / dt - 1e-9)
    if not 0 <= k0 < k - n_h:
        raise ValueError(f"start = {start} s leaves no sample to score at horizon {n_h} in {k} samples")
    labels = list(range(n_rows)) if labels is None else list(labels)
    if len(labels) != n_rows:
        raise ValueError(f"{len(labels)} labels for {n_rows} batch rows")
    nrmse = np.empty((n_rows, n_h))
    for h in range(1, n_h + 1):
        target = truth[:, k0 + h :]
        err = pred[:, k0 : k - h, h - 1] - target
        nrmse[:, h - 1] = np.sqrt(np.mean(err**2, axis=1) / np.mean(target**2, axis=1))
    steps = np.arange(1, n_h + 1)
    return pd.DataFrame({
        "run": [label for label in labels for _ in steps], "horizon_steps": np.tile(steps, n_rows),
        "horizon_s": np.tile(np.round(steps * dt, 12), n_rows), "nrmse": nrmse.reshape(-1),
    })
