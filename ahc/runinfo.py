"""Run records: atomic writes, and the config, seed and package versions next to every result."""

from __future__ import annotations

import hashlib
import json
import os
import platform
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path

import pandas as pd
from omegaconf import DictConfig, OmegaConf

PACKAGES = ("ahc", "torch", "torchrl", "tensordict", "hydra-core", "rerun-sdk", "pandas", "numpy", "scipy", "numba",
            "daqp", "osqp", "clarabel", "onnxruntime")  # the last four: the MPC's and the bound's QPs, ONNX policies


@contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary path in ``path``'s folder to write to; renamed to ``path`` if the block succeeds,
    deleted otherwise, so readers never see half a file and an existing file survives a failure."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # the permissions of a plainly created file, not mkstemp's 0600
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see `atomic_path`), synced to disk."""
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())


def atomic_write_csv(path: Path, table: pd.DataFrame) -> None:
    atomic_write_bytes(path, table.to_csv(index=False).encode())


def package_versions() -> dict[str, str]:
    out = {"python": sys.version.split()[0], "platform": platform.platform()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


_PACKAGE_DIR = Path(__file__).resolve().parent


def _git(*args: str, cwd: Path) -> str | None:
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True, cwd=cwd).stdout
    except (OSError, subprocess.CalledProcessError):
        return None


def git_commit(cwd: Path = _PACKAGE_DIR) -> str | None:
    """The checkout's HEAD commit, or None outside a git checkout."""
    out = _git("rev-parse", "HEAD", cwd=cwd)
    return None if out is None else out.strip()


def git_dirty(cwd: Path = _PACKAGE_DIR) -> bool | None:
    """Whether tracked files differ from HEAD (the run's code is not the commit's), or None outside a checkout."""
    out = _git("status", "--porcelain", "--untracked-files=no", cwd=cwd)
    return None if out is None else bool(out.strip())


#: Keys that steer how a run is done, not what it computes: left out of `config_hash`.
RUN_CONTROL_KEYS = ("skip_existing",)


def config_hash(cfg: DictConfig) -> str:
    """sha256 of the resolved config's YAML without `RUN_CONTROL_KEYS`: equal hashes, equal runs."""
    values = OmegaConf.to_container(cfg, resolve=True)
    for key in RUN_CONTROL_KEYS:
        values.pop(key, None)
    return hashlib.sha256(OmegaConf.to_yaml(OmegaConf.create(values)).encode()).hexdigest()


def completed_run(out_dir: Path, cfg: DictConfig, result: str) -> bool:
    """Whether out_dir already holds ``result`` (written last, atomically) from a run of this very
    config (run.json's config_sha256): a re-run sweep can then skip the job."""
    out_dir = Path(out_dir)
    try:
        record = json.loads((out_dir / "run.json").read_text())
    except (OSError, ValueError):
        return False
    return (out_dir / result).is_file() and record.get("config_sha256") == config_hash(cfg)


def write_run_record(out_dir: Path, cfg: DictConfig, seed: int) -> None:
    """config.yaml (resolved) and run.json (seed, config hash, versions, commit and whether tracked files differ
    from it, command line) in out_dir."""
    out_dir = Path(out_dir)
    atomic_write_bytes(out_dir / "config.yaml", OmegaConf.to_yaml(cfg, resolve=True).encode())
    record = {"seed": seed, "config_sha256": config_hash(cfg), "versions": package_versions(),
              "git_commit": git_commit(), "git_dirty": git_dirty(), "argv": sys.argv}
    atomic_write_bytes(out_dir / "run.json", json.dumps(record, indent=2).encode())
