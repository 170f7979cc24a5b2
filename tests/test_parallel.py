"""Splitting a batch of runs among processes (`ahc.agents.parallel`): contiguous blocks that cover every run once,
each other block in its own process, the results in the blocks' order, and a child's error raised in the parent."""

import multiprocessing
import os
import time

import numpy as np
import pytest

from ahc.agents.parallel import blocks, run_blocks


@pytest.mark.parametrize("n_runs, workers", [(16, 2), (7, 3), (3, 5), (1, 2), (5, 1)])
def test_blocks_cover_every_run_once_in_order_with_sizes_within_one(n_runs, workers):
    parts = blocks(n_runs, workers)
    assert len(parts) == min(workers, n_runs)
    assert np.concatenate([np.arange(n_runs)[p] for p in parts]).tolist() == list(range(n_runs))
    sizes = [p.stop - p.start for p in parts]
    assert min(sizes) >= 1 and max(sizes) - min(sizes) <= 1


def test_each_other_block_runs_in_its_own_process_and_the_results_keep_the_blocks_order():
    data = np.arange(10.0) ** 2
    results = run_blocks(lambda runs: (os.getpid(), data[runs] + 1), 10, 3)
    pids = [pid for pid, _ in results]
    assert pids[0] == os.getpid() and len(set(pids)) == 3
    np.testing.assert_array_equal(np.concatenate([values for _, values in results]), data + 1)


def test_an_error_in_a_worker_is_raised_naming_its_runs_and_the_cause():
    def fn(runs):
        if runs.start > 0:
            raise ValueError("a QP failed")
        return runs.start

    with pytest.raises(RuntimeError, match=r"(?s)the worker for runs 2\.\.3 failed: .*ValueError: a QP failed"):
        run_blocks(fn, 4, 2)


def test_an_error_in_this_process_stops_the_workers():
    """The first block fails here while the other sleeps in its child: the error is raised at once and the child
    is stopped, not left behind."""
    def fn(runs):
        if runs.start == 0:
            raise ValueError("the first block failed")
        time.sleep(60)

    start = time.perf_counter()
    with pytest.raises(ValueError, match="the first block failed"):
        run_blocks(fn, 2, 2)
    assert time.perf_counter() - start < 30 and not multiprocessing.active_children()
