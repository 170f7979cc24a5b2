"""Rerun trace recordings: round trip, entity paths, validation, atomic writes, blueprint, independent streams."""

import threading

import numpy as np
import pyarrow as pa
import pytest
import rerun as rr
import torch

from ahc.evaluation import traces as tr
from ahc.evaluation.traces import SIGNALS, read_traces, write_traces

from conftest import run_app

T = np.cumsum(np.full(51, 0.1))  # 0.1 .. 5.1 s; float sums like 0.7999999999999999 s


def sample_traces() -> dict:
    """Two sea states, three runs; float64, float32, torch and NaN inputs."""
    z = np.sin(T)
    gappy = np.cos(T)
    gappy[10:13] = np.nan
    return {
        "moderate/seed_0": {"z_winch": z, "z_w": -0.9 * z, "compensated": 0.1 * z, "u_p": gappy},
        "moderate/seed_1": {"z_winch": z.astype(np.float32), "reward": torch.linspace(-1, 1, len(T))},
        "rough/seed_0": {"z_winch": 2 * z, "pressure": np.full(len(T), 9.42), "noise_z": 1e-3 * z},
    }


def recording_chunks(path, store=None) -> list:
    return list(rr.chunk.RrdReader(path).stream(store=store))


def blueprint_views(path) -> dict[str, list[str]]:
    """{view name: its contents queries} of the file's blueprint store."""
    (store,) = rr.chunk.RrdReader(path).blueprints()
    names, queries = {}, {}
    for chunk in recording_chunks(path, store):
        row = chunk.to_record_batch().to_pydict()
        if "ViewBlueprint:display_name" in row:
            names[chunk.entity_path] = row["ViewBlueprint:display_name"][0][0]
        if "ViewContents:query" in row:
            queries[chunk.entity_path.removesuffix("/ViewContents")] = row["ViewContents:query"][0]
    return {name: queries[view] for view, name in names.items()}


def test_round_trip_values_time_and_runs(tmp_path):
    traces = sample_traces()
    path = write_traces(tmp_path / "traces.rrd", T, traces)
    assert path == tmp_path / "traces.rrd"
    assert len(rr.chunk.RrdReader(path).store()) > 0  # the footer (chunk manifest) is written: the file is complete
    back = read_traces(path)
    assert set(back) == set(traces)
    for label, signals in traces.items():
        assert set(back[label]) == set(signals) | {"__time__"}
        np.testing.assert_array_equal(back[label]["__time__"], np.rint(T * 1e9) / 1e9)  # nearest ns, not truncated
        for name, values in signals.items():
            expected = tr._values(values)  # Rerun stores float64: float32 and torch inputs round-trip exactly
            assert back[label][name].dtype == np.float64 and len(back[label][name]) == len(T)
            np.testing.assert_array_equal(back[label][name], expected)
    assert np.isnan(back["moderate/seed_0"]["u_p"][10:13]).all()


def test_entity_paths_and_sim_time_timeline(tmp_path):
    traces = sample_traces()
    path = write_traces(tmp_path / "traces.rrd", T, traces)
    scalars = [c for c in recording_chunks(path) if "Scalars:scalars" in c.to_record_batch().schema.names]
    expected = {f"/{label}/{name}" for label, signals in traces.items() for name in signals}
    assert {c.entity_path for c in scalars} == expected
    for chunk in scalars:
        assert chunk.timeline_names == ["sim_time"]
        assert chunk.to_record_batch().schema.field("sim_time").type == pa.duration("ns")


def first_values(path, component: str) -> dict[str, object]:
    """{entity path: first value of `component`} over the recording's chunks that hold it."""
    rows = [(c.entity_path, c.to_record_batch().to_pydict()) for c in recording_chunks(path)]
    return {entity: row[component][0][0] for entity, row in rows if component in row}


def test_series_names_and_recording_name(tmp_path):
    path = write_traces(tmp_path / "pd_eval.rrd", T, sample_traces())
    names = first_values(path, "SeriesLines:names")
    assert names["/moderate/seed_1/z_winch"] == "z_winch [m] seed_1"
    assert names["/rough/seed_0/pressure"] == "pressure [MPa] seed_0"
    assert first_values(path, "RecordingInfo:name") == {"/__properties": "pd_eval"}
    named = write_traces(tmp_path / "b.rrd", T, {"run": {"x_p": T}}, recording_name="PD, moderate")
    assert first_values(named, "SeriesLines:names") == {"/run/x_p": "x_p [-]"}
    assert first_values(named, "RecordingInfo:name") == {"/__properties": "PD, moderate"}


def test_blueprint_rows_by_signal_group_columns_by_sea_state(tmp_path):
    views = blueprint_views(write_traces(tmp_path / "traces.rrd", T, sample_traces()))
    assert views == {
        "heave: moderate": [
            "+ /moderate/seed_0/z_winch",
            "+ /moderate/seed_0/z_w",
            "+ /moderate/seed_0/compensated",
            "+ /moderate/seed_1/z_winch",
        ],
        "heave: rough": ["+ /rough/seed_0/z_winch"],
        "control: moderate": ["+ /moderate/seed_0/u_p"],
        "pressure: rough": ["+ /rough/seed_0/pressure"],
        "reward: moderate": ["+ /moderate/seed_1/reward"],
        "noise & disturbance: rough": ["+ /rough/seed_0/noise_z"],
    }


def test_blueprint_single_sea_state_has_plain_view_names(tmp_path):
    traces = {"moderate/seed_0": {name: T for name in SIGNALS}}
    views = blueprint_views(write_traces(tmp_path / "traces.rrd", T, traces))
    assert set(views) == {"heave", "control", "pressure", "reward", "noise & disturbance"}
    assert views["noise & disturbance"] == [f"+ /moderate/seed_0/{s}" for s in ("noise_z", "noise_zdot", "disturbance")]


def test_unknown_signal_raises_listing_signals_and_writes_nothing(tmp_path):
    with pytest.raises(ValueError, match="'heave_rate'.*z_winch, z_w, compensated.*disturbance"):
        write_traces(tmp_path / "traces.rrd", T, {"moderate/seed_0": {"z_winch": T, "heave_rate": T}})
    assert list(tmp_path.iterdir()) == []


def test_length_mismatch_names_run_and_signal_and_writes_nothing(tmp_path):
    traces = {"moderate/seed_0": {"z_winch": T}, "rough/seed_2": {"u_p": T[:-1]}}
    with pytest.raises(ValueError, match=r"run 'rough/seed_2', signal 'u_p': shape \(50,\)"):
        write_traces(tmp_path / "traces.rrd", T, traces)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("time_s", "message"),
    [
        (np.array([0.0, 0.1, 0.1]), "strictly increasing"),
        (np.array([0.0, np.nan]), "finite"),
        (np.zeros((2, 2)), "1-D"),
    ],
)
def test_bad_time_axis_raises(tmp_path, time_s, message):
    with pytest.raises(ValueError, match=message):
        write_traces(tmp_path / "traces.rrd", time_s, {"run": {"reward": np.zeros(len(time_s))}})


@pytest.mark.parametrize("label", ["", "a b/seed_0", "moderate//seed_0", "/moderate", "__properties"])
def test_bad_run_label_raises(tmp_path, label):
    with pytest.raises(ValueError, match="run label"):
        write_traces(tmp_path / "traces.rrd", T, {label: {"reward": T}})


def test_failed_write_is_atomic(tmp_path, monkeypatch):
    path = tmp_path / "traces.rrd"
    write_traces(path, T, {"old": {"reward": T}})
    before = path.read_bytes()

    def send_then_fail(rec, time_s, traces):
        rec.send_columns("/new/reward", [rr.TimeColumn("sim_time", duration=time_s)], rr.Scalars.columns(scalars=T))
        rec.flush()
        assert len(list(tmp_path.glob(".traces.rrd.*.tmp.rrd"))) == 1  # the partial file exists until cleanup
        raise RuntimeError("simulated failure mid-write")

    monkeypatch.setattr(tr, "_send", send_then_fail)
    with pytest.raises(RuntimeError, match="mid-write"):
        write_traces(path, T, {"new": {"reward": T}})
    assert [p.name for p in tmp_path.iterdir()] == ["traces.rrd"]  # no temporary file left
    assert path.read_bytes() == before


def test_two_calls_write_independent_recordings(tmp_path):
    a = write_traces(tmp_path / "a.rrd", T, {"slight/seed_0": {"z_winch": T}})
    b = write_traces(tmp_path / "b.rrd", T, {"rough/seed_3": {"u_p": -T}})
    assert rr.get_global_data_recording() is None
    assert set(read_traces(a)) == {"slight/seed_0"} and set(read_traces(b)) == {"rough/seed_3"}
    ids = [rr.chunk.RrdReader(p).recordings()[0].recording_id for p in (a, b)]
    assert ids[0] != ids[1]


def test_concurrent_writes_from_threads_do_not_mix(tmp_path):
    def write(i):
        write_traces(tmp_path / f"{i}.rrd", T, {f"run_{i}/seed_{i}": {"reward": np.full(len(T), float(i))}})

    threads = [threading.Thread(target=write, args=(i,)) for i in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for i in range(4):
        back = read_traces(tmp_path / f"{i}.rrd")
        assert list(back) == [f"run_{i}/seed_{i}"]
        np.testing.assert_array_equal(back[f"run_{i}/seed_{i}"]["reward"], float(i))


RECORD = np.arange(10001) * 0.1  # a 1000 s history on the 0.1 s record grid


def test_the_selection_keeps_exactly_the_windows_and_rate_asked_for():
    keep = tr.TraceSelection(rate_hz=2.0, window_s=[[0, 60], [-30, None]]).indices(RECORD)
    t = RECORD[keep]
    # by hand: 0, 0.5, ..., 60 s (121 samples) and 970, 970.5, ..., 1000 s (61 samples), on the 0.5 s grid
    expected = np.concatenate([np.arange(121) * 0.5, 970 + np.arange(61) * 0.5])
    np.testing.assert_allclose(t, expected, atol=1e-9)
    assert np.all(np.isclose(np.diff(keep[:121]), 5))  # every fifth record sample, no filtering
    whole = tr.TraceSelection().indices(RECORD)
    np.testing.assert_array_equal(whole, np.arange(RECORD.size))


def test_overlapping_windows_keep_their_union_once():
    keep = tr.TraceSelection(window_s=[[100, 200], [150, 250], [-50, -10]]).indices(RECORD)
    t = RECORD[keep]
    assert t[0] == pytest.approx(100) and t[-1] == pytest.approx(990) and np.all(np.diff(t) > 0)
    assert keep.size == 1501 + 401  # [100, 250] and [950, 990] at 10 Hz


def test_a_windowed_evaluation_writes_only_the_window(tmp_path):
    """ahc-evaluate's traces.rrd holds the asked window at the asked rate; metrics are unaffected."""
    common = ["sea_state=moderate", "waves.duration=200", "oracle.enabled=false", "threads=1"]
    runs = {}
    for name, extra in {"full": [], "window": ["traces.window_s=[[10,20],[-5,null]]", "traces.rate_hz=2"]}.items():
        out = tmp_path / name
        proc = run_app("evaluate", f"hydra.run.dir={out}", *common, *extra)
        assert proc.returncode == 0, proc.stderr[-2000:]
        runs[name] = (read_traces(out / "traces.rrd")["moderate/seed_0"], (out / "metrics.csv").read_text())
    (full, metrics_full), (window, metrics_window) = runs["full"], runs["window"]
    assert metrics_full == metrics_window
    expected = np.concatenate([10 + np.arange(21) * 0.5, 195 + np.arange(11) * 0.5])
    np.testing.assert_allclose(window[tr.TIME_KEY], expected, atol=1e-9)
    at = np.rint(expected * 10).astype(int)  # the same samples as the full-rate trace
    np.testing.assert_array_equal(window["z_winch"], full["z_winch"][at])


@pytest.mark.parametrize("keys, message", [
    ({"rate_hz": 3.0}, "traces.rate_hz = 3 Hz must divide the record rate 10 Hz"),
    ({"rate_hz": 20.0}, "traces.rate_hz = 20 Hz must divide"),
    ({"rate_hz": -1.0}, "traces.rate_hz must be null or a finite number > 0"),
    ({"window_s": [[0, 2000]]}, r"traces.window_s\[0\].*within the history \[0, 1000\] s"),
    ({"window_s": [[50, 40]]}, r"traces.window_s\[0\].*start < end"),
    ({"window_s": [[0, 10], [5]]}, r"traces.window_s\[1\] must be \[start, end\]"),
    ({"window_s": []}, "traces.window_s must be null or a non-empty list"),
    ({"enabled": "yes"}, "traces.enabled must be true or false"),
])
def test_bad_trace_keys_are_named(keys, message):
    with pytest.raises(ValueError, match=message):
        tr.TraceSelection(**keys).indices(RECORD)
