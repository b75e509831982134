"""evaluate_index on a Dask cluster: the retrieval benchmark by label of
docs/search.md ("Retrieval benchmark by label"), as ``motionsim index
evaluate`` runs it.

The library's run in its three steps (motionsim/jobs/retrieval_job.h): the
client plans (checks the request, reads the manifest and the index, chooses
the queries: the errors of ``motionsim index evaluate``), the workers score
ranges of the plan's queries on their copy of the index (each query on one
thread, as the single-process run scores it), and the client finishes from
every query's scores in plan order. So the result is the single-process
result, every number bit for bit, whatever the workers or the task size.
"""
from __future__ import annotations

import math
import time

import numpy as np

from motionsim import _core

from . import _errors, _run
from ._search import _index_source, _open_index

_DEFAULTS = _core._retrieval_defaults()  # the library's request defaults, not copies


def _score_queries(index_source, work, begin, end, threads):
    """Scores queries [begin, end) of a plan's work (on a worker)."""
    index = _open_index(index_source)
    return {"begin": begin, "scores": index._retrieval_scores(work, begin, end, threads)}


def evaluate_index(index, labels, client=None, *, label_column=_DEFAULTS["label_column"],
                   ignore_unlabelled=_DEFAULTS["ignore_unlabelled"], k=_DEFAULTS["k"], shortlist=None,
                   queries=None, seed=_DEFAULTS["seed"], band=None, bootstrap=_DEFAULTS["bootstrap"],
                   queries_per_task=None, ship="auto", scheduler=None, workers=None, progress=None, timeout=None,
                   threads_per_task=1, report=None):
    """The retrieval benchmark by label on a Dask cluster: exactly the
    ``motionsim.evaluate_index`` result (``motionsim index evaluate
    INDEX --labels LABELS``), with its queries spread over the workers.

    Parameters
    ----------
    index : path
        The library index (.msidx). The client reads it to plan (as the
        manifest); the workers read it at this path or get its bytes
        (``ship``).
    labels : path
        The manifest (CSV: a 'file' column and a label column).
    label_column, ignore_unlabelled, k, shortlist, queries, seed, band, bootstrap
        As for ``motionsim.evaluate_index`` (``motionsim index evaluate
        --help``).
    queries_per_task : int or None
        Queries scored per task (default: the queries cut into about four
        tasks per worker thread, at most 64 queries each).
    report : RunReport or None
        Filled with the run's stats.

    Returns
    -------
    motionsim.Retrieval
        ``.to_dict()`` (the ``--json`` document), ``.to_text()``,
        ``.to_frame()``, ``.write_report(dir)``; ``seconds`` is the
        client's wall time from planning to the result.
    """
    from ._cluster import connected, total_threads  # noqa: PLC0415

    start = time.perf_counter()
    if queries_per_task is not None and queries_per_task < 1:
        raise _errors.usage("queries_per_task must be 1 or more")
    plan = _core._retrieval_plan(index, labels, label_column=label_column, ignore_unlabelled=ignore_unlabelled,
                                 k=k, shortlist=shortlist, queries=queries, seed=seed, band=band,
                                 bootstrap=bootstrap)
    work = plan.work
    count = work.queries
    with connected(client, scheduler, workers) as active:
        if queries_per_task is None:
            queries_per_task = max(1, min(64, math.ceil(count / (4 * total_threads(active)))))
        source = _index_source(active, index, ship)
        [shipped_work] = active.scatter([work], broadcast=True, hash=False)
        parts = {}

        def tasks():
            for begin in range(0, count, queries_per_task):
                end = min(begin + queries_per_task, count)
                yield (f"retrieval-{begin}", _score_queries, (source, shipped_work, begin, end, threads_per_task),
                       end - begin)

        def on_result(value):
            parts[value["begin"]] = value["scores"]

        stats = _run.run_tasks(active, tasks(), on_result, label="queries", total_units=count, progress=progress,
                               timeout=timeout)
    scores = np.concatenate([parts[b] for b in sorted(parts)])  # a plan has at least one query
    result = _core._retrieval_finish(plan, scores, time.perf_counter() - start)
    if report is not None:
        report.stats.merge(stats)
    return result
