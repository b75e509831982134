"""build_index and search on a Dask cluster (the library index and search of
docs/search.md and docs/index-format.md).

build_index: the files are loaded and their features and search arrays
extracted on the workers (tasks of `files_per_task` files); the client
writes the index in file order (motionsim index build's order), so the file
holds the same clips, in the same order, with the same values as one built
by ``motionsim index build``.

search: the index is cut into shards of `shard_size` consecutive clips; a
task searches one shard for one query (search_library_shard) and the
client merges a query's shards (merge_search_shards) into exactly the
result ``motionsim search`` gives, ties by index order included.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import tempfile
import threading
import time

import motionsim
from motionsim import _core

from . import _clips, _errors, _run, _sources

_INDEXES = {}
_INDEXES_LOCK = threading.Lock()
_QUERIES = {}


@dataclasses.dataclass
class IndexBuildReport:
    """What build_index did, as ``motionsim index build`` reports it."""
    output: str
    files: int
    clips_added: int
    clip_count: int
    bytes: int
    skipped: list      # Failure per file that could not be indexed (reported by name)
    seconds: float
    stats: _run.RunStats
    document: dict     # the document of motionsim index build --json


# ---- On the workers ---------------------------------------------------------

def _index_batch(first, sources, names, paths, joints, joint_map):
    """Loads files and extracts their features and search arrays."""
    out = []
    for source, name, path in zip(sources, names, paths):
        try:
            motion = _clips.load_clip(source)
        except _clips.LoadFailure as failure:
            out.append({"failure": (name, failure.code, failure.message)})
            continue
        indexed = _core._index_motion(motion, path, joints, joint_map)
        if "failure" in indexed:
            _, code, message = indexed["failure"]
            indexed["failure"] = (name, code, message)
        out.append(indexed)
    return {"first": first, "files": out}


def _open_index(source):
    """This process's opened index of a source (a path, or shipped bytes
    written once to a temporary file)."""
    if source[0] == "bytes":
        name, data = source[1], source[2]
        digest = hashlib.blake2b(data, digest_size=16).hexdigest()
        key = ("bytes", digest)
    else:
        name = source[1]
        stat = os.stat(name)
        key = ("path", name, stat.st_mtime_ns, stat.st_size)
    with _INDEXES_LOCK:
        index = _INDEXES.get(key)
        if index is None:
            path = name
            if source[0] == "bytes":
                path = os.path.join(tempfile.gettempdir(), f"motionsim-index-{digest}.msidx")
                if not os.path.exists(path):
                    handle, temporary = tempfile.mkstemp(dir=os.path.dirname(path))
                    with os.fdopen(handle, "wb") as stream:
                        stream.write(data)
                    os.replace(temporary, path)
            index = _core.Index(path)
            if len(_INDEXES) >= 4:
                _INDEXES.pop(next(iter(_INDEXES)))
            _INDEXES[key] = index
        return index


def _query(index_key, index, source, absolute):
    key = (index_key, source[0], source[1], len(source) > 2 and hashlib.blake2b(source[2]).hexdigest())
    with _INDEXES_LOCK:
        query = _QUERIES.get(key)
    if query is None:
        # Named by its absolute path, so that its own clip is found whatever the worker's folder.
        query = index._query(_clips.load_clip(source), absolute)
        with _INDEXES_LOCK:
            if len(_QUERIES) >= 64:
                _QUERIES.pop(next(iter(_QUERIES)))
            _QUERIES[key] = query
    return query


def _search_shard(number, index_source, query_source, query_absolute, begin, end, options):
    """Searches clips [begin, end) of the index for one query."""
    index = _open_index(index_source)
    try:
        query = _query(index_source[:2], index, query_source, query_absolute)
        result = index._search_shard(query, begin, end, options)
    except _clips.LoadFailure as failure:
        return {"query": number, "failure": (failure.code, failure.message)}
    except motionsim.Error as error:
        return {"query": number, "failure": (error.code, str(error))}
    return {"query": number, "result": result, "self": result.pop("self")}


def _index_info(index_source):
    clips = _open_index(index_source).clips
    return {"names": [c.name for c in clips], "paths": [c.path for c in clips], "fps": [c.fps for c in clips]}


def _pair_scores(index_source, tile, pairs, metric, band, threads):
    index = _open_index(index_source)
    return {"tile": tile, "scores": index._pair_scores(pairs, metric, band, threads)}


# ---- On the client ----------------------------------------------------------

def build_index(paths, out, client=None, *, joints=None, joint_map=None, recursive=False, files_per_task=16,
                ship="auto", scheduler=None, workers=None, progress=None, timeout=None):
    """A library index (.msidx) of BVH/FBX files, built on a Dask cluster:
    the same clips, order and values as ``motionsim index build`` writes
    (only the creation time and tool fields of the header differ).

    Parameters
    ----------
    paths : path or sequence of paths
        Files and folders (listed here, on the client; ``recursive`` for
        subfolders), collected and ordered as ``motionsim index build``
        does. Give absolute paths when workers run on other machines.
    out : path
        The index to write (atomically, on the client).
    joints, joint_map
        The joint selection and map of the index, as for ``motionsim index
        build --joints / --joint-map``.
    files_per_task, ship, client, scheduler, workers, progress, timeout
        As for pairwise.

    Returns
    -------
    IndexBuildReport
        Files that could not be indexed are reported by name in
        ``.skipped`` and left out; the others are indexed. An
        InvalidInputError or IncompatibleError is raised (and nothing is
        written) when no file could be indexed.
    """
    from ._cluster import connected  # noqa: PLC0415

    start = time.perf_counter()
    if files_per_task < 1:
        raise _errors.usage("files_per_task must be 1 or more")
    if ship not in ("auto", "path", "bytes"):
        raise _errors.usage(f"unknown ship mode '{ship}' (expected auto, path or bytes)")
    inputs = [os.fspath(p) for p in ([paths] if isinstance(paths, (str, os.PathLike)) else paths)]
    files = _core._collect_motion_files(inputs, recursive)
    absolute = [_core._absolute_normal(f) for f in files]
    map_ = _sources.portable_joint_map(joint_map)
    writer = _core._IndexWriter(os.fspath(out), joints, map_, files)
    with connected(client, scheduler, workers) as active:
        sources = _sources.ship(active, files, ship)
        pending, next_file = {}, [0]

        def tasks():
            for first in range(0, len(files), files_per_task):
                last = min(first + files_per_task, len(files))
                yield (f"index-{first}", _index_batch,
                       (first, sources[first:last], files[first:last], absolute[first:last], joints, map_),
                       last - first)

        def on_result(value):
            # Clips are added in file order, whatever order the tasks finish in.
            for offset, indexed in enumerate(value["files"]):
                pending[value["first"] + offset] = indexed
            while next_file[0] in pending:
                writer.add(pending.pop(next_file[0]))
                next_file[0] += 1

        stats = _run.run_tasks(active, tasks(), on_result, label="files", total_units=len(files), progress=progress,
                               timeout=timeout)
    document = writer.commit()  # motionsim index build --json's document
    document["seconds"] = time.perf_counter() - start  # the whole build's wall time, this side's to know
    return IndexBuildReport(output=document["index"], files=document["files"], clips_added=document["clips_added"],
                            clip_count=document["clips"], bytes=document["bytes"],
                            skipped=[_run.Failure(f["path"], f["code"], f["error"]) for f in document["skipped"]],
                            seconds=document["seconds"], stats=stats, document=document)


def _index_source(client, index, ship):
    location = os.fspath(index)
    if ship == "bytes" or (ship == "auto" and any(client.run(_sources._missing, [location]).values())):
        try:
            with open(location, "rb") as stream:
                data = stream.read()
        except OSError as error:
            raise _errors.invalid(f"{location}: cannot read: {error.strerror or error}", location) from None
        [future] = client.scatter([data], broadcast=True, hash=False)
        return ("bytes", location, future)
    return ("path", location)


def _info(client, source):
    """The index's clip names, paths and rates, read on a worker: (info, stats)."""
    collected = []
    stats = _run.run_tasks(client, [("index-info", _index_info, (source,), 1)], collected.append, label="index",
                           total_units=1, progress=False)
    return collected[0], stats


_DEFAULTS = _core._search_defaults()  # the library's request defaults, not copies


def search(queries, index, client=None, *, k=_DEFAULTS["k"], by=_DEFAULTS["by"], band=None, rerank=None,
           shortlist=None, subsequence=False, exclude_self=True, shard_size=None, ship="auto", scheduler=None, workers=None,
           progress=None, timeout=None, threads_per_task=1, report=None, _as_results=False):
    """Many queries against a library index at once, on a Dask cluster: for
    each query exactly the results ``motionsim search QUERY --index INDEX
    --json`` gives (same clips, order, distances, scores).

    Parameters
    ----------
    queries : path or sequence of paths
        Query clips (BVH/FBX; URLs through fsspec).
    index : path
        The library index (.msidx): read by the workers at this path, or
        shipped to them as bytes (``ship``).
    k, by, band, rerank, shortlist, subsequence
        As for ``motionsim search`` (--by angular|position, --rerank a
        correlation metric over a shortlist, by default the library's:
        ``motionsim search --help``).
    exclude_self : bool
        Leave out a query's own clip when its path is in the index (the
        command line's default; --include-self turns it off).
    shard_size : int or None
        Clips per task (default: the library cut into about four shards per
        worker thread, at least 64 clips each).
    report : RunReport or None
        Filled with the queries that could not be searched and the run's
        stats.

    Returns
    -------
    list of dict
        One per query, in order: the JSON document of ``motionsim search
        --json`` ({"query", "index", "mode", "by", "k", "band", "rerank",
        "excluded", "results": [{"rank", "clip", "path", "distance",
        "score", "start_frame", "end_frame", "start_s", "end_s",
        "index_clip"}], "stats"}), with "stats" summed over the shards
        (the pruning counts depend on the shards, as on thread timing); a
        query that could not be searched gets {"query", "error", "code"}
        instead, and the other queries are searched.
    """
    from ._cluster import connected, total_threads  # noqa: PLC0415

    options = dict(k=k, by=by, band=band, rerank=rerank, shortlist=shortlist, subsequence=subsequence,
                   exclude_self=exclude_self)
    _core._check_search(**options)  # the library's checks, before any work
    if isinstance(queries, (str, os.PathLike)):
        queries = [queries]
    queries = [os.fspath(q) for q in queries]
    if not queries:
        raise _errors.usage("no query given")
    index_path = os.fspath(index)
    with connected(client, scheduler, workers) as active:
        source = _index_source(active, index_path, ship)
        info, info_stats = _info(active, source)
        count = len(info["names"])
        if shard_size is None:
            shard_size = max(64, math.ceil(count / (4 * total_threads(active))))
        if shard_size < 1:
            raise _errors.usage("shard_size must be 1 or more")
        shards = [(b, min(b + shard_size, count)) for b in range(0, count, shard_size)] or [(0, 0)]
        query_sources = _sources.ship(active, queries, ship)
        absolute = [q if "://" in q else _core._absolute_normal(q) for q in queries]
        parts = {q: [] for q in range(len(queries))}
        failures, selves = {}, {}
        shard_options = dict(options, threads=threads_per_task)

        def tasks():
            for q in range(len(queries)):
                for s, (begin, end) in enumerate(shards):
                    yield (f"search-{q}-{s}", _search_shard,
                           (q, source, query_sources[q], absolute[q], begin, end, shard_options), 1)

        def on_result(value):
            q = value["query"]
            if "failure" in value:
                failures.setdefault(q, value["failure"])
                return
            parts[q].append(value["result"])
            selves[q] = value["self"]

        stats = _run.run_tasks(active, tasks(), on_result, label="shards", total_units=len(queries) * len(shards),
                               progress=progress, timeout=timeout)
    documents = []
    for q, query in enumerate(queries):
        if q in failures:
            code, message = failures[q]
            documents.append({"query": query, "error": message, "code": code})
            continue
        merged = _core._merge_search(parts[q], options)
        results = _core._search_results(query, index_path, options, merged, selves.get(q), info["names"],
                                        info["paths"], info["fps"], sum(p["stats"]["seconds"] for p in parts[q]))
        documents.append(results if _as_results else results.to_dict())
    if report is not None:
        report.stats.merge(info_stats)
        report.stats.merge(stats)
        report.failed.extend(_run.Failure(queries[q], *failures[q]) for q in sorted(failures))
    return documents
