"""A non-editable install (the wheel) ships the configs and the RAO table, and the app finds them."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """A wheel built from a copy of the sources (a build/ folder left in the repo could leak stale files)."""
    src, out = tmp_path_factory.mktemp("src") / "ahc", tmp_path_factory.mktemp("wheel")
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(
        ".git", ".venv*", "build", "dist", "runs", "*.egg-info", "__pycache__", ".pytest_cache"))
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(src)],
        check=True, capture_output=True, timeout=300,
    )
    return next(out.glob("ahc-*.whl"))


def test_wheel_contains_configs_and_data(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for path in REPO.joinpath("conf").rglob("*.yaml"):
        assert f"ahc/conf/{path.relative_to(REPO / 'conf').as_posix()}" in names
    assert "ahc/data/kcs_rao.csv" in names
    for path in REPO.joinpath("ahc", "data", "policies").rglob("*"):
        if path.is_file():
            assert path.relative_to(REPO).as_posix() in names


def test_every_package_is_listed(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    for init in REPO.joinpath("ahc").rglob("__init__.py"):
        assert init.relative_to(REPO).as_posix() in names, f"{init.parent} is missing from pyproject's packages"


def test_installed_wheel_runs_the_app_outside_the_repo(wheel, tmp_path):
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(wheel)],
                   check=True, capture_output=True, timeout=300)
    for i, (app, args, result) in enumerate((
        ("simulate", "'sea_state=slight', 'waves.duration=100'", "heave_stats.csv"),
        ("evaluate", "'sea_state=slight', 'waves.duration=100', 'controller=lqi', 'scenario=noise_low'", "metrics.csv"),
        ("evaluate", "'sea_state=slight', 'waves.duration=100', 'controller=ddpg'", "metrics.csv"),
    )):
        code = (
            f"import ahc.apps.{app} as s, pathlib; assert 'site' in pathlib.Path(s.__file__).parts, s.__file__;"
            f"import sys; sys.argv = ['ahc-{app}', {args}, 'hydra.run.dir=run{i}'];"
            "s.main()"
        )
        proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                              env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"})
        assert proc.returncode == 0, proc.stderr
        assert (tmp_path / f"run{i}" / result).is_file()
