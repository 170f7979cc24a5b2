"""The run record's provenance (`ahc.runinfo`): the commit, and whether the code that ran was the commit's."""

import shutil
import subprocess

import pytest

from ahc.runinfo import git_commit, git_dirty

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="needs git")


def _git(repo, *args):
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=repo, check=True,
                   capture_output=True)


def test_a_run_records_whether_tracked_files_differ_from_its_commit(tmp_path):
    assert git_commit(tmp_path) is None and git_dirty(tmp_path) is None  # not a checkout
    _git(tmp_path, "init", "-q")
    (tmp_path / "law.py").write_text("gain = 1\n")
    _git(tmp_path, "add", "law.py")
    _git(tmp_path, "commit", "-q", "-m", "law")
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=tmp_path, capture_output=True, text=True).stdout.strip()
    assert git_commit(tmp_path) == head and git_dirty(tmp_path) is False
    (tmp_path / "notes.txt").write_text("untracked\n")  # an untracked file is not the run's code
    assert git_dirty(tmp_path) is False
    (tmp_path / "law.py").write_text("gain = 2\n")
    assert git_dirty(tmp_path) is True and git_commit(tmp_path) == head
