"""Recorded heave onto the record grid t0 + k dt, with its gaps found, refused or filled.

Rows are valid when their heave value is present and finite. A *gap* lies between two consecutive valid
rows that are separated by missing values, or (timed logs) by more than JITTER * dt = 1.5 dt: timestamps
up to a quarter step off their slot are ordinary sampling. A gap's length is the time between the valid
rows around it less one step (dt for a fixed-step file, where it is the missing samples times dt; the
log's median step for a timed one). The samples filled are the grid times strictly inside gaps.

Timed logs are resampled by linear interpolation onto t0 + k dt, k = 0 .. floor((t_end - t0) / dt), from
the first valid row's time t0 to the last's t_end. A sample between log times h apart errs by at most
max|z''| h^2 / 8: a omega^2 h^2 / 8 for a sine of amplitude a and frequency omega (0.08 % of a at 0.8 rad/s
and h = 0.1 s); a log already on the grid is reproduced exactly. There is no anti-alias filter: a log
finer than dt is point-sampled. Fixed-step files are the grid themselves.
"""

from __future__ import annotations

import numpy as np

from ahc.ocean.heave_table import HeaveColumns

GAP_MODES = ("error", "interpolate")
JITTER = 1.5  # a time step longer than JITTER * dt between valid rows is a gap


def heave_on_grid(cols: HeaveColumns, dt: float, gaps: str, max_gap_s: float) -> tuple[np.ndarray, int, int]:
    """(heave on t0 + k dt in file units, samples filled, gaps filled). gaps='error': any gap is an error
    naming its first row; 'interpolate': gaps up to max_gap_s [s] long are filled linearly, longer ones
    and missing values at either end are errors. Duplicate or backwards times are always errors."""
    z, where = cols.z, cols.where
    t = np.arange(z.size) * dt if cols.t is None else cols.t
    back = np.flatnonzero(np.diff(t) <= 0)
    if back.size:
        i = back[0] + 1
        raise ValueError(f"{where(i)}: time {t[i] - t[i - 1]:+.6g} s after the previous row's: duplicate or "
                         "backwards (heave.time_column must increase strictly)")
    valid = np.flatnonzero(np.isfinite(z))
    if valid.size < 2:
        raise ValueError(f"{where(0)}: needs >= 2 heave values, found {valid.size} (the rest missing)")
    a, b = valid[:-1], valid[1:]
    late = (b - a == 1) & (t[b] - t[a] > JITTER * dt)
    gap = (b - a > 1) | late
    if gaps == "error":
        bad = [(i, "missing heave value") for i in np.flatnonzero(~np.isfinite(z))[:1]]
        bad += [(i, f"{t[i] - t[i - 1]:.6g} s after the previous row, more than {JITTER:g} heave.dt = "
                    f"{JITTER * dt:.6g} s (a log sampled more coarsely needs heave.dt set to its step)")
                for i in b[late][:1]]
        if bad:
            i, what = min(bad)
            raise ValueError(f"{where(i)}: {what}: a gap (heave.gaps=error; heave.gaps=interpolate fills gaps up "
                             "to heave.max_gap_s)")
    else:
        if valid[0] or valid[-1] < z.size - 1:
            i = 0 if valid[0] else valid[-1] + 1
            raise ValueError(f"{where(i)}: missing heave value at the {'start' if i == 0 else 'end'} of the "
                             "record: nothing on that side to interpolate from (heave.gaps=interpolate)")
        length = (b - a - 1) * dt if cols.t is None else t[b] - t[a] - np.median(np.diff(t))
        long = np.flatnonzero(gap & (length > max_gap_s * (1 + 1e-9)))
        if long.size:
            g = long[0]
            raise ValueError(f"{where(a[g] + 1 if b[g] - a[g] > 1 else b[g])}: a gap of {length[g]:.6g} s, "
                             f"longer than heave.max_gap_s = {max_gap_s:g} s (heave.gaps=interpolate)")
    if cols.t is None:
        grid = z.copy()
        missing = ~np.isfinite(z)
        grid[missing] = np.interp(t[missing], t[valid], z[valid])
        return grid, int(missing.sum()), int(gap.sum())
    t0, t1 = t[valid[0]], t[valid[-1]]
    tau = t0 + np.arange(int(np.floor((t1 - t0) / dt + 1e-9)) + 1) * dt
    if tau.size < 2:
        raise ValueError(f"{where(valid[0])}: the log spans {t1 - t0:.6g} s, less than one heave.dt = {dt:g} s")
    tol = 1e-6 * dt  # a grid time this close to a valid row's is that row's, not a filled one
    inside = np.searchsorted(tau, t[b[gap]] - tol, "left") - np.searchsorted(tau, t[a[gap]] + tol, "right")
    return np.interp(tau, t[valid], z[valid]), int(inside.sum()), int(gap.sum())

