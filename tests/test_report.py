"""ahc-report: a sweep of two evaluation runs gathered into one table, Table 3 beside the paper's, figures."""

import pandas as pd
import pytest

from ahc.apps import report as report_app
from ahc.reporting.tables import PAPER_TABLE3, table3

from conftest import run_app


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep")
    for i, controller in enumerate(("pd", "feedforward")):
        proc = run_app("evaluate", f"hydra.run.dir={root / str(i)}", f"controller={controller}",
                       "sea_state=moderate", "waves.duration=200", "seeds=[0,1]", "threads=1")
        assert proc.returncode == 0, proc.stderr
    return root


def test_report_gathers_the_runs_and_compares_with_table_3(sweep, capsys):
    report_app.main([str(sweep)])
    assert f"report: {sweep / 'report' / 'report.md'}" in capsys.readouterr().out
    out = sweep / "report"
    results = pd.read_csv(out / "results.csv", dtype={"run": str})
    assert len(results) == 4 and set(results["run"]) == {"0", "1"} and set(results["source"]) == {"evaluation"}
    pd.testing.assert_frame_equal(results, pd.read_parquet(out / "results.parquet"), check_dtype=False)
    table = pd.read_csv(out / "table_compensation.csv").set_index("controller")
    pd_rows = results[results["controller"] == "pd"]["compensation_pct"]
    mean, std = pd_rows.mean(), pd_rows.std()
    assert table.loc["pd", "moderate"] == f"{mean:.2f} +- {std:.2f} (2)"
    assert float(table.loc["pd: paper", "moderate"]) == pytest.approx(PAPER_TABLE3.loc["pd", "moderate"])
    assert float(table.loc["pd: ours - paper", "moderate"]) == pytest.approx(mean - 89.8, abs=0.006)
    # the bound: one value per sea state and seed, the same in both runs (same histories)
    bound = results.groupby("seed")["oracle_pct"].agg(["min", "max"])
    assert (bound["max"] - bound["min"]).max() < 1e-9 and (results["fraction_of_oracle"] < 1).all()
    assert table.loc["oracle", "moderate"] == f"{bound['min'].mean():.2f} +- {bound['min'].std():.2f} (2)"
    report = (out / "report.md").read_text()
    for figure in ("compensation_compensation.png", "psd_compensation.png", "net_heave.png", "traces_0.png",
                   "traces_1.png"):
        assert f"(figures/{figure})" in report
        assert (out / "figures" / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_report_of_an_empty_directory_says_so(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        report_app.main([str(tmp_path)])
    assert exit_.value.code == 2 and "no metrics.csv under" in capsys.readouterr().err


def test_the_suite_runs_every_controller_at_both_headings_into_one_table(tmp_path, capsys):
    """`ahc-evaluate --config-name suite` (cut to two controllers, two seas, 200 s) and its report: one row
    per controller, a column per heading and sea with the fraction of the bound, the worst fraction, and
    the per-case tables at 135 deg only."""
    root = tmp_path / "suite"
    proc = run_app("evaluate", "--config-name", "suite", "controller=pd,lqi", "waves.duration=200", "threads=1",
                   "sea_state=paper", "~sea_state.slight", "~sea_state.very_rough", f"hydra.sweep.dir={root}")
    assert proc.returncode == 0, proc.stderr
    results = pd.concat([pd.read_csv(p) for p in sorted(root.glob("*/metrics.csv"))])
    assert len(results) == 8 and set(results["heading_deg"]) == {135.0, 90.0} and set(results["seed"]) == {5000}
    report_app.main([str(root)])
    capsys.readouterr()
    table = pd.read_csv(root / "report" / "table_suite.csv")
    rows = results.set_index(["controller", "heading_deg", "sea_state"])
    got = table.set_index(["controller", "heading_deg", "sea_state"])
    for key in rows.index:
        assert got.loc[key, "compensation_pct"] == pytest.approx(rows.loc[key, "compensation_pct"])
        assert got.loc[key, "fraction_of_oracle"] == pytest.approx(
            rows.loc[key, "compensation_pct"] / rows.loc[key, "oracle_pct"])
    beam = results[results["heading_deg"] == 90.0].set_index(["controller", "sea_state"])["compensation_pct"]
    assert beam["lqi", "rough"] > beam["pd", "rough"] + 2  # the beam sea separates the laws (issue 15's table)
    report = (root / "report" / "report.md").read_text()
    worst = (results["compensation_pct"] / results["oracle_pct"]).groupby(results["controller"]).min()
    assert f"| {worst['pd']:.3f} |" in report and "(figures/suite.png)" in report
    per_case = pd.read_csv(root / "report" / "table_compensation.csv").set_index("controller")
    at_135 = results[(results["heading_deg"] == 135.0) & (results["controller"] == "pd")]
    rough_135 = at_135.set_index("sea_state").loc["rough", "compensation_pct"]
    assert per_case.loc["pd", "rough"].startswith(f"{rough_135:.2f} (1)")


def test_the_robustness_study_puts_every_perturbation_in_one_table(tmp_path, capsys):
    """`ahc-evaluate --config-name robustness` (cut to two controllers, three points, one sea, 300 s) and its
    report: each point on its axis, the nominal point on every axis, the plant and delays in metrics.csv."""
    root = tmp_path / "robustness"
    proc = run_app("evaluate", "--config-name", "robustness", "controller=pd,feedforward",
                   "perturbation=nominal,payload_5t,sensor_100ms", "waves.duration=300", "threads=1",
                   "sea_state=rough", "hydra.launcher.n_jobs=2", f"hydra.sweep.dir={root}")  # the joblib launcher
    assert proc.returncode == 0, proc.stderr
    results = pd.concat([pd.read_csv(p) for p in sorted(root.glob("*/metrics.csv"))]).set_index(
        ["controller", "perturbation"])
    assert len(results) == 6 and set(results["seed"]) == {6000}
    assert results.loc[("pd", "payload_5t"), "payload_kg"] == 5000.0
    assert results.loc[("pd", "payload_5t"), "plant"] == "payload_5t"
    assert results.loc[("pd", "sensor_100ms"), "sensor_latency_s"] == 0.1
    assert results.loc[("pd", "nominal"), "payload_kg"] == 1000.0
    for controller in ("pd", "feedforward"):  # 0.1 s of latency, uncompensated, costs both laws
        pct = results.loc[controller, "compensation_pct"]
        assert pct["sensor_100ms"] < pct["nominal"] - 0.5
    report_app.main([str(root)])
    capsys.readouterr()
    table = pd.read_csv(root / "report" / "table_robustness.csv")
    on = table.set_index(["controller", "perturbation", "axis"])
    assert on.loc[("pd", "payload_5t", "payload_kg"), "value"] == 5000.0
    assert on.loc[("pd", "sensor_100ms", "sensor_latency_s"), "value"] == 0.1
    for axis, nominal_value in (("payload_kg", 1000.0), ("sensor_latency_s", 0.0)):  # the reference point
        assert on.loc[("feedforward", "nominal", axis), "value"] == nominal_value
    for key, row in results.iterrows():
        got = table[(table["controller"] == key[0]) & (table["perturbation"] == key[1])]
        assert got["compensation_pct"].iloc[0] == pytest.approx(row["compensation_pct"])
        assert got["fraction_of_oracle"].iloc[0] == pytest.approx(row["compensation_pct"] / row["oracle_pct"])
    report = (root / "report" / "report.md").read_text()
    worst = (results["compensation_pct"] / results["oracle_pct"]).groupby(level="controller").min()
    assert f"| worst fraction | {worst['feedforward']:.3f} | {worst['pd']:.3f} |" in report
    assert "(figures/robustness.png)" in report and (root / "report" / "figures" / "robustness.png").is_file()
    per_case = pd.read_csv(root / "report" / "table_compensation.csv").set_index("controller")
    assert per_case.loc["pd", "rough"].startswith(f"{results.loc[('pd', 'nominal'), 'compensation_pct']:.2f} (1)")


def test_the_noise_floor_stands_beside_the_controllers_behind_an_estimator():
    # two controllers behind an estimator on the same two histories share the floor of each sea
    rows = pd.DataFrame({
        "source": "evaluation", "scenario": "noise_high", "controller": ["pd+kalman"] * 4 + ["lqi+kalman"] * 4,
        "sea_state": ["slight", "slight", "moderate", "moderate"] * 2, "seed": [0, 1] * 4,
        "compensation_pct": [80.0, 82.0, 88.0, 89.0, 85.0, 86.0, 95.0, 96.0],
        "noise_floor_pct": [94.35, 94.35, 98.72, 98.72] * 2,
    })
    stats = table3(rows, "noise_high")
    assert stats["mean"].loc["noise_floor", "slight"] == pytest.approx(94.35)
    assert stats["mean"].loc["noise_floor", "moderate"] == pytest.approx(98.72)
    assert stats["count"].loc["noise_floor", "moderate"] == 2  # one per history, not per run
    assert stats["mean"].loc["lqi+kalman", "moderate"] == pytest.approx(95.5)
    assert "noise_floor" not in table3(rows.drop(columns="noise_floor_pct"), "noise_high").index
