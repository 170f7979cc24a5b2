"""The heave (and time) column of a recorded heave file, CSV or Parquet, with each row's place in the file.

CSV layouts: one value per line (no header), a table whose header line names its columns (a header is
accepted on line 1 only), or the paper's one-row layout (all values on one line, after an optional
line of zeros). Parquet (``.parquet``, ``.pq``): named columns, numeric or text. Missing values (empty,
``nan``, ``NA``, ``N/A``, ``null``, +-inf) come back as NaN for the caller to treat as gaps; any other
non-numeric value is an error naming the file, the line (1-based, as an editor shows it) and its content.
Times are numbers [s] or ISO 8601 timestamps (Parquet: also timestamp and duration types).
"""

from __future__ import annotations

import csv
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

MISSING = frozenset({"", "nan", "na", "n/a", "null"})
PARQUET_SUFFIXES = (".parquet", ".pq")


@dataclass(frozen=True)
class HeaveColumns:
    """Heave values in file units (NaN where missing) and times [s] from the first row's (None: the
    rows are a fixed step apart), one entry per row; where(i) names row i's place for messages."""

    z: np.ndarray
    t: np.ndarray | None
    where: Callable[[int], str]


def read_heave_columns(path: Path, column: str | None, time_column: str | None) -> HeaveColumns:
    """The heave column (heave.column; None: the single one besides heave.time_column) and the time
    column (heave.time_column; None: none) of a CSV or Parquet file."""
    if not path.is_file():
        raise FileNotFoundError(f"heave.path: file not found: {str(path)!r}")
    if path.suffix.lower() in PARQUET_SUFFIXES:
        return _read_parquet(path, column, time_column)
    return _read_csv(path, column, time_column)


def _file(path: Path) -> str:
    return f"heave.path {str(path)!r}"


def _shown(text: str, limit: int = 80) -> str:
    return repr(text if len(text) <= limit else text[: limit - 3] + "...")


def _read_csv(path: Path, column: str | None, time_column: str | None) -> HeaveColumns:
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    while lines and not lines[-1].strip():
        lines.pop()  # trailing blank lines are no rows
    if not lines:
        raise ValueError(f"{_file(path)}: no samples")
    rows = [next(csv.reader([ln])) if '"' in ln else ln.split(",") for ln in lines]
    rows = [[v.strip() for v in r] for r in rows]

    def line(n: int) -> str:  # n: 0-based line index
        return f"{_file(path)}, line {n + 1}: {_shown(lines[n])}"

    if _is_header(rows[0]):
        return _csv_table(path, rows, line, column, time_column)
    for key, name in (("heave.column", column), ("heave.time_column", time_column)):
        if name is not None:
            raise ValueError(f"{key}={name!r}: {str(path)!r} has no header on line 1 naming its columns")
    if all(len(r) == 1 for r in rows):  # one value per line; a blank line is a missing value
        return HeaveColumns(_numbers([r[0] for r in rows], "heave value", line), None, line)
    if len(rows) <= 2 and (len(rows) == 1 or all(_is_zero(v) for v in rows[0])):  # the paper's one-row layout
        n, values = len(rows) - 1, rows[-1]
        return HeaveColumns(_numbers(values, "heave value", lambda i: f"{_file(path)}, line {n + 1}, value {i + 1}: "
                                     f"{_shown(values[i])}"), None, line)
    widths = sorted({len(r) for r in rows})
    raise ValueError(
        f"{_file(path)}: expected one column, one row of samples (after an optional row of zeros), or a "
        f"header on line 1 naming the columns; got rows of {widths} values and line 1 {_shown(lines[0])}"
    )


def _csv_table(path: Path, rows: list[list[str]], line: Callable[[int], str], column: str | None,
               time_column: str | None) -> HeaveColumns:
    names = rows[0]
    column, time_column = _pick(path, names, column, time_column)
    for n in range(1, len(rows)):
        if rows[n] == [""]:
            rows[n] = [""] * len(names)  # a blank line: every value missing
        elif len(rows[n]) != len(names):
            raise ValueError(f"{line(n)}: {len(rows[n])} values, but the header on line 1 names {len(names)}")
    if len(rows) < 2:
        raise ValueError(f"{_file(path)}: no samples after the header on line 1")

    def row(i: int) -> str:  # i: 0-based data row
        return line(i + 1)

    def texts(name: str) -> list[str]:
        j = names.index(name)
        return [r[j] for r in rows[1:]]

    z = _numbers(texts(column), f"heave value (heave.column {column!r})", row)
    t = None if time_column is None else _seconds(texts(time_column), time_column, row)
    return HeaveColumns(z, t, row)


def _read_parquet(path: Path, column: str | None, time_column: str | None) -> HeaveColumns:
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as err:
        raise ValueError(f"{_file(path)}: not a readable Parquet file ({err})") from None
    column, time_column = _pick(path, table.column_names, column, time_column)
    shown = [n for n in (time_column, column) if n is not None]

    def row(i: int) -> str:
        return f"{_file(path)}, row {i + 1}: " + ", ".join(f"{n}={table[n][i].as_py()!r}" for n in shown)

    if table.num_rows == 0:
        raise ValueError(f"{_file(path)}: no samples")
    z = _parquet_numbers(table[column], column, "heave.column", f"heave value (heave.column {column!r})", row)
    t = None if time_column is None else _parquet_seconds(table[time_column], time_column, row)
    return HeaveColumns(z, t, row)


def _pick(path: Path, names: Sequence[str], column: str | None, time_column: str | None) -> tuple[str, str | None]:
    """(heave column, time column) checked against the file's column names."""
    for key, name in (("heave.time_column", time_column), ("heave.column", column)):
        if name is not None and name not in names:
            raise ValueError(f"{key}: no column {name!r} in {str(path)!r}; available: {list(names)}")
    if column is None:
        rest = [n for n in names if n != time_column]
        if len(rest) != 1:
            raise ValueError(f"heave.column: {str(path)!r} has the columns {list(names)}; name the heave one "
                             "(heave.column=NAME)")
        column = rest[0]
    if column == time_column:
        raise ValueError(f"heave.column and heave.time_column are both {column!r}; they must differ")
    for key, name in (("heave.column", column), ("heave.time_column", time_column)):
        if name is not None and list(names).count(name) > 1:
            raise ValueError(f"{key}: {str(path)!r} has {list(names).count(name)} columns named {name!r}")
    return column, time_column


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _is_header(fields: list[str]) -> bool:
    """A line of names: no field is a number, and one at least is neither empty nor a missing marker."""
    return not any(_is_number(v) for v in fields) and any(v.lower() not in MISSING for v in fields)


def _is_zero(text: str) -> bool:
    return _is_number(text) and float(text) == 0.0


def _numbers(texts: Sequence[str], what: str, where: Callable[[int], str]) -> np.ndarray:
    """float64 of each text; NaN where missing (MISSING or not finite); any other text is an error."""
    out = np.empty(len(texts))
    for i, text in enumerate(texts):
        if text.lower() in MISSING:
            out[i] = np.nan
            continue
        try:
            out[i] = float(text)
        except ValueError:
            raise ValueError(f"{where(i)}: {what} {text!r} is not a number (a header is accepted on line 1 "
                             "only; missing values are empty or nan)") from None
    out[~np.isfinite(out)] = np.nan
    return out


def _seconds(texts: Sequence[str], name: str, where: Callable[[int], str]) -> np.ndarray:
    """Times [s] after the first row's from numbers [s] or ISO 8601 timestamps; every row needs one."""
    what = f"time (heave.time_column {name!r})"
    for i, text in enumerate(texts):
        if text.lower() in MISSING:
            raise ValueError(f"{where(i)}: missing {what}: every row needs a time")
    if _is_number(texts[0]):
        t = _numbers(texts, what, where)
        bad = np.flatnonzero(np.isnan(t))
        if bad.size:
            raise ValueError(f"{where(bad[0])}: {what} is not finite")
        return t - t[0]
    stamps: list[datetime] = []
    seconds: list[float] = []
    for i, text in enumerate(texts):
        try:
            stamps.append(datetime.fromisoformat(text))
            seconds.append((stamps[-1] - stamps[0]).total_seconds())
        except (ValueError, TypeError):
            raise ValueError(f"{where(i)}: {what} {text!r} is neither a number [s] nor an ISO 8601 timestamp "
                             f"comparable with row 1's {texts[0]!r} (both with a time zone, or both without)") from None
    return np.array(seconds)


def _parquet_numbers(col: pa.ChunkedArray, name: str, key: str, what: str, where: Callable[[int], str]) -> np.ndarray:
    if pa.types.is_integer(col.type) or pa.types.is_floating(col.type) or pa.types.is_decimal(col.type):
        out = col.cast(pa.float64()).to_numpy(zero_copy_only=False).astype(np.float64)
        out[~np.isfinite(out)] = np.nan
        return out
    if pa.types.is_string(col.type) or pa.types.is_large_string(col.type):
        return _numbers(["" if v is None else v.strip() for v in col.to_pylist()], what, where)
    raise ValueError(f"{key}: column {name!r} has the Parquet type {col.type}; allowed: numbers, or text holding "
                     "numbers")


def _parquet_seconds(col: pa.ChunkedArray, name: str, where: Callable[[int], str]) -> np.ndarray:
    if pa.types.is_timestamp(col.type) or pa.types.is_duration(col.type):
        stamps = col.to_numpy(zero_copy_only=False)
        missing = np.flatnonzero(np.isnat(stamps))
        if missing.size:
            raise ValueError(f"{where(missing[0])}: missing time (heave.time_column {name!r}): every row needs one")
        return (stamps - stamps[0]) / np.timedelta64(1, "s")
    if pa.types.is_string(col.type) or pa.types.is_large_string(col.type):
        return _seconds(["" if v is None else v.strip() for v in col.to_pylist()], name, where)
    t = _parquet_numbers(col, name, "heave.time_column", f"time (heave.time_column {name!r})", where)
    missing = np.flatnonzero(np.isnan(t))
    if missing.size:
        raise ValueError(f"{where(missing[0])}: missing or non-finite time (heave.time_column {name!r}): "
                         "every row needs one")
    return t - t[0]
