"""evaluate: the paper's evaluation with its pairs scored on a Dask cluster.

The steps are those of motionsim/eval/evaluation_steps.h, as the
single-process evaluate runs them: plan (here), load and check takes, align
(DTW) and score pairs (on the workers, in batches), find duplicated takes
(hashes from the workers), time the metrics (one task), and the tests (here,
once, from every pair's scores). Each number is the C++ core's; batches only
move them.

The plan is the library's (plan_evaluation): the takes grouped into
movements and triplets as motionsim evaluate groups them (file names, a
--group regex or a labels manifest; the seeded design of movements with more
than three takes), the pair sets, the joint trimming (measured_take) and the
failure policy: a take that does not load or lacks a selected joint stops the
run with that take's error (the first in take order), as on one machine.

Batches: one task per triplet (`triplets_per_task`) loads its three takes,
aligns its six clips and scores its 36 Similar pairs (the Aligned and
Non-aligned pairs are among them); the Dissimilar pairs (takes of two
triplets) go in tasks of about `dissimilar_batch` pairs, each loading the
first two takes of the triplets it pairs.
"""
from __future__ import annotations

import math
import os
import threading
import time
import uuid

import numpy as np

import motionsim
from motionsim import _core

from . import _clips, _errors, _run, _sources

_SETUPS = {}
_SETUPS_LOCK = threading.Lock()


def _setup(token, args):
    """This process's _EvaluationSetup of a run (built once per worker)."""
    with _SETUPS_LOCK:
        setup = _SETUPS.get(token)
        if setup is None:
            setup = _core._EvaluationSetup(**args)
            if len(_SETUPS) >= 4:
                _SETUPS.pop(next(iter(_SETUPS)))
            _SETUPS[token] = setup
        return setup


def _load_takes(setup, take_sources):
    takes, failed, hashes, names = {}, [], {}, {}
    for take, source in sorted(take_sources.items()):
        try:
            motion = _clips.load_clip(source)
            names[take] = setup.check_take(motion, take)
        except _clips.LoadFailure as failure:
            failed.append((take, failure.code, failure.message, True))
            continue
        except motionsim.Error as error:
            # Loaded, but a selected joint is missing (check_take).
            failed.append((take, error.code, str(error), False))
            continue
        takes[take] = motion
        hashes[take] = _core._motion_data_hash(motion)
    return takes, failed, hashes, names


def _score_batch(token, args, take_sources, pairs, threads):
    """On a worker: loads the batch's takes, aligns and scores its pairs
    (those whose takes all loaded)."""
    setup = _setup(token, args)
    start = time.perf_counter()
    takes, failed, hashes, names = _load_takes(setup, take_sources)
    load_seconds = time.perf_counter() - start
    if failed:
        pairs = np.array([p for p in pairs if all(t in takes for t in setup.takes_of([p]))], dtype=np.int64)
    scored = setup.score(takes, pairs, threads) if len(pairs) else {"modes": [], "align_seconds": 0.0,
                                                                      "score_seconds": 0.0}
    return {"pairs": np.asarray(pairs, dtype=np.int64), "modes": scored["modes"], "failed": failed,
            "hashes": hashes, "joint_names": names, "load_seconds": load_seconds,
            "align_seconds": scored["align_seconds"], "score_seconds": scored["score_seconds"]}


def _same_takes(a_source, b_source):
    """On a worker: whether two takes hold identical motion data."""
    return _core._same_motion_data(_clips.load_clip(a_source), _clips.load_clip(b_source))


def _time_metrics(token, args, take_sources, mode):
    """On a worker: Tables 2-3 under one UTW mode."""
    setup = _setup(token, args)
    takes, failed, _, _ = _load_takes(setup, take_sources)
    if failed:
        _, code, message, _ = failed[0]
        raise _errors.from_code(code, message)
    return setup.time_metrics(takes, mode)


def _group(paths, selection, seed):
    """The takes grouped as motionsim evaluate groups them (the library's
    group_selected_files): folders are listed here (they must be visible to
    this process); URLs are grouped by their file names."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [os.fspath(p) for p in paths]
    local = [p for p in paths if "://" not in p]
    urls = [p for p in paths if "://" in p]
    files = _core._collect_take_files(local) if local else []
    if urls:
        files = sorted(set(files + urls), key=lambda f: (f.rstrip("/").rsplit("/", 1)[-1], f))
    return _core._group_take_files(files, seed=seed, **selection)


def _batches(setup, triplets_per_task, dissimilar_batch):
    """Pair batches: Similar pairs of `triplets_per_task` triplets at a
    time, then Dissimilar pairs in blocks of triplet pairs."""
    table = setup.pairs()
    same = table[:, 0] == table[:, 2]
    count = setup.triplet_count
    similar = np.flatnonzero(same)
    for first in range(0, count, triplets_per_task):
        chosen = similar[(table[similar, 0] >= first) & (table[similar, 0] < first + triplets_per_task)]
        if len(chosen):
            yield chosen
    dissimilar = np.flatnonzero(~same)
    side = max(1, math.isqrt(max(1, dissimilar_batch // 4)))
    block_a, block_b = table[dissimilar, 0] // side, table[dissimilar, 2] // side
    for a in range(0, (count + side - 1) // side):
        for b in range(a, (count + side - 1) // side):
            chosen = dissimilar[(block_a == a) & (block_b == b)]
            if len(chosen):
                yield chosen


_DEFAULTS = _core._evaluate_defaults()


def evaluate(paths, client=None, *, metrics=None, group=None, labels=None, label_column=_DEFAULTS["label_column"],
             ignore_unlabelled=False, max_takes=_DEFAULTS["max_takes"], utw=_DEFAULTS["utw"], joints=None,
             joint_map=None, band=None, bootstrap=_DEFAULTS["bootstrap"], seed=_DEFAULTS["seed"], timing=True,
             triplets_per_task=1, dissimilar_batch=256, ship="auto", scheduler=None, workers=None, progress=None,
             timeout=None, threads_per_task=1, report=None, report_dir=None):
    """The paper's evaluation (Table 1, Tables 2-3) as motionsim.evaluate
    computes it, with the DTW alignments and the pair scores computed on a
    Dask cluster: the same Evaluation, number for number (Tables 2-3 are
    measured, so they vary between any two runs).

    Parameters
    ----------
    paths : path, folder, URL or a sequence of them
        Takes, three or more per movement. Folders are listed here, on the
        client; the workers read the files by path or URL, or get their
        bytes (``ship``).
    client : distributed.Client or None
        None starts a LocalCluster (``workers`` processes) for the run.
    metrics, group, labels, label_column, ignore_unlabelled, max_takes, utw, joints, joint_map, band, bootstrap,
    seed, timing
        As for motionsim.evaluate; ``utw="both"`` evaluates the slerp and
        euler resampling side by side (as ``motionsim evaluate --utw both``)
        and returns one Evaluation per mode.
    triplets_per_task : int
        Triplets whose takes one task loads, aligns and scores (default 1:
        3 takes, 6 DTW alignments, 36 pairs).
    dissimilar_batch : int
        Dissimilar pairs per task, about (default 256).
    ship, scheduler, progress, timeout, threads_per_task
        As for pairwise.
    report : RunReport or None
        Filled with the takes that could not be used and the run's stats.
    report_dir : path or None
        Write the report folder of ``motionsim evaluate --report DIR``
        (table1.md, table1.json, scores CSV, report.html and the viewer
        pages, whose takes are loaded here) when done.

    Returns
    -------
    motionsim.Evaluation (for utw="both" one holding both runs, as
    motionsim.evaluate returns it)

    A take that fails to load (or lacks a selected joint) stops the run, as
    motionsim.evaluate does: it is listed in ``report.failed`` and the
    error of the first such take (in take order; load errors before joint
    errors, as on one machine) is raised.
    """
    from ._cluster import connected  # noqa: PLC0415

    wall_start = time.perf_counter()
    report = report if report is not None else _run.RunReport()
    if triplets_per_task < 1 or dissimilar_batch < 1:
        raise _errors.usage("triplets_per_task and dissimilar_batch must be 1 or more")
    if threads_per_task < 0:
        raise _errors.usage("threads_per_task must be 0 (all cores) or more")
    if ship not in ("auto", "path", "bytes"):
        raise _errors.usage(f"unknown ship mode '{ship}' (expected auto, path or bytes)")
    selection = dict(group=group, labels=None if labels is None else os.fspath(labels), label_column=label_column,
                     ignore_unlabelled=ignore_unlabelled, max_takes=max_takes)
    grouping = _group(paths, selection, seed)
    inputs = [os.fspath(p) for p in ([paths] if isinstance(paths, (str, os.PathLike)) else paths)]
    args = dict(grouping=grouping, metrics=metrics, utw=utw, joints=joints,
                joint_map=_sources.portable_joint_map(joint_map), band=band, bootstrap=bootstrap, seed=seed,
                timing=timing)
    setup = _core._EvaluationSetup(**args)  # checks the options and the movement count here, before any work
    take_paths = [setup.take_path(t) for t in range(setup.take_count)]
    metric_count = len(setup.metric_names)
    modes = setup.modes
    pair_count = setup.pair_count

    with connected(client, scheduler, workers) as active:
        sources = _sources.ship(active, take_paths, ship)
        token = uuid.uuid4().hex
        [args_future] = active.scatter([args], broadcast=True, hash=False)
        raw = [np.full((metric_count, pair_count), np.nan) for _ in modes]
        per_joint = [[None] * metric_count for _ in modes]
        failed, hashes, joint_names = {}, {}, {}
        seconds = {"loading takes": 0.0, "aligning (DTW)": 0.0, "scoring pairs": 0.0}

        def tasks():
            for number, batch in enumerate(_batches(setup, triplets_per_task, dissimilar_batch)):
                take_sources = {t: sources[t] for t in setup.takes_of(batch)}
                yield (f"evaluate-{number}", _score_batch,
                       (token, args_future, take_sources, batch, threads_per_task), len(batch))

        def on_result(value):
            for take, code, message, loading in value["failed"]:
                failed.setdefault(take, (code, message, loading))
            hashes.update(value["hashes"])
            joint_names.update(value["joint_names"])
            seconds["loading takes"] += value["load_seconds"]
            seconds["aligning (DTW)"] += value["align_seconds"]
            seconds["scoring pairs"] += value["score_seconds"]
            pairs = value["pairs"]
            for m, scores in enumerate(value["modes"]):
                raw[m][:, pairs] = scores["raw"]
                for k, values in enumerate(scores["per_joint"]):
                    if values is None:
                        continue
                    if per_joint[m][k] is None:
                        per_joint[m][k] = np.full((pair_count, values.shape[1]), np.nan)
                    per_joint[m][k][pairs] = values

        report.stats.merge(_run.run_tasks(active, tasks(), on_result, label="pairs", total_units=pair_count,
                                          progress=progress, timeout=timeout))

        # Takes that failed stop the run, as on one machine: every one is
        # reported, the first (load errors before joint errors) raised.
        if failed:
            for take in sorted(failed):
                code, message, _ = failed[take]
                report.failed.append(_run.Failure(take_paths[take], code, message))
            first = min(failed, key=lambda t: (not failed[t][2], t))
            code, message, _ = failed[first]
            raise _errors.from_code(code, message)

        # Duplicated takes: equal hashes, confirmed by comparing the data.
        candidates = _core._equal_hash_pairs([hashes[t] for t in range(setup.take_count)])
        confirmed = []
        if candidates:
            checks = {}

            def duplicate_tasks():
                for i, j in candidates:
                    yield (f"duplicate-{i}-{j}", _pair_check, ((i, j), sources[i], sources[j]), 1)

            report.stats.merge(_run.run_tasks(active, duplicate_tasks(), lambda v: checks.update([v]),
                                              label="duplicates", total_units=len(candidates), progress=progress,
                                              timeout=timeout))
            confirmed = [pair for pair in candidates if checks[tuple(pair)]]
        all_warnings = list(grouping["warnings"]) + setup.duplicate_warnings(confirmed)

        # Tables 2-3, measured on one worker once the scoring is done.
        timings = [None] * len(modes)
        if timing:
            needed = {t: sources[t] for t in setup.timing_takes}
            for m, mode in enumerate(modes):
                collected = []
                report.stats.merge(_run.run_tasks(
                    active, [(f"timing-{mode}", _time_metrics, (token, args_future, needed, mode), 1)],
                    collected.append, label="timing", total_units=1, progress=progress, timeout=timeout))
                timings[m] = collected[0]

    wall = time.perf_counter() - wall_start
    stages = [(name, value) for name, value in seconds.items()]
    runs = [setup.finish(mode, raw[m], per_joint[m], joint_names[0], all_warnings, stages, wall, timings[m], inputs)
            for m, mode in enumerate(modes)]
    if report_dir is not None:
        report.viewer_pages = setup.write_report(runs, report_dir, inputs)
    return _core._join_runs(runs) if len(runs) > 1 else runs[0]


def _pair_check(pair, a_source, b_source):
    return (tuple(pair), _same_takes(a_source, b_source))
