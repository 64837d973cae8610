"""Running a sweep: the poses not yet in the table, in batches, on processes or on Dask.

Each task is `thesis.sweep.run_batch(listing, poses, settings)`: one machine
booted for a batch of poses. Tasks go to
- `LocalBackend`: a process pool on this machine (every core by default), or
- `DaskBackend`: a Dask distributed cluster, either an existing scheduler
  (`tcp://HOST:PORT`, whose workers have this project installed) or a
  `LocalCluster` of N worker processes started for the sweep.
Rows go into the table as each task finishes (in the order they finish), with
a progress bar. Nothing is scheduled here: the pool or Dask does it.
"""
from __future__ import annotations

import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures import as_completed as futures_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from thesis.sweep import SweepSettings, failure_row, pose_key, run_batch

MAX_BATCH = 40


class WorkerLost(RuntimeError):
    """The process pool broke (a worker died): the rows so far are in the table."""


@dataclass(frozen=True)
class Task:
    listing: str
    poses: tuple                  # of pose tuples


def pending_tasks(poses, listings, done: set, batch: int | None = None, workers: int = 1) -> list[Task]:
    """Batches of the (listing, pose) pairs whose rows are not in the table yet."""
    todo = {listing: [] for listing in listings}
    seen = set(done)
    for listing in listings:
        for pose in poses:
            pose = tuple(float(v) for v in pose)
            key = pose_key(listing, pose)
            if key not in seen:
                seen.add(key)
                todo[listing].append(pose)
    total = sum(len(v) for v in todo.values())
    size = batch or default_batch(total, workers)
    tasks = []
    for listing in listings:
        items = todo[listing]
        tasks += [Task(listing, tuple(items[i:i + size])) for i in range(0, len(items), size)]
    return tasks


def default_batch(total: int, workers: int) -> int:
    """Up to MAX_BATCH poses a task, and at least about four tasks a worker (so the work spreads)."""
    return max(1, min(MAX_BATCH, math.ceil(total / (4 * max(1, workers)))))


def _task(task: Task, settings: SweepSettings):
    return run_batch(task.listing, task.poses, settings)


class LocalBackend:
    """A pool of worker processes on this machine."""

    def __init__(self, jobs: int | None = None) -> None:
        self.workers = jobs or os.cpu_count() or 1
        self.pool = ProcessPoolExecutor(self.workers)
        self.name = f"{self.workers} local process{'es' if self.workers != 1 else ''}"

    def submit(self, task: Task, settings: SweepSettings):
        return self.pool.submit(_task, task, settings)

    def as_completed(self, futures):
        return futures_completed(futures)

    def close(self, cancel: bool = False) -> None:
        self.pool.shutdown(wait=not cancel, cancel_futures=cancel)


class DaskBackend:
    """A Dask distributed client: to a scheduler's address, or to a LocalCluster of `workers` processes."""

    def __init__(self, scheduler: str | None = None, workers: int | None = None) -> None:
        from distributed import Client, LocalCluster

        self.cluster = None
        if scheduler:
            self.client = Client(scheduler, timeout="20s")
            self.name = f"Dask scheduler {scheduler}"
        else:
            self.cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                        processes=True, dashboard_address=None)
            self.client = Client(self.cluster)
            self.name = f"Dask LocalCluster of {workers} worker{'s' if workers != 1 else ''}"
        self.workers = max(1, sum(self.client.nthreads().values()))

    def submit(self, task: Task, settings: SweepSettings):
        # pure=False: a task is an experiment, never served from another's result
        return self.client.submit(_task, task, settings, pure=False)

    def as_completed(self, futures):
        from distributed import as_completed
        return as_completed(futures)

    def close(self, cancel: bool = False) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


class Progress:
    """A tqdm bar over the poses, with the outcome counts so far (or nothing)."""

    def __init__(self, total: int, enabled: bool, description: str = "poses") -> None:
        self.bar = None
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:           # the sweep extra is not installed: no bar
                return
            self.bar = tqdm(total=total, unit="pose", desc=description, smoothing=0.05, dynamic_ncols=True)

    def update(self, rows, counts: dict) -> None:
        if self.bar is not None:
            self.bar.update(len(rows))
            self.bar.set_postfix_str(" ".join(f"{k}={v}" for k, v in sorted(counts.items())), refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_tasks(tasks, settings: SweepSettings, backend, table, progress: Progress,
              stop_after: float | None = None) -> int:
    """Submit every task, put rows in the table as tasks finish: the number of rows added.

    stop_after (seconds): stop taking results after that long (the caller then closes the
    backend with cancel=True); the table keeps what arrived, and a later run resumes.

    A task that fails as a whole (its worker lost) is recorded as crashed poses,
    except when a local pool breaks (then every pending task would fail with it):
    that raises WorkerLost, the table keeping what has arrived.
    """
    deadline = None if stop_after is None else time.perf_counter() + stop_after
    futures = {backend.submit(task, settings): task for task in tasks}
    added = 0
    for future in backend.as_completed(list(futures)):
        if deadline is not None and time.perf_counter() > deadline:
            break
        task = futures[future]
        try:
            rows = future.result()
        except BrokenProcessPool as exc:
            raise WorkerLost(f"a worker process died ({exc})") from None
        except Exception as exc:
            error = f"task failed: {type(exc).__name__}: {exc}".replace("\n", " ")
            rows = [failure_row(task.listing, pose, settings, error, 0.0) for pose in task.poses]
        table.add(rows)
        added += len(rows)
        progress.update(rows, table.counts)
    return added
