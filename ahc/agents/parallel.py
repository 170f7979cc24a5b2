"""Work split among processes: ``Workers`` keeps forked children for many calls, and ``run_blocks`` splits one
batch of independent runs into contiguous blocks, the first in this process and each other in a forked child. The
callable and its closure are inherited by the fork, not pickled; call arguments and results go through pipes. For
work that is sequential in time and independent across runs (the imitation's teacher: one QP per run and step; the
polish's episodes). Each child runs torch on one thread: a fork inherits none of the parent's OpenMP threads, and a
parallel region that waits on them would never end. Forking needs a POSIX system; one worker forks nothing."""

from __future__ import annotations

import multiprocessing
import traceback
from collections.abc import Callable
from typing import Generic, TypeVar

import numpy as np
import torch

from ahc.config_keys import check_count

T = TypeVar("T")


def blocks(n_runs: int, workers: int) -> list[slice]:
    """Contiguous slices covering runs 0..n_runs-1, min(workers, n_runs) of them, sizes differing by at most 1."""
    edges = np.linspace(0, n_runs, min(workers, n_runs) + 1).round().astype(int)
    return [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:])]


class Workers(Generic[T]):
    """``count`` workers for repeated calls: inside ``with Workers(fn, count) as workers``, ``workers.call(*args)``
    returns [fn(0, *args), ..., fn(count - 1, *args)], worker 0 in this process and each other in its own child,
    all at the same time. The children are forked once, on entry: each keeps fn's closure as it was then, and later
    calls send it only ``args``. An error in a child is raised here with its traceback, naming the worker by
    ``name(worker)``; on leaving, the children are told to stop, or stopped at once after an error."""

    def __init__(self, fn: Callable[..., T], count: int, name: Callable[[int], str] = lambda w: f"worker {w}"):
        self.fn, self.count, self.name = fn, check_count(count, "workers"), name
        self._children: list = []

    def __enter__(self) -> Workers[T]:
        ctx = multiprocessing.get_context("fork")
        try:
            for worker in range(1, self.count):
                here, there = ctx.Pipe()
                child = ctx.Process(target=_serve, args=(self.fn, worker, there), daemon=True)
                child.start()
                there.close()
                self._children.append((child, here))
        except BaseException:
            self.__exit__(RuntimeError, None, None)
            raise
        return self

    def call(self, *args) -> list[T]:
        for _, pipe in self._children:
            pipe.send(args)
        results = [self.fn(0, *args)]
        for worker, (_, pipe) in enumerate(self._children, start=1):
            try:
                ok, value = pipe.recv()
            except EOFError:
                ok, value = False, "it exited without a result"
            if not ok:
                raise RuntimeError(f"{self.name(worker)} failed: {value}")
            results.append(value)
        return results

    def __exit__(self, error_type, error, trace) -> None:
        for child, pipe in self._children:
            if error_type is None:
                pipe.send(None)
            else:
                child.terminate()
        for child, pipe in self._children:
            child.join()
            pipe.close()
        self._children = []


def run_blocks(fn: Callable[[slice], T], n_runs: int, workers: int) -> list[T]:
    """[fn(block) for block in blocks(n_runs, workers)], the first block here and the others in forked processes
    at the same time; an exception in a child is raised here with its traceback, and after any error the
    children still running are stopped."""
    parts = blocks(n_runs, workers)
    with Workers(lambda worker: fn(parts[worker]), len(parts),
                 name=lambda w: f"the worker for runs {parts[w].start}..{parts[w].stop - 1}") as pool:
        return pool.call()


def _serve(fn: Callable[..., T], worker: int, pipe) -> None:
    """A child's loop: fn(worker, *args) for each ``args`` received, until None, the pipe's end or an error."""
    torch.set_num_threads(1)
    while True:
        try:
            args = pipe.recv()
        except EOFError:
            break
        if args is None:
            break
        try:
            pipe.send((True, fn(worker, *args)))
        except BaseException:  # noqa: BLE001 - reported to the parent, which raises it
            pipe.send((False, traceback.format_exc()))
            break
    pipe.close()
