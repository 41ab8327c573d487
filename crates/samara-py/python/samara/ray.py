"""Studies on a Ray cluster.

Each task flies a range of cases in Rust and reserves as many CPUs as it uses threads
(``num_cpus``), from plain data (the study file's text, its folder and the range).

Examples
--------
>>> import ray; ray.init(num_cpus=2)                                  # doctest: +SKIP
>>> table = samara.ray.run_study("studies/case2-grid.toml")          # doctest: +SKIP
"""

from __future__ import annotations

import os
from typing import Optional, Union

import pyarrow as pa

from . import _samara
from ._batch import study_source
from .dask import _run_range, plan_chunks

__all__ = ["run_study"]


def run_study(study: Union[str, os.PathLike], chunk: Optional[int] = None, num_cpus: int = 1) -> pa.Table:
    """Fly every case of a study on the Ray cluster this process is connected to.

    Parameters
    ----------
    study : str or path
        A study file's path, or its TOML text.
    chunk : int, optional
        Cases per task (default: as :func:`samara.dask.plan_chunks`).
    num_cpus : int, default 1
        CPUs each task reserves; it flies on that many threads, so Ray never oversubscribes.

    Returns
    -------
    pyarrow.Table
        The same table, bit for bit, as :func:`samara.run_batch` of the study (apart from
        ``wall_time_s``).
    """
    import ray

    if not ray.is_initialized():
        ray.init()
    text, base_dir, origin = study_source(study)
    st = _samara.Study.from_toml(text, base_dir, origin)
    cpus = int(ray.cluster_resources().get("CPU", 1))
    ranges = plan_chunks(st, max(cpus // max(num_cpus, 1), 1), chunk)
    task = ray.remote(num_cpus=num_cpus, max_retries=3)(_run_range)
    refs = [task.remote(text, base_dir, origin, a, b, num_cpus) for a, b in ranges]
    return pa.concat_tables(ray.get(refs))
