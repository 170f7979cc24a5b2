"""Rerun recordings (.rrd) of evaluation traces: time histories of several runs on one time grid.

Each run label (e.g. ``"moderate/seed_0"``) and signal becomes the entity ``/<run label>/<signal>``,
logged column-wise (``send_columns``) as ``rr.Scalars`` on the duration timeline ``sim_time`` [s].
The file also holds a default blueprint: one row of time-series views per signal group, one view per
sea state (the first part of the run label) in each row, seeds overlaid, time axes linked.
See docs/traces.md.
"""

from __future__ import annotations

import math
import re
import uuid
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import rerun as rr
import rerun.blueprint as rrb
import torch

from ahc.config_keys import is_number
from ahc.runinfo import atomic_path

SIGNALS = (
    "z_winch", "z_w", "compensated", "reference", "u_p", "x_p", "pressure", "reward", "noise_z", "noise_zdot",
    "disturbance", "z_estimated",
)

#: Unit of each signal ("-": dimensionless).
UNITS = dict(zip(SIGNALS, ("m", "m", "m", "m", "-", "-", "MPa", "-", "m", "m/s", "m/s^2", "m")))

#: Blueprint rows: view name -> the signals it plots.
VIEWS = {
    "heave": ("z_winch", "z_w", "compensated", "reference", "z_estimated"),
    "control": ("u_p", "x_p"),
    "pressure": ("pressure",),
    "reward": ("reward",),
    "noise & disturbance": ("noise_z", "noise_zdot", "disturbance"),
}

TIMELINE = "sim_time"
TIME_KEY = "__time__"
_SCALARS = "Scalars:scalars"
_LABEL_PART = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.\-]*")


@dataclass(frozen=True)
class TraceSelection:
    """The ``traces`` keys: which samples of the record grid go to traces.rrd.

    enabled: write traces.rrd at all. rate_hz: samples kept per second (null: every record step; else
    a rate that divides the record rate 1 / dt: every (1 / (rate_hz dt))-th sample is kept, counted from
    t = 0, no filtering). window_s: null (the whole history) or a list of [start, end] windows [s], a
    negative time counting back from the history's end and an end of null meaning the end, so
    [[0, 600], [-600, null]] keeps the first and the last 600 s (their union where they overlap).
    """

    enabled: bool = True
    rate_hz: float | None = None
    window_s: tuple[tuple[float, float | None], ...] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.enabled, bool):
            raise ValueError(f"traces.enabled must be true or false, got {self.enabled!r}")
        if self.rate_hz is not None and not (is_number(self.rate_hz) and math.isfinite(self.rate_hz)
                                             and self.rate_hz > 0):
            raise ValueError(f"traces.rate_hz must be null or a finite number > 0 Hz, got {self.rate_hz!r}")
        if self.window_s is None:
            return
        windows = self.window_s
        if not (isinstance(windows, (list, tuple)) and windows):
            raise ValueError(f"traces.window_s must be null or a non-empty list of [start, end] s, got {windows!r}")
        for i, w in enumerate(windows):
            if not (isinstance(w, (list, tuple)) and len(w) == 2 and is_number(w[0]) and math.isfinite(w[0])
                    and (w[1] is None or (is_number(w[1]) and math.isfinite(w[1])))):
                raise ValueError(f"traces.window_s[{i}] must be [start, end] with finite start and end [s] "
                                 f"(end may be null: the end of the history), got {w!r}")
        object.__setattr__(self, "window_s", tuple((float(a), None if b is None else float(b)) for a, b in windows))

    def indices(self, time_s: np.ndarray) -> np.ndarray:
        """Indices of the kept samples of ``time_s`` (k dt [s], k = 0..K-1); raises naming the key if a
        window lies outside the history or the rate does not divide the record rate."""
        t = _time_axis(time_s)
        keep = np.ones(len(t), dtype=bool)
        if self.rate_hz is not None:
            dt = float(t[1] - t[0]) if len(t) > 1 else math.inf
            stride = 1.0 / (self.rate_hz * dt)
            if not (round(stride) >= 1 and abs(stride - round(stride)) <= 1e-9 * stride):
                raise ValueError(f"traces.rate_hz = {self.rate_hz:g} Hz must divide the record rate "
                                 f"{1 / dt:g} Hz (1 / the record step {dt:g} s)")
            keep &= np.arange(len(t)) % round(stride) == 0
        if self.window_s is not None:
            end, tol = float(t[-1]), 1e-9 * max(1.0, float(t[-1]))
            inside = np.zeros(len(t), dtype=bool)
            for i, (a, b) in enumerate(self.window_s):
                lo = a + end if a < 0 else a
                hi = end if b is None else (b + end if b < 0 else b)
                if not (-tol <= lo < hi <= end + tol):
                    raise ValueError(f"traces.window_s[{i}] = [{a:g}, {b}] is [{lo:g}, {hi:g}] s, which must lie "
                                     f"within the history [0, {end:g}] s with start < end")
                inside |= (t >= lo - tol) & (t <= hi + tol)
            keep &= inside
        index = np.flatnonzero(keep)
        if index.size == 0:
            raise ValueError(f"traces: no sample kept with rate_hz={self.rate_hz} and window_s={self.window_s}")
        return index


def write_traces(
    path: str | Path,
    time_s: np.ndarray,
    traces: Mapping[str, Mapping[str, np.ndarray]],
    application_id: str = "ahc",
    recording_name: str | None = None,
) -> Path:
    """Write traces to the .rrd file `path` (atomically: a temporary file in the same folder, then renamed).

    time_s: (K,) sample times [s], finite and increasing. traces: {run label: {signal: (K,) values}},
    values as numpy arrays (any float dtype) or torch tensors, in the units of `UNITS`; NaN allowed.
    Run labels are '/'-separated parts of letters, digits, '_', '.', '-' (e.g. 'moderate/seed_0').
    recording_name: the name the viewer shows (default: the file's stem). Returns the path.
    """
    path = Path(path)
    time_s = _time_axis(time_s)
    _check_traces(traces, len(time_s))
    rec = rr.RecordingStream(application_id, recording_id=uuid.uuid4())
    if not rec.is_enabled():
        raise RuntimeError("Rerun logging is disabled (environment variable RERUN=off)")
    with atomic_path(path) as tmp:
        _record(rec, tmp, time_s, traces, recording_name or path.stem)
    return path


def read_traces(path: str | Path) -> dict[str, dict[str, np.ndarray]]:
    """Read a .rrd written by `write_traces`: {run label: {signal: (K,) float64, '__time__': (K,) times [s]}}."""
    columns: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for chunk in rr.chunk.RrdReader(path).stream():
        if chunk.is_static or TIMELINE not in chunk.timeline_names:
            continue
        batch = chunk.to_record_batch()
        if _SCALARS in batch.schema.names:
            columns.setdefault(chunk.entity_path, []).append(_chunk_columns(batch))
    runs: dict[str, dict[str, np.ndarray]] = {}
    for entity, parts in columns.items():
        label, signal = entity.strip("/").rsplit("/", 1)
        times, values = (np.concatenate(c) for c in zip(*parts))
        order = np.argsort(times, kind="stable")
        run = runs.setdefault(label, {})
        run[signal] = values[order]
        run.setdefault(TIME_KEY, times[order])
    return runs


def _time_axis(time_s) -> np.ndarray:
    """(K,) float64 times [s]; refuses non-1-D, empty, non-finite or non-increasing times."""
    t = _values(time_s)
    if t.ndim != 1 or len(t) == 0:
        raise ValueError(f"time_s must be a non-empty 1-D array, got shape {t.shape}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ValueError("time_s must be finite and strictly increasing")
    return t


def _check_traces(traces: Mapping[str, Mapping[str, np.ndarray]], n_samples: int) -> None:
    """Refuse empty traces, bad run labels, unknown signals and lengths other than (n_samples,)."""
    if not traces:
        raise ValueError("traces is empty: nothing to write")
    for label, signals in traces.items():
        if not all(_LABEL_PART.fullmatch(part) for part in label.split("/")):
            raise ValueError(f"run label {label!r}: '/'-separated parts of letters, digits, '_', '.', '-' expected")
        if not signals:
            raise ValueError(f"run {label!r} has no signals")
        for name, values in signals.items():
            if name not in UNITS:
                raise ValueError(f"run {label!r}: unknown signal {name!r}; known signals: {', '.join(SIGNALS)}")
            if tuple(np.shape(values)) != (n_samples,):
                raise ValueError(
                    f"run {label!r}, signal {name!r}: shape {tuple(np.shape(values))}, time_s has ({n_samples},)"
                )


def _values(x) -> np.ndarray:
    """numpy array or torch tensor -> float64 numpy array."""
    if isinstance(x, torch.Tensor):
        x = x.detach().cpu().numpy()
    return np.asarray(x, dtype=np.float64)


def _record(rec: rr.RecordingStream, tmp: Path, time_s: np.ndarray, traces, name: str) -> None:
    """Blueprint, recording name and traces into the file `tmp`, closed on return or error."""
    try:
        rec.save(tmp, default_blueprint=_blueprint(traces))
        rec.send_recording_name(name)
        _send(rec, time_s, traces)
    finally:
        rec.disconnect()


def _send(rec: rr.RecordingStream, time_s: np.ndarray, traces: Mapping[str, Mapping[str, np.ndarray]]) -> None:
    """One static series name and one Scalars column per entity, on the sim_time timeline (whole ns).

    Flushed after each run, so the SDK buffers one run at a time.
    """
    time = rr.TimeColumn(TIMELINE, duration=np.rint(time_s * 1e9).astype(np.int64).astype("timedelta64[ns]"))
    for label, signals in traces.items():
        for name, values in signals.items():
            entity = f"/{label}/{name}"
            rec.log(entity, rr.SeriesLines(names=_series_name(label, name)), static=True, strict=True)
            rec.send_columns(entity, indexes=[time], columns=rr.Scalars.columns(scalars=_values(values)), strict=True)
        rec.flush()


def _series_name(label: str, signal: str) -> str:
    """Legend entry: 'z_winch [m] seed_0' (the label after its sea state part)."""
    rest = label.partition("/")[2]
    return f"{signal} [{UNITS[signal]}]" + (f" {rest}" if rest else "")


def _blueprint(traces: Mapping[str, Mapping[str, np.ndarray]]) -> rrb.Blueprint:
    """Rows: the VIEWS present; columns: sea states (first label part), each view overlaying that state's runs."""
    groups: dict[str, list[str]] = {}
    for label in traces:
        groups.setdefault(label.split("/")[0], []).append(label)
    rows = []
    for view, view_signals in VIEWS.items():
        views = [
            _view(view if len(groups) == 1 else f"{view}: {group}", traces, labels, view_signals)
            for group, labels in groups.items()
        ]
        views = [v for v in views if v is not None]
        if views:
            rows.append(views[0] if len(groups) == 1 else rrb.Horizontal(*views, name=view))
    return rrb.Blueprint(rrb.Vertical(*rows))


def _view(
    name: str, traces: Mapping[str, Mapping], labels: list[str], view_signals: tuple[str, ...]
) -> rrb.TimeSeriesView | None:
    """A time-series view of `view_signals` of the runs `labels` (None when none is present)."""
    entities = [f"+ /{label}/{s}" for label in labels for s in view_signals if s in traces[label]]
    if not entities:
        return None
    return rrb.TimeSeriesView(name=name, origin="/", contents=entities, axis_x=rrb.TimeAxis(link="LinkToGlobal"))


def _chunk_columns(batch: pa.RecordBatch) -> tuple[np.ndarray, np.ndarray]:
    """(times [s], values) of one Scalars chunk with one scalar per row."""
    times = batch.column(TIMELINE).cast(pa.int64()).to_numpy() / 1e9
    values = batch.column(_SCALARS).flatten().to_numpy(zero_copy_only=False)
    if len(values) != len(times):
        raise ValueError(f"entity {batch.schema.metadata[b'rerun:entity_path'].decode()}: not one scalar per row")
    return times, values.astype(np.float64)


#: Learning-curve columns written by `write_learning_curve` (entity /learning/<column>).
LEARNING_COLUMNS = ("reward", "reward_mean30", "compensation_pct")


def write_learning_curve(path: str | Path, curve, application_id: str = "ahc", validation=None) -> Path:
    """A Rerun recording of a training run's learning curve (a DataFrame with ``episode`` and
    `LEARNING_COLUMNS`): one ``rr.Scalars`` column per entity /learning/<column> on the sequence
    timeline ``episode`` (the paper's Fig. 6: episode reward and its mean over the last 30) and, from
    ``validation`` (validation.csv's rows), the held-out compensation % of every sea state (and heading, and
    plant) as /validation/<sea>[/<heading>deg][/<plant>] on the sequence timeline ``frames``."""
    path = Path(path)
    rec = rr.RecordingStream(application_id, recording_id=uuid.uuid4())
    with atomic_path(path) as tmp:
        try:
            rec.save(tmp)
            rec.send_recording_name(path.stem)
            episodes = np.asarray(curve["episode"], dtype=np.int64)
            for column in LEARNING_COLUMNS:
                values = np.asarray(curve[column], dtype=np.float64)
                rec.send_columns(f"/learning/{column}", indexes=[rr.TimeColumn("episode", sequence=episodes)],
                                 columns=rr.Scalars.columns(scalars=values))
            extra = [k for k in ("heading_deg", "plant") if validation is not None and k in validation]
            for key, rows in ([] if validation is None else validation.groupby(["sea_state", *extra])):
                key = dict(zip(["sea_state", *extra], key if isinstance(key, tuple) else (key,)))
                parts = [key["sea_state"], *([f"{key['heading_deg']:g}deg"] if "heading_deg" in key else []),
                         *([str(key["plant"])] if "plant" in key else [])]
                entity = "/validation/" + "/".join(parts)
                rows = rows.groupby("frames")["compensation_pct"].mean()
                rec.send_columns(entity, indexes=[rr.TimeColumn("frames", sequence=rows.index.to_numpy(np.int64))],
                                 columns=rr.Scalars.columns(scalars=rows.to_numpy(np.float64)))
        finally:
            rec.disconnect()
    return path
