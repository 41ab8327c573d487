"""Studies on a Dask cluster.

Each task flies a range of cases in Rust on as many threads as it reserves (one, by
default: ``threads_per_task``), from plain data (the study file's text, its folder and the
range), so any worker can run any task and a rerun after a lost worker gives the same rows.

Examples
--------
>>> from dask.distributed import Client, LocalCluster           # doctest: +SKIP
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))  # doctest: +SKIP
>>> table = samara.dask.run_study("studies/case2-grid.toml", client)  # doctest: +SKIP
"""

from __future__ import annotations

import math
import os
import time
from typing import List, Optional, Tuple, Union

import pyarrow as pa

from . import _samara
from ._batch import study_source, study_table

__all__ = ["run_study", "submit_study", "gather_study", "plan_chunks"]

# A task should take at least this long, so scheduling overhead stays small.
MIN_TASK_S = 0.01


def _run_range(text: str, base_dir: str, origin: str, start: int, stop: int, threads: int) -> pa.Table:
    study = _samara.Study.from_toml(text, base_dir, origin)
    return study_table(_samara.run_cases(study, start, stop, threads))


def plan_chunks(study: "_samara.Study", workers: int, chunk: Optional[int] = None) -> List[Tuple[int, int]]:
    """The case ranges of a study's tasks.

    Without ``chunk``, one case is timed here and the chunk is the larger of what makes a
    task last ``MIN_TASK_S`` and a quarter of each worker's share (so tasks balance and short
    flights are batched).
    """
    n = len(study)
    if n == 0:
        return []
    if chunk is None:
        start = time.perf_counter()
        _samara.run_cases(study, 0, 1, 1)
        per_case = max(time.perf_counter() - start, 1e-6)
        chunk = max(math.ceil(MIN_TASK_S / per_case), math.ceil(n / (4 * max(workers, 1))))
    if chunk < 1:
        raise ValueError(f"chunk must be at least 1, not {chunk}")
    return [(a, min(a + chunk, n)) for a in range(0, n, chunk)]


def submit_study(study: Union[str, os.PathLike], client, chunk: Optional[int] = None, threads_per_task: int = 1):
    """Submit a study's tasks to ``client``; returns the futures in case order.

    See :func:`run_study`; :func:`gather_study` collects the table.
    """
    text, base_dir, origin = study_source(study)
    st = _samara.Study.from_toml(text, base_dir, origin)
    workers = len(client.scheduler_info().get("workers", {})) or 1
    ranges = plan_chunks(st, workers, chunk)
    tag = st.fingerprint()
    futures = [
        client.submit(
            _run_range, text, base_dir, origin, a, b, threads_per_task,
            key=f"samara-{tag}-{a}-{b}-{threads_per_task}",
        )
        for a, b in ranges
    ]
    return futures


def gather_study(client, futures) -> pa.Table:
    """The table of submitted tasks, in case order."""
    tables = client.gather(futures)
    return pa.concat_tables(tables)


def run_study(study: Union[str, os.PathLike], client, chunk: Optional[int] = None, threads_per_task: int = 1) -> pa.Table:
    """Fly every case of a study on a Dask cluster.

    Parameters
    ----------
    study : str or path
        A study file's path, or its TOML text.
    client : distributed.Client
        The cluster's client.
    chunk : int, optional
        Cases per task (default: see :func:`plan_chunks`).
    threads_per_task : int, default 1
        Threads each task flies on; match it to the worker's ``threads_per_worker`` share
        (with ``nthreads=k`` workers and ``threads_per_task=k``, one task per worker).

    Returns
    -------
    pyarrow.Table
        The same table, bit for bit, as :func:`samara.run_batch` of the study (apart from
        ``wall_time_s``, which is measured).
    """
    return gather_study(client, submit_study(study, client, chunk, threads_per_task))
