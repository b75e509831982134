"""evaluate: the paper's evaluation with its pairs scored on a Dask cluster.

The steps are those of motionsim/eval/evaluation_steps.h, as the
single-process evaluate runs them: plan (here), load and check takes, align
(DTW) and score pairs (on the workers, in batches), find duplicated takes
(hashes from the workers), time the metrics (one task), and the tests (here,
once, from every pair's scores). Each number is the C++ core's; batches only
move them.

Batches: one task per movement (`movements_per_task`) loads its three takes,
aligns its six clips and scores its 36 Similar pairs (the Aligned and
Non-aligned pairs are among them); the Dissimilar pairs (takes of two
movements) go in tasks of about `dissimilar_batch` pairs, each loading the
first two takes of the movements it pairs.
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
            failed.append((take, failure.code, failure.message))
            continue
        except motionsim.Error as error:
            failed.append((take, error.code, str(error)))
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
        _, code, message = failed[0]
        raise _errors.from_code(code, message)
    return setup.time_metrics(takes, mode)


def _group(paths, group):
    """Movements and warnings, as motionsim evaluate groups its takes: the
    takes are listed here (folders must be visible to this process; URLs
    are grouped by their file names)."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [os.fspath(p) for p in paths]
    urls = [p for p in paths if "://" in p]
    if not urls:
        return _core._group_takes(paths, group)
    files = (_core._collect_take_files([p for p in paths if "://" not in p]) if len(urls) < len(paths) else []) + urls
    files = sorted(set(files), key=lambda f: (f.rstrip("/").rsplit("/", 1)[-1], f))
    return _core._group_take_files(files, group)


def _batches(setup, movements_per_task, dissimilar_batch):
    """Pair batches: Similar pairs of `movements_per_task` movements at a
    time, then Dissimilar pairs in blocks of movement pairs."""
    table = setup.pairs()
    same = table[:, 0] == table[:, 2]
    count = len(setup.movement_names)
    similar = np.flatnonzero(same)
    for first in range(0, count, movements_per_task):
        chosen = similar[(table[similar, 0] >= first) & (table[similar, 0] < first + movements_per_task)]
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


def _renumbered(old_setup, new_setup, kept_movements):
    """Index in the old plan's pairs of each pair of the new plan (movements
    `kept_movements` of the old plan, renumbered 0, 1, ...)."""
    old = old_setup.pairs().astype(np.int64)
    new = new_setup.pairs().astype(np.int64)
    old_of_new = np.asarray(kept_movements, dtype=np.int64)
    m = len(old_setup.movement_names)

    def key(ma, ca, mb, cb):
        return ((ma * 9 + ca) * m + mb) * 9 + cb

    old_keys = key(old[:, 0], old[:, 1], old[:, 2], old[:, 3])
    order = np.argsort(old_keys)
    new_keys = key(old_of_new[new[:, 0]], new[:, 1], old_of_new[new[:, 2]], new[:, 3])
    found = order[np.searchsorted(old_keys[order], new_keys)]
    assert np.array_equal(old_keys[found], new_keys)
    return found


def evaluate(paths, client=None, *, metrics=None, group=None, utw="slerp", joints=None, joint_map=None, band=None,
             bootstrap=1000, seed=1, timing=True, movements_per_task=1, dissimilar_batch=256, ship="auto",
             scheduler=None, workers=None, progress=None, timeout=None, threads_per_task=1, report=None,
             report_dir=None):
    """The paper's evaluation (Table 1, Tables 2-3) as motionsim.evaluate
    computes it, with the DTW alignments and the pair scores computed on a
    Dask cluster: the same Evaluation, number for number (Tables 2-3 are
    measured, so they vary between any two runs).

    Parameters
    ----------
    paths : path, folder, URL or a sequence of them
        Takes recorded three per movement. Folders are listed here, on the
        client; the workers read the files by path or URL, or get their
        bytes (``ship``).
    client : distributed.Client or None
        None starts a LocalCluster (``workers`` processes) for the run.
    metrics, group, utw, joints, joint_map, band, bootstrap, seed, timing
        As for motionsim.evaluate; ``utw="both"`` evaluates the slerp and
        euler resampling side by side (as ``motionsim evaluate --utw both``)
        and returns one Evaluation per mode.
    movements_per_task : int
        Movements whose takes one task loads, aligns and scores (default 1:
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

    A take that fails to load (or lacks a selected joint) is reported by
    name: its movement is left out, with a warning in the Evaluation, and
    the rest is evaluated (the result is then the evaluation of the
    remaining movements). Fewer than two movements left raise
    IncompatibleError, as motionsim.evaluate does.
    """
    from ._cluster import connected  # noqa: PLC0415

    wall_start = time.perf_counter()
    report = report if report is not None else _run.RunReport()
    if movements_per_task < 1 or dissimilar_batch < 1:
        raise _errors.usage("movements_per_task and dissimilar_batch must be 1 or more")
    if threads_per_task < 0:
        raise _errors.usage("threads_per_task must be 0 (all cores) or more")
    if ship not in ("auto", "path", "bytes"):
        raise _errors.usage(f"unknown ship mode '{ship}' (expected auto, path or bytes)")
    movements, warnings = _group(paths, group)
    inputs = [os.fspath(p) for p in ([paths] if isinstance(paths, (str, os.PathLike)) else paths)]
    args = dict(movements=movements, warnings=warnings, metrics=metrics, utw=utw, joints=joints,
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
            for number, batch in enumerate(_batches(setup, movements_per_task, dissimilar_batch)):
                take_sources = {t: sources[t] for t in setup.takes_of(batch)}
                yield (f"evaluate-{number}", _score_batch,
                       (token, args_future, take_sources, batch, threads_per_task), len(batch))

        def on_result(value):
            for take, code, message in value["failed"]:
                failed.setdefault(take, (code, message))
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

        # Takes that failed: their movements are left out, by name.
        final, final_args, final_raw, final_joints = setup, args, raw, per_joint
        take_of_final = list(range(setup.take_count))
        if failed:
            for take in sorted(failed):
                code, message = failed[take]
                report.failed.append(_run.Failure(take_paths[take], code, message))
            dropped = sorted({t // 3 for t in failed})
            kept = [m for m in range(len(movements)) if m not in dropped]
            extra = [f"{failed[t][1]} (movement {movements[t // 3][0]} left out)" for t in sorted(failed)]
            final_args = dict(args, movements=[movements[m] for m in kept], warnings=list(warnings) + extra)
            final = _core._EvaluationSetup(**final_args)
            index = _renumbered(setup, final, kept)
            final_raw = [r[:, index] for r in raw]
            final_joints = [[None if v is None else v[index] for v in mode] for mode in per_joint]
            take_of_final = [m * 3 + t for m in kept for t in range(3)]
            token = uuid.uuid4().hex
            [args_future] = active.scatter([final_args], broadcast=True, hash=False)

        # Duplicated takes: equal hashes, confirmed by comparing the data.
        final_hashes = [hashes[t] for t in take_of_final]
        candidates = _core._equal_hash_pairs(final_hashes)
        confirmed = []
        if candidates:
            checks = {}

            def duplicate_tasks():
                for i, j in candidates:
                    yield (f"duplicate-{i}-{j}", _pair_check, ((i, j), sources[take_of_final[i]],
                                                              sources[take_of_final[j]]), 1)

            report.stats.merge(_run.run_tasks(active, duplicate_tasks(), lambda v: checks.update([v]),
                                              label="duplicates", total_units=len(candidates), progress=progress,
                                              timeout=timeout))
            confirmed = [pair for pair in candidates if checks[tuple(pair)]]
        all_warnings = list(final_args["warnings"]) + final.duplicate_warnings(confirmed)

        # Tables 2-3, measured on one worker once the scoring is done.
        timings = [None] * len(modes)
        if timing:
            needed = {t: sources[take_of_final[t]] for t in final.timing_takes}
            for m, mode in enumerate(modes):
                collected = []
                report.stats.merge(_run.run_tasks(
                    active, [(f"timing-{mode}", _time_metrics, (token, args_future, needed, mode), 1)],
                    collected.append, label="timing", total_units=1, progress=progress, timeout=timeout))
                timings[m] = collected[0]

    wall = time.perf_counter() - wall_start
    stages = [(name, value) for name, value in seconds.items()]
    first_take_joints = joint_names[take_of_final[0]]
    runs = [final.finish(mode, final_raw[m], final_joints[m], first_take_joints, all_warnings, stages, wall,
                         timings[m], inputs) for m, mode in enumerate(modes)]
    if report_dir is not None:
        report.viewer_pages = final.write_report(runs, report_dir, inputs)
    return _core._join_runs(runs) if len(runs) > 1 else runs[0]


def _pair_check(pair, a_source, b_source):
    return (tuple(pair), _same_takes(a_source, b_source))
