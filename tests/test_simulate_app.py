"""ahc-simulate end to end: outputs, run record, reproducibility, and refusals of bad input."""

import json
import math

import pandas as pd
import pytest
from omegaconf import OmegaConf

from conftest import run_app

ARGS = ["waves.duration=500", "threads=1"]


def _run(tmp_path, *overrides, name="run"):
    out = tmp_path / name
    return run_app("simulate", f"hydra.run.dir={out}", *ARGS, *overrides), out


def test_simulate_writes_stats_config_and_versions(tmp_path):
    proc, out = _run(tmp_path)
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(out / "heave_stats.csv")
    assert table["sea_state"].tolist() == ["slight", "moderate", "rough", "very_rough"]
    # the sampled RMS of a 500 s record scatters around the spectral value
    ratio = table["rms_m"] / table["spectral_rms_m"]
    assert ratio.between(0.7, 1.3).all(), table
    assert (table["rms_m"].diff().dropna() > 0).all()  # rougher sea, more heave
    record = json.loads((out / "run.json").read_text())
    assert record["seed"] == 0 and record["versions"]["torch"].startswith("2.13")
    saved = OmegaConf.load(out / "config.yaml")
    assert saved.waves.duration == 500 and saved.sea_state.moderate.hs == 4.0
    again, out2 = _run(tmp_path, name="again")
    assert again.returncode == 0
    pd.testing.assert_frame_equal(
        table.drop(columns="synthesis_s"), pd.read_csv(out2 / "heave_stats.csv").drop(columns="synthesis_s")
    )


def test_custom_sea_state(tmp_path):
    proc, out = _run(tmp_path, "sea_state=custom", "sea_state.custom.hs=5", "sea_state.custom.tp=10")
    assert proc.returncode == 0, proc.stderr
    row = pd.read_csv(out / "heave_stats.csv").iloc[0]
    assert (row["sea_state"], row["hs_m"], row["tp_s"]) == ("custom", 5.0, 10.0)


@pytest.mark.parametrize(
    "override,message",
    [
        ("sea_state=stormy", "Available options"),
        ("sea_state.moderate.hs=-4", "sea_state.moderate.hs"),
        ("+winch.bogus=1", "unknown key(s) ['bogus'] in 'winch'"),
        ("+waves.period=5", "unknown key(s) ['period'] in 'waves'"),
        ("ship.rao=/nonexistent/table.mat", "RAO file not found"),
        ("ship.rao=table.xlsx", "unknown RAO source"),
    ],
)
def test_bad_input_is_refused_with_the_key_named(tmp_path, override, message):
    proc, out = _run(tmp_path, override)
    assert proc.returncode != 0
    assert message in proc.stderr + proc.stdout
    assert not (out / "heave_stats.csv").exists()


def test_recorded_heave_file(tmp_path):
    t = [0.1 * k for k in range(2001)]
    path = tmp_path / "mru.csv"
    path.write_text("z_m\n" + "\n".join(f"{0.5 * math.sin(0.8 * s):.9f}" for s in t) + "\n")
    proc, out = _run(tmp_path, "heave=file", f"heave.path={path}")
    assert proc.returncode == 0, proc.stderr
    row = pd.read_csv(out / "heave_stats.csv").iloc[0]
    assert row["sea_state"] == "recorded" and row["duration_s"] == pytest.approx(200.0)
    assert row["rms_m"] == pytest.approx(0.5 / math.sqrt(2), rel=0.01)  # a sine's RMS
    assert row["rate_max_abs_m_s"] == pytest.approx(0.4, rel=0.01)
    proc, _ = _run(tmp_path, "heave=file", name="nopath")
    assert proc.returncode != 0 and "heave.path" in proc.stderr
