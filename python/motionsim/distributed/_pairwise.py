"""pairwise: a similarity matrix computed in tiles on a Dask cluster."""
from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

import motionsim
from motionsim import _core

from . import _clips, _errors, _run, _sources

DEFAULT_BATCH_PAIRS = 1024


@dataclasses.dataclass
class PairwiseResult:
    """A similarity matrix: ``matrix[row, column]`` is library clip ``column``
    brought onto clip ``row`` (of the library, or the row-th query) and
    scored by ``metric``; NaN where either clip failed (see ``failed``)."""
    matrix: np.ndarray
    clips: list          # column names: library clip names (file names without extension)
    paths: list          # the library's paths, in column order
    metric: str
    queries: list        # row names of a queries x library block; None for the library against itself
    query_paths: list
    symmetric: bool      # the library against itself, each unordered pair computed once
    failed: list         # Failure per input that could not be loaded or used, by path
    stats: _run.RunStats

    @property
    def rows(self):
        """Row names: the queries', or the library's."""
        return self.clips if self.queries is None else self.queries

    def to_json_dict(self):
        """The document ``python3 -m motionsim.distributed pairwise --json``
        prints: {"clips", "metric", "matrix"} (null for NaN), plus "paths",
        "queries" and "query_paths" (for a block), "symmetric" and "failed"."""
        def cell(value):
            return None if math.isnan(value) else value

        out = {"clips": list(self.clips), "metric": self.metric,
               "matrix": [[cell(v) for v in row] for row in self.matrix.tolist()],
               "paths": list(self.paths)}
        if self.queries is not None:
            out["queries"] = list(self.queries)
            out["query_paths"] = list(self.query_paths)
        out["symmetric"] = self.symmetric
        out["failed"] = [dataclasses.asdict(f) for f in self.failed]
        return out


def _score_tile(spec, tile, sources, ids, pairs):
    """On a worker: loads the tile's clips (cached per process), checks their
    joints, and scores the pairs whose clips both loaded (NaN otherwise)."""
    motions, index, failed = [], {}, []
    for local, source in enumerate(sources):
        try:
            motion = _clips.load_clip(source, spec["joint_map"])
            _core._check_pairwise_clip(motion, spec["joints"])
        except _clips.LoadFailure as failure:
            failed.append((ids[local], failure.code, failure.message))
            continue
        except motionsim.Error as error:
            failed.append((ids[local], error.code, str(error)))
            continue
        index[local] = len(motions)
        motions.append(motion)
    scores = np.full(len(pairs), np.nan)
    usable = [p for p, (a, b) in enumerate(pairs) if a in index and b in index]
    if usable:
        batch = np.array([[index[pairs[p][0]], index[pairs[p][1]]] for p in usable], dtype=np.int64)
        values = motionsim.score_pairs(motions, batch, metrics=[spec["metric"]], warp=spec["warp"], utw=spec["utw"],
                                       joints=spec["joints"], band=spec["band"], threads=spec["threads"])
        scores[usable] = values[:, 0]
    return {"tile": tile, "scores": scores, "failed": failed}


def _tiles(rows, columns, symmetric, side):
    """(row indices, column indices) per tile of side `side`; with
    `symmetric`, only the tiles on and above the diagonal."""
    for r0 in range(0, rows, side):
        r_ids = list(range(r0, min(r0 + side, rows)))
        for c0 in range(r0 if symmetric else 0, columns, side):
            c_ids = list(range(c0, min(c0 + side, columns)))
            if symmetric and c_ids[-1] < r_ids[0]:
                continue
            yield r_ids, c_ids


def pairwise(paths_or_index, metric="angular", warp="dtw", client=None, *, queries=None, utw="slerp", band=None,
             joints=None, joint_map=None, symmetric=True, batch_size=None, ship="auto", scheduler=None, workers=None,
             progress=None, timeout=None, threads_per_task=1):
    """The similarity matrix of a motion library under one metric, computed
    on a Dask cluster: the same numbers as ``motionsim.pairwise`` on the
    loaded clips, whatever the number of workers and the batch size.

    Parameters
    ----------
    paths_or_index : path, folder, URL, a sequence of them, or an index
        The library: BVH/FBX files, folders of them (not recursive; sorted by
        file name as ``motionsim evaluate`` sorts takes), or object-store
        URLs (``s3://...``, read by the workers through fsspec). Or a
        library index (``.msidx``): its clips, each pair scored as library
        search scores a clip against a query (metric angular or position,
        the DTW cost and distance, or a correlation metric as --rerank
        computes it; warp "dtw"; the same as the index's pair_scores in one
        process).
    metric : str
        One metric name (motionsim.METRICS).
    warp : {"dtw", "utw", "none"}
        How each column clip is brought onto its row clip, as for compare.
    client : distributed.Client or None
        The cluster to run on; None starts a LocalCluster on this machine
        (``workers`` processes, default one per core) and shuts it down after.
    queries : paths or None
        None: the library against itself (n x n). Otherwise the block of the
        queries (rows) against the library (columns).
    utw, band, joints
        As for motionsim.compare (band: Sakoe-Chiba band of the DTW).
    joint_map : mapping, CSV path or None
        One joint map for every clip (as for motionsim.load).
    symmetric : bool
        Library against itself: compute each unordered pair once (entries on
        and above the diagonal, entry (i, j) = clip j onto clip i) and mirror
        it; False computes every ordered pair (DTW does not commute).
    batch_size : int or None
        Pairs per task (default 1024): tiles of about sqrt(batch_size) rows
        by as many columns, so each task loads few clips and the scheduler's
        per-task cost is small beside the task's work.
    ship : {"auto", "path", "bytes"}
        How the workers get the clips: "path": they read the paths (a
        filesystem mounted alike on every worker, or URLs); "bytes": the
        client reads the files and ships their bytes; "auto": paths every
        worker can see go as paths, the others as bytes.
    scheduler : str or None
        Address of a running scheduler (``tcp://host:8786``), instead of
        ``client``.
    progress : bool or None
        Progress on stderr (None: when stderr is a terminal).
    timeout : float or None
        Seconds before the run is abandoned (TimeoutError).
    threads_per_task : int
        Threads the C++ core uses inside each task (default 1: Dask's worker
        threads are the parallelism).

    Returns
    -------
    PairwiseResult
        ``.matrix`` (rows x columns float64), ``.clips`` (column names),
        ``.rows``, ``.failed`` (inputs that could not be loaded or lack a
        joint, by path: their rows and columns are NaN; the rest is computed),
        ``.stats``, ``.to_json_dict()``.
    """
    from ._cluster import connected  # noqa: PLC0415

    if metric not in motionsim.METRICS:
        raise _errors.usage(f"unknown metric '{metric}'; valid metrics: {', '.join(motionsim.METRICS)}")
    if warp not in ("dtw", "utw", "none"):
        raise _errors.usage(f"unknown warp '{warp}' (expected utw, none or dtw)")
    if utw not in ("slerp", "euler"):
        raise _errors.usage(f"unknown utw mode '{utw}' (expected slerp or euler)")
    if band is not None and not (band > 0 and math.isfinite(band)):
        raise _errors.usage("band must be a positive fraction of the longer clip")
    batch_size = DEFAULT_BATCH_PAIRS if batch_size is None else int(batch_size)
    if batch_size < 1:
        raise _errors.usage("batch_size must be 1 or more")
    if threads_per_task < 0:
        raise _errors.usage("threads_per_task must be 0 (all cores) or more")
    if ship not in ("auto", "path", "bytes"):
        raise _errors.usage(f"unknown ship mode '{ship}' (expected auto, path or bytes)")
    if isinstance(paths_or_index, (str, os.PathLike)) and os.fspath(paths_or_index).endswith(".msidx"):
        return _index_pairwise(os.fspath(paths_or_index), metric, warp, client, queries=queries, band=band,
                               symmetric=symmetric, batch_size=batch_size, ship=ship, scheduler=scheduler,
                               workers=workers, progress=progress, timeout=timeout, threads_per_task=threads_per_task)
    library = _sources.collect(paths_or_index)
    query_paths = None if queries is None else _sources.collect(queries)
    all_paths = library + (query_paths or [])
    spec = {"metric": metric, "warp": warp, "utw": utw, "band": band, "joints": joints,
            "joint_map": _sources.portable_joint_map(joint_map), "threads": threads_per_task}
    side = max(1, math.isqrt(batch_size))
    n = len(library)
    rows = n if query_paths is None else len(query_paths)
    offset = 0 if query_paths is None else n
    square = query_paths is None and symmetric

    with connected(client, scheduler, workers) as active:
        sources = _sources.ship(active, all_paths, ship)
        tiles = {}

        def tasks():
            for number, (r_ids, c_ids) in enumerate(_tiles(rows, n, square, side)):
                cells = [(r, c) for r in r_ids for c in c_ids if not square or c >= r]
                clip_ids = sorted({offset + r for r in r_ids} | set(c_ids))
                local = {clip: i for i, clip in enumerate(clip_ids)}
                # Each pair: the column clip brought onto the row clip.
                pairs = [(local[c], local[offset + r]) for r, c in cells]
                tiles[number] = (np.array([r for r, _ in cells], dtype=np.int64),
                                 np.array([c for _, c in cells], dtype=np.int64))
                yield (f"pairs-{number}", _score_tile,
                       (spec, number, [sources[c] for c in clip_ids], clip_ids, pairs), len(pairs))

        total = rows * (rows + 1) // 2 if square else rows * n
        matrix = np.full((rows, n), np.nan)
        failed = {}

        def on_result(value):
            r_index, c_index = tiles.pop(value["tile"])
            matrix[r_index, c_index] = value["scores"]
            if square:
                matrix[c_index, r_index] = value["scores"]
            for clip, code, message in value["failed"]:
                failed.setdefault(clip, _run.Failure(all_paths[clip], code, message))

        stats = _run.run_tasks(active, tasks(), on_result, label="pairs", total_units=total, progress=progress,
                               timeout=timeout)
    names = [_clips.clip_name(p) for p in library]
    return PairwiseResult(matrix=matrix, clips=names, paths=library, metric=metric,
                          queries=None if query_paths is None else [_clips.clip_name(p) for p in query_paths],
                          query_paths=query_paths, symmetric=square, failed=[failed[c] for c in sorted(failed)],
                          stats=stats)


def _index_pairwise(index, metric, warp, client, *, queries, band, symmetric, batch_size, ship, scheduler, workers,
                    progress, timeout, threads_per_task):
    """pairwise over the clips of a library index."""
    from . import _search  # noqa: PLC0415
    from ._cluster import connected  # noqa: PLC0415

    if queries is not None:
        raise _errors.usage("queries x library blocks take files, not an index")
    if warp != "dtw":
        raise _errors.usage("the clips of an index are compared by DTW (warp='dtw')")
    if metric not in ("angular", "position") and motionsim.METRICS.index(metric) >= 15:
        raise _errors.usage(f"index clips are scored by angular or position distance or a correlation metric, "
                            f"not {metric}")
    side = max(1, math.isqrt(batch_size))
    with connected(client, scheduler, workers) as active:
        source = _search._index_source(active, index, ship)
        info, _ = _search._info(active, source)
        n = len(info["names"])
        matrix = np.full((n, n), np.nan)
        tiles = {}

        def tasks():
            for number, (r_ids, c_ids) in enumerate(_tiles(n, n, symmetric, side)):
                cells = [(r, c) for r in r_ids for c in c_ids if not symmetric or c >= r]
                tiles[number] = (np.array([r for r, _ in cells], dtype=np.int64),
                                 np.array([c for _, c in cells], dtype=np.int64))
                pairs = np.array([(c, r) for r, c in cells], dtype=np.int64)  # column clip onto row clip
                yield (f"index-pairs-{number}", _search._pair_scores,
                       (source, number, pairs, metric, band, threads_per_task), len(cells))

        def on_result(value):
            r_index, c_index = tiles.pop(value["tile"])
            matrix[r_index, c_index] = value["scores"]
            if symmetric:
                matrix[c_index, r_index] = value["scores"]

        total = n * (n + 1) // 2 if symmetric else n * n
        stats = _run.run_tasks(active, tasks(), on_result, label="pairs", total_units=total, progress=progress,
                               timeout=timeout)
    return PairwiseResult(matrix=matrix, clips=list(info["names"]), paths=list(info["paths"]), metric=metric,
                          queries=None, query_paths=None, symmetric=symmetric, failed=[], stats=stats)
