"""ahc-report: a sweep of two evaluation runs gathered into one table, Table 3 beside the paper's, figures."""

import pandas as pd
import pytest

from ahc.apps import report as report_app
from ahc.reporting.tables import PAPER_TABLE3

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
