"""motionsim.distributed: similarity matrices, the paper's evaluation, library
indexes and search on a Dask cluster, with the single-process results bit
for bit.

    from motionsim import distributed
    result = distributed.pairwise("library/", "angular", band=0.1)   # LocalCluster on this machine
    result.matrix, result.clips

    from distributed import Client
    with Client("tcp://scheduler:8786") as client:                  # an existing cluster
        evaluation = distributed.evaluate("takes/", client=client)
        print(evaluation.to_json())                                 # as `motionsim evaluate --json`

Functions
    pairwise(paths, metric, warp="dtw", client=None, ...) -> PairwiseResult
        all pairs of a library, or a block of queries x library;
    evaluate(paths, client=None, ...) -> motionsim.Evaluation
        exactly motionsim.evaluate's result (Tables 2-3, being measured, vary);
    build_index(paths, out, client=None, ...) -> IndexBuildReport
        the index `motionsim index build` writes;
    search(queries, index, client=None, ...) -> [dict, ...]
        per query the document of `motionsim search --json`;
    evaluate_index(index, labels, client=None, ...) -> motionsim.Retrieval
        exactly motionsim.evaluate_index's result (`motionsim index evaluate`).

``client=None`` starts a LocalCluster of worker processes on 127.0.0.1 (one
per core, no dashboard) for the call and shuts it down after; otherwise the
given ``distributed.Client`` is used (a LocalCluster, ``dask-scheduler`` /
``dask-worker`` processes, dask-kubernetes, dask-jobqueue ...).

How the work is split: tasks of about ``batch_size`` pairs (pairwise: tiles
of sqrt(batch_size) x sqrt(batch_size) clips), one movement (evaluate), a
few files (build_index), one shard of the index for one query (search,
merged exactly) or a range of queries (evaluate_index), each run by the C++ core with the GIL released. Every number is computed by
the library; results are written by pair index, so they depend neither on
the worker count nor on the task size.

Where workers get the clips (``ship``): by path (the same path on every
worker: a shared or network filesystem), by URL (``s3://``, ``gs://``,
``http://``: read by the workers through fsspec, with the filesystem's
package installed on them), or as bytes read by the client and shipped
through the scheduler ("auto": paths that every worker can see go as paths,
the others as bytes).

Faults: a worker that dies costs only its unfinished tasks, which the
scheduler re-runs elsewhere; results already collected are kept. A file that
fails to load is reported by name (``.failed``; for evaluate its movement is
left out with a warning) and the rest of the work completes.

The same from a shell: ``python3 -m motionsim.distributed
pairwise|evaluate|search|index|index-evaluate ... [--scheduler ADDRESS] [--workers N]``
(see docs/distributed.md).
"""
from ._cluster import start_local_cluster
from ._evaluate import evaluate
from ._pairwise import PairwiseResult, pairwise
from ._retrieval import evaluate_index
from ._run import Failure, RunReport, RunStats, TaskRecord
from ._search import IndexBuildReport, build_index, search

__all__ = [
    "Failure",
    "IndexBuildReport",
    "PairwiseResult",
    "RunReport",
    "RunStats",
    "TaskRecord",
    "build_index",
    "evaluate",
    "evaluate_index",
    "pairwise",
    "search",
    "start_local_cluster",
]
