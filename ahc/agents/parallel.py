"""Splitting a batch of independent runs among processes: contiguous blocks, the first in this process and each
other in a forked child (the callable and its closure are inherited, not pickled; each child's result is sent
back through a pipe), for work that is sequential in time and independent across runs (the imitation's teacher:
one QP per run and step). Forking needs a POSIX system; one worker forks nothing."""

from __future__ import annotations

import multiprocessing
import traceback
from collections.abc import Callable
from typing import TypeVar

import numpy as np

T = TypeVar("T")


def blocks(n_runs: int, workers: int) -> list[slice]:
    """Contiguous slices covering runs 0..n_runs-1, min(workers, n_runs) of them, sizes differing by at most 1."""
    edges = np.linspace(0, n_runs, min(workers, n_runs) + 1).round().astype(int)
    return [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:])]


def run_blocks(fn: Callable[[slice], T], n_runs: int, workers: int) -> list[T]:
    """[fn(block) for block in blocks(n_runs, workers)], the first block here and the others in forked processes
    at the same time; an exception in a child is raised here with its traceback, and after any error the
    children still running are stopped."""
    parts = blocks(n_runs, workers)
    if len(parts) == 1:
        return [fn(parts[0])]
    ctx = multiprocessing.get_context("fork")
    children = []
    for part in parts[1:]:
        receive, send = ctx.Pipe(duplex=False)
        child = ctx.Process(target=_child, args=(fn, part, send), daemon=True)
        child.start()
        send.close()
        children.append((child, receive, part))
    failed = True
    try:
        results = [fn(parts[0])]
        for child, receive, part in children:
            try:
                ok, value = receive.recv()
            except EOFError:
                ok, value = False, "it exited without a result"
            if not ok:
                raise RuntimeError(f"the worker for runs {part.start}..{part.stop - 1} failed: {value}")
            results.append(value)
        failed = False
        return results
    finally:
        for child, _, _ in children:
            if failed:
                child.terminate()
            child.join()


def _child(fn: Callable[[slice], T], part: slice, send) -> None:
    try:
        send.send((True, fn(part)))
    except BaseException:  # noqa: BLE001 - reported to the parent, which raises it
        send.send((False, traceback.format_exc()))
    finally:
        send.close()
