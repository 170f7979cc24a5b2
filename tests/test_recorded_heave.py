"""Recorded heave files: layouts, named columns, timestamps resampled against the exact signal, scaling,
Parquet, gaps, refusals naming the key, rates against the analytic derivative, the paper's files."""

from datetime import datetime, timedelta

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import torch
from omegaconf import OmegaConf

from ahc.ocean.recorded import HeaveFileConfig, heave_rate, load_heave_csv, load_heave_file

from conftest import REPO, reference_path

DT = 0.1
AMPLITUDE, OMEGA, PHASE = np.array([0.4, 0.25, 0.1]), np.array([0.55, 0.83, 1.31]), np.array([0.3, 2.0, 4.0])


def _sea_like(k=3001, t=None):
    """Sum of incommensurate sines at t (default k DT) with its exact derivative."""
    arg = np.outer(np.arange(k) * DT if t is None else t, OMEGA) + PHASE
    return (AMPLITUDE * np.sin(arg)).sum(1), (AMPLITUDE * OMEGA * np.cos(arg)).sum(1)


def _load(path, **keys):
    return load_heave_file(HeaveFileConfig(str(path), **keys))


def _write(tmp_path, text, name="h.csv"):
    (tmp_path / name).write_text(text)
    return tmp_path / name


def _column(values):
    return "\n".join(map("{:.17g}".format, values))


@pytest.mark.parametrize("layout", ["column", "column_with_header", "row", "paper_rows", "named_table"])
def test_layouts(tmp_path, layout):
    z, _ = _sea_like(50)
    text = {
        "column": _column(z),
        "column_with_header": "z_winch_m\n" + _column(z),
        "row": ",".join(map("{:.17g}".format, z)),
        "paper_rows": ",".join(["0"] * 50) + "\n" + ",".join(map("{:.17g}".format, z)),
        "named_table": "status,heave_m\n" + "\n".join(f"ok,{v:.17g}" for v in z),
    }[layout]
    keys = {"column": "heave_m"} if layout == "named_table" else {}
    h, report = _load(_write(tmp_path, text + "\n"), **keys)
    np.testing.assert_array_equal(h.z[0].numpy(), z)
    assert h.z.dtype == torch.float64 and h.z.shape == (1, 50) and h.dt == DT
    assert (report.rows, report.samples, report.filled, report.gaps) == (50, 50, 0, 0)


def test_a_bad_value_mid_file_is_an_error_not_a_header(tmp_path):
    z, _ = _sea_like(10)
    lines = ["z_m", *map("{:.17g}".format, z)]
    lines.insert(5, "ERR")  # line 6 as an editor numbers it
    path = _write(tmp_path, "\n".join(lines))
    with pytest.raises(ValueError, match=r"h\.csv', line 6: 'ERR': .*'ERR' is not a number.*line 1 only"):
        _load(path)
    # a header is accepted on line 1 only
    path = _write(tmp_path, "0.5\nz_m\n0.7\n")
    with pytest.raises(ValueError, match=r"h\.csv', line 2: 'z_m'"):
        _load(path)


def test_one_nan_is_a_gap_named_by_its_line(tmp_path):
    z, _ = _sea_like(3000)
    text = [f"{v:.17g}" for v in z]
    text[1500] = "nan"
    path = _write(tmp_path, "\n".join(text))
    with pytest.raises(ValueError, match=r"heave\.path '.*h\.csv', line 1501: 'nan': missing heave value: a gap"):
        _load(path)
    text[1500] = ""  # an empty line is a missing value too, not skipped
    with pytest.raises(ValueError, match=r"line 1501: '': missing heave value"):
        _load(_write(tmp_path, "\n".join(text)))


def test_a_jittered_timed_log_matches_the_signal_sampled_exactly(tmp_path):
    rng = np.random.default_rng(3)
    n = 3000
    t_log = 7.0 + np.arange(n) * DT + rng.uniform(-0.25, 0.25, n) * DT  # up to a quarter step early or late
    z_log, _ = _sea_like(t=t_log)
    lines = ["time,heave_mm,status", *(f"{t:.17g},{1000 * v:.17g},ok" for t, v in zip(t_log, z_log))]
    h, report = _load(_write(tmp_path, "\n".join(lines)), column="heave_mm", time_column="time", scale=0.001)
    k = int(np.floor((t_log[-1] - t_log[0]) / DT)) + 1
    truth, truth_rate = _sea_like(t=t_log[0] + np.arange(k) * DT)
    # linear interpolation between log times h apart errs by <= max|z''| h^2 / 8 = sum a w^2 h^2 / 8
    h_max = np.diff(t_log).max()
    bound = (AMPLITUDE * OMEGA**2).sum() * h_max**2 / 8
    assert h.z.shape == (1, k) and (report.rows, report.samples, report.filled) == (n, k, 0)
    error = np.abs(h.z[0].numpy() - truth)
    assert error.max() <= bound and error.max() > bound / 100  # resampled, not copied
    # the rate: central differences' own error plus the interpolation error through the stencil (1/dt inside)
    rate_error = np.abs(h.zdot[0].numpy() - truth_rate)
    assert rate_error[1:-1].max() <= (AMPLITUDE * OMEGA * (OMEGA * DT) ** 2).sum() / 6 + bound / DT
    # the same signal on the grid (rows DT apart, no time column) is reproduced exactly
    exact, _ = _load(_write(tmp_path, _column(truth), "exact.csv"))
    np.testing.assert_array_equal(exact.z[0].numpy(), truth)


def test_iso_timestamps(tmp_path):
    start = datetime(2024, 5, 1, 12, 0, 0)
    z, _ = _sea_like(100)
    lines = ["time,heave", *(f"{(start + timedelta(seconds=k * DT)).isoformat()},{v:.17g}" for k, v in enumerate(z))]
    h, _ = _load(_write(tmp_path, "\n".join(lines)), time_column="time")
    np.testing.assert_allclose(h.z[0].numpy(), z, rtol=0, atol=1e-12)
    lines[3] = "2024-05-01 12:00:00+00:00,0.1"  # an aware stamp after naive ones
    with pytest.raises(ValueError, match=r"line 4: .*neither a number \[s\] nor an ISO 8601 timestamp"):
        _load(_write(tmp_path, "\n".join(lines)), time_column="time")


def test_millimetres_and_sign(tmp_path):
    z, _ = _sea_like(200)
    path = _write(tmp_path, "heave_mm\n" + _column(1000 * z))
    np.testing.assert_allclose(_load(path, scale=0.001)[0].z[0].numpy(), z, rtol=1e-15, atol=0)
    np.testing.assert_allclose(_load(path, scale=-0.001)[0].z[0].numpy(), -z, rtol=1e-15, atol=0)


def test_parquet_with_timestamps_a_null_and_a_text_column(tmp_path):
    n = 400
    stamps = np.datetime64("2024-05-01T00:00:00", "ms") + (np.arange(n) * 100).astype("timedelta64[ms]")
    z, _ = _sea_like(n)
    heave = pa.array([None if k == 123 else v for k, v in enumerate(z)], type=pa.float64())
    table = pa.table({"stamp": pa.array(stamps), "z": heave, "note": pa.array(["x"] * n)})
    pq.write_table(table, tmp_path / "log.parquet")
    with pytest.raises(ValueError, match=r"log\.parquet', row 124: stamp=.*z=None: missing heave value"):
        _load(tmp_path / "log.parquet", column="z", time_column="stamp")
    h, report = _load(tmp_path / "log.parquet", column="z", time_column="stamp", gaps="interpolate")
    assert (report.rows, report.samples, report.filled, report.gaps) == (n, n, 1, 1)
    keep = np.arange(n) != 123
    np.testing.assert_allclose(h.z[0].numpy()[keep], z[keep], rtol=0, atol=1e-12)
    assert h.z[0, 123].item() == pytest.approx(0.5 * (z[122] + z[124]), abs=1e-12)
    pq.write_table(pa.table({"t": np.arange(n) * DT, "z": z}), tmp_path / "seconds.pq")
    np.testing.assert_allclose(_load(tmp_path / "seconds.pq", time_column="t")[0].z[0].numpy(), z, atol=1e-12)


def test_gap_interpolation_fills_an_exact_count(tmp_path):
    z = 0.3 + 0.05 * np.arange(40)  # linear: the filled values are exact
    text = [f"{v:.17g}" for v in z]
    for k in (5, 12, 13, 20, 21, 22, 23):  # gaps of 1, 2 and 4 samples, in three spellings
        text[k] = {5: "", 12: "nan", 13: "NaN"}.get(k, "NA")
    path = _write(tmp_path, "z_m\n" + "\n".join(text))
    with pytest.raises(ValueError, match=r"line 7: '': missing heave value: a gap \(heave\.gaps=error"):
        _load(path)
    h, report = _load(path, gaps="interpolate", max_gap_s=0.4)
    assert (report.filled, report.gaps, report.rows, report.samples) == (7, 3, 40, 40)
    assert "filled 7 samples in 3 gap(s)" in str(report)
    np.testing.assert_allclose(h.z[0].numpy(), z, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match=r"line 22: 'NA': a gap of 0\.4 s, longer than heave\.max_gap_s = 0\.3 s"):
        _load(path, gaps="interpolate", max_gap_s=0.3)
    for ends in ("nan\n" + "\n".join(text[1:5]), "\n".join(text[:5]) + "\nnan\n"):
        with pytest.raises(ValueError, match="at the (start|end) of the record"):
            _load(_write(tmp_path, ends), gaps="interpolate")


def test_a_hole_in_a_timed_log(tmp_path):
    t = np.round(np.arange(50) * DT, 10)
    t = t[(t <= 2.0) | (t >= 2.5)]  # rows 2.1 .. 2.4 s lost: 4 grid samples to fill
    z, _ = _sea_like(t=t)
    path = _write(tmp_path, "t,z\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in zip(t, z)))
    with pytest.raises(ValueError, match=r"line 23: '2\.5,.*0\.5 s after the previous row, more than 1\.5 heave\.dt"):
        _load(path, time_column="t")
    h, report = _load(path, time_column="t", gaps="interpolate")
    assert (report.rows, report.samples, report.filled, report.gaps) == (46, 50, 4, 1)
    assert h.z[0, 21].item() == pytest.approx(z[20] + 0.2 * (z[21] - z[20]), abs=1e-12)  # 2.1 s: on the chord
    with pytest.raises(ValueError, match=r"line 23: .*a gap of 0\.4 s, longer than heave\.max_gap_s = 0\.3 s"):
        _load(path, time_column="t", gaps="interpolate", max_gap_s=0.3)


@pytest.mark.parametrize("late", ["0.2", "0.1"])  # a duplicate, a step backwards
def test_duplicate_or_backwards_times_are_refused(tmp_path, late):
    path = _write(tmp_path, f"t,z\n0.0,1\n0.1,2\n0.2,3\n{late},4\n0.4,5\n")
    with pytest.raises(ValueError, match=rf"h\.csv', line 5: '{late},4': time .* duplicate or backwards"):
        _load(path, time_column="t")


def test_malformed_files(tmp_path):
    with pytest.raises(FileNotFoundError, match="heave.path"):
        _load(tmp_path / "missing.csv")
    with pytest.raises(ValueError, match="one column"):
        _load(_write(tmp_path, "1,2\n3\n4,5,6\n"))
    with pytest.raises(ValueError, match=r"line 3: '4': 1 values, but the header on line 1 names 2"):
        _load(_write(tmp_path, "t,z\n0,1\n4\n"), time_column="t")
    with pytest.raises(ValueError, match=r"line 3: ',7': missing time \(heave\.time_column 't'\)"):
        _load(_write(tmp_path, "t,z\n0,1\n,7\n0.2,3\n"), time_column="t")
    with pytest.raises(ValueError, match="heave.rate"):
        heave_rate(np.zeros(5), DT, "central")


@pytest.mark.parametrize(
    "keys,message",
    [
        ({"column": "heave"}, r"heave\.column: no column 'heave' in .*; available: \['time', 'heave_mm', 'pitch'\]"),
        ({"time_column": "clock"}, r"heave\.time_column: no column 'clock' .* available: \['time', 'heave_mm'"),
        ({"time_column": "time"}, r"heave\.column: .* has the columns .*; name the heave one"),
        ({"column": "heave_mm", "time_column": "heave_mm"}, r"heave\.column and heave\.time_column are both"),
        ({"column": 3}, r"heave\.column must be a column name"),
        ({"scale": 0}, r"heave\.scale must be a finite number other than 0"),
        ({"scale": float("nan")}, r"heave\.scale must be a finite number"),
        ({"dt": 0.0}, r"heave\.dt must be a finite number > 0"),
        ({"dt": -0.1}, r"heave\.dt must be a finite number > 0"),
        ({"gaps": "drop"}, r"heave\.gaps must be one of \('error', 'interpolate'\), got 'drop'"),
        ({"max_gap_s": 0}, r"heave\.max_gap_s must be a finite number > 0"),
        ({"rate": "central"}, r"heave\.rate must be one of \('gradient', 'spectral'\)"),
        ({"bogus": 1}, r"unknown key\(s\) \['bogus'\] in 'heave'; allowed: \['source', 'path', 'dt'"),
        ({"source": "synthetic"}, r"heave\.source must be 'file'"),
        ({"path": "???"}, r"heave\.path is required"),
    ],
)
def test_bad_keys_are_refused_with_the_key_named(tmp_path, keys, message):
    path = _write(tmp_path, "time,heave_mm,pitch\n0,1,0\n0.1,2,0\n0.2,3,0\n")
    node = OmegaConf.merge(OmegaConf.load(REPO / "conf/heave/file.yaml"), {"path": str(path), **keys})
    with pytest.raises(ValueError, match=message):
        load_heave_file(node)


def test_headerless_files_refuse_column_names(tmp_path):
    with pytest.raises(ValueError, match=r"heave\.time_column='t': .* no header on line 1"):
        _load(_write(tmp_path, "0.1\n0.2\n"), time_column="t")


def test_the_shipped_config_loads_through_the_node(tmp_path):
    z, _ = _sea_like(30)
    path = _write(tmp_path, "time,heave_mm\n" + "\n".join(f"{k * DT:.17g},{1000 * v:.17g}" for k, v in enumerate(z)))
    node = OmegaConf.merge(OmegaConf.load(REPO / "conf/heave/file.yaml"),
                           {"path": str(path), "time_column": "time", "column": "heave_mm", "scale": 0.001})
    h, report = load_heave_file(node)
    np.testing.assert_allclose(h.z[0].numpy(), z, rtol=1e-14, atol=1e-15)
    assert report.filled == 0


def test_rates_against_the_analytic_derivative():
    z, zdot = _sea_like()
    inner = slice(300, -300)  # away from the ends for the spectral method
    spectral = heave_rate(z, DT, "spectral")
    gradient = heave_rate(z, DT, "gradient")
    assert np.abs(spectral - zdot)[inner].max() < 2e-3 * np.abs(zdot).max()
    # central differences: error <= a w (w dt)^2 / 6 per component (one-sided second-order ends: / 3)
    per_component = AMPLITUDE * OMEGA * (OMEGA * DT) ** 2
    assert np.abs(gradient - zdot)[1:-1].max() <= per_component.sum() / 6
    assert np.abs(gradient - zdot).max() <= per_component.sum() / 3
    assert np.abs(spectral - zdot)[inner].max() < np.abs(gradient - zdot)[inner].max()


def test_the_papers_history_loads():
    h = load_heave_csv(reference_path("net_heave_moderate.csv"), DT)
    assert h.z.shape == (1, 100001)
    assert h.z.pow(2).mean().sqrt().item() == pytest.approx(0.276, abs=5e-4)
    # the paper's rate file is the forward difference, i.e. our rate half a step later
    fd = np.array(reference_path("net_heave_rate_moderate.csv").read_text().splitlines()[1].split(","), float)
    mid = 0.5 * (h.zdot[0, 1:] + h.zdot[0, :-1]).numpy()
    assert np.sqrt(np.mean((mid - fd[: mid.size]) ** 2)) < 0.01 * np.sqrt(np.mean(fd**2))
