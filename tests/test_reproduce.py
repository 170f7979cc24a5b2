"""ahc-reproduce --preset quick: the paper's pipeline end to end (train, evaluate PD and DDPG in every
case, report) in about a minute."""

import subprocess
import sys

import pandas as pd


def test_quick_reproduction_runs_the_whole_pipeline(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "ahc.apps.reproduce", "--preset", "quick", "--out", str(tmp_path),
                           "--threads", "1"], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    results = pd.read_csv(tmp_path / "report" / "results.csv", dtype={"run": str})
    evaluation = results[results["source"] == "evaluation"]
    cases = {"compensation", "offset_tracking", "disturbance_rejection", "noise_low", "noise_high"}
    for controller in ("pd", "ddpg"):
        rows = evaluation[evaluation["controller"] == controller]
        assert set(rows["scenario"]) == cases
        assert set(rows["sea_state"]) == {"slight", "moderate", "rough", "very_rough"}
    assert (tmp_path / "train" / "policy" / "policy.pt2").is_file()
    report = (tmp_path / "report" / "report.md").read_text()
    assert "ddpg: ours - paper" in report and "pd: ours - paper" in report
    assert "![learning curves](figures/learning_curves.png)" in report
    # what a newcomer sees: a line per stage, the training's bar (frames, ETA), the headline table at the end
    stages = [line for line in proc.stdout.splitlines() if line.startswith("[stage ")]
    assert [line.split("]")[0] for line in stages] == [
        "[stage 1/4: train", "[stage 2/4: evaluate PD", "[stage 3/4: evaluate DDPG", "[stage 4/4: report"]
    assert "/4000 [" in proc.stderr and "frame/s" in proc.stderr
    tail = proc.stdout[proc.stdout.index("[done]"):]
    table = pd.read_csv(tmp_path / "report" / "table_compensation.csv", dtype=str, keep_default_na=False)
    assert all(row["slight"] in tail and row["controller"] in tail for _, row in table.iterrows())
    assert f"report: {tmp_path / 'report' / 'report.md'}" in tail
