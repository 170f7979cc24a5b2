"""Sweeps: the joblib and submitit_local launchers run jobs in their own run directories, and a
re-run sweep skips the jobs whose results exist from the same config."""

import subprocess
import sys

import pandas as pd
import pytest

ARGS = ["controller=pd,feedforward", "sea_state=moderate", "waves.duration=200", "threads=1"]


def _sweep(sweep_dir, *overrides):
    cmd = [sys.executable, "-m", "ahc.apps.evaluate", "-m", f"hydra.sweep.dir={sweep_dir}", *ARGS, *overrides]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("launcher", [["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
                                      ["hydra/launcher=submitit_local"]], ids=["joblib", "submitit_local"])
def test_launchers_run_every_job_in_its_own_directory(tmp_path, launcher):
    proc = _sweep(tmp_path, *launcher)
    assert proc.returncode == 0, proc.stderr
    controllers = [pd.read_csv(tmp_path / str(i) / "metrics.csv")["controller"].item() for i in (0, 1)]
    assert controllers == ["pd", "feedforward"]
    assert (tmp_path / "0" / "traces.rrd").is_file() and (tmp_path / "1" / "traces.rrd").is_file()


def test_the_ray_launcher_runs_the_jobs_on_a_local_ray_instance(tmp_path):
    """hydra/launcher=ray (the ``ray`` extra) on a Ray instance started on 127.0.0.1; skipped without the extra."""
    pytest.importorskip("hydra_plugins.hydra_ray_launcher")
    import torchrl  # noqa: F401  (the extra's cloudpickle<3 must leave torchrl importable)

    proc = _sweep(tmp_path, "traces=false", "hydra/launcher=ray", "+hydra.launcher.ray.init._node_ip_address=127.0.0.1",
                  "+hydra.launcher.ray.init.num_cpus=2", "+hydra.launcher.ray.init.include_dashboard=false")
    assert proc.returncode == 0, proc.stderr
    controllers = [pd.read_csv(tmp_path / str(i) / "metrics.csv")["controller"].item() for i in (0, 1)]
    assert controllers == ["pd", "feedforward"]


def test_a_rerun_sweep_skips_completed_jobs(tmp_path):
    assert _sweep(tmp_path, "traces=false").returncode == 0
    (tmp_path / "1" / "metrics.csv").unlink()  # as if the sweep was killed during job 1
    kept = (tmp_path / "0" / "metrics.csv").stat().st_mtime_ns
    proc = _sweep(tmp_path, "traces=false", "skip_existing=true")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count("skipped:") == 1
    assert (tmp_path / "0" / "metrics.csv").stat().st_mtime_ns == kept
    assert pd.read_csv(tmp_path / "1" / "metrics.csv")["controller"].item() == "feedforward"
    # a changed config is not a completed job
    proc = _sweep(tmp_path, "traces=false", "skip_existing=true", "seeds=[3]")
    assert proc.returncode == 0 and "skipped:" not in proc.stdout
