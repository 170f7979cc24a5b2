"""Shared fixtures: the paper's reference data (../shared/reference or $AHC_REFERENCE_DIR), and the apps
run in this process."""

import importlib
import io
import os
import sys
import traceback
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]


def reference_path(name: str) -> Path:
    """A file of the reference folder, or pytest.skip when it is absent."""
    folder = Path(os.environ.get("AHC_REFERENCE_DIR", REPO.parent / "shared" / "reference"))
    path = folder / name
    if not path.is_file():
        pytest.skip(f"reference data {path} not available")
    return path


def reference_heave(sea_state: str) -> np.ndarray:
    """The paper's net winch heave history [m] (100001 samples at 0.1 s): line 2 of the CSV."""
    lines = reference_path(f"net_heave_{sea_state}.csv").read_text().splitlines()
    return np.array([float(v) for v in lines[1].split(",")])


@dataclass(frozen=True)
class AppRun:
    """What a finished app run left: its exit code and its output."""

    returncode: int
    stdout: str
    stderr: str


def run_app(app: str, *argv: str) -> AppRun:
    """``ahc-<app> argv...`` (a Hydra app of ahc.apps) run in this process, as a shell would run it but
    without a new interpreter's imports (about 15 s here); an error exits 1 with Hydra's message on stderr."""
    main = importlib.import_module(f"ahc.apps.{app}").main
    out, err, saved = io.StringIO(), io.StringIO(), sys.argv
    sys.argv, code = [f"ahc-{app}", *argv], 0
    try:
        with redirect_stdout(out), redirect_stderr(err):
            try:
                main()
            except SystemExit as exit_:
                code = exit_.code if isinstance(exit_.code, int) else 1
            except Exception:  # HYDRA_FULL_ERROR=1: Hydra re-raises instead of reporting
                traceback.print_exc()
                code = 1
    finally:
        sys.argv = saved
    return AppRun(code, out.getvalue(), err.getvalue())
