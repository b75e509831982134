"""The inputs of a run on the client: expanding folders into files, and
deciding how each file reaches the workers (by path, URL or shipped bytes)."""
from __future__ import annotations

import os

from motionsim import _core

from . import _clips, _errors


def _is_url(text):
    return "://" in text


def collect(paths):
    """Files to use, in order: a folder contributes its .bvh and .fbx files
    (not recursive, sorted by file name, as motionsim evaluate collects
    takes); files and URLs are kept as given (a file need not exist here:
    workers may see filesystems the client does not). Duplicates removed."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    out, seen = [], set()
    for item in paths:
        location = os.fspath(item)
        if not _is_url(location) and os.path.isdir(location):
            files = _core._collect_take_files([location])
        else:
            files = [location]
        for file in files:
            if file not in seen:
                seen.add(file)
                out.append(file)
    if not out:
        raise _errors.usage("no input files")
    return out


def portable_joint_map(joint_map):
    """A joint map the workers can use without reading a file: a CSV path is
    read and parsed here (its errors name the file and line)."""
    if joint_map is None or isinstance(joint_map, dict):
        return joint_map
    if isinstance(joint_map, (str, os.PathLike)):
        path = os.fspath(joint_map)
        try:
            with open(path, encoding="utf-8", errors="replace") as stream:
                text = stream.read()
        except OSError as error:
            raise _errors.invalid(f"{path}: cannot read: {error.strerror or error}") from None
        return _core._parse_joint_map(text, path)
    return dict(joint_map.items())


def _missing(paths):
    """On a worker: the indices of the paths it cannot stat."""
    missing = []
    for i, path in enumerate(paths):
        try:
            os.stat(path)
        except OSError:
            missing.append(i)
    return missing


def ship(client, paths, mode):
    """One source tuple per path (see _clips). "path": workers read it; "bytes": read here
    and scattered to the cluster; "auto": paths every worker can stat go as
    paths, the rest as bytes when this process can read them (else as
    paths, so that the worker's load reports the error)."""
    sources = [_clips.local_source(p) for p in paths]
    if mode == "path":
        return sources
    local = [i for i, p in enumerate(paths) if not _is_url(p)]
    if mode == "auto":
        unseen = set()
        if local:
            answers = client.run(_missing, [paths[i] for i in local])
            for missing in answers.values():
                unseen.update(local[m] for m in missing)
        candidates = sorted(unseen)
    else:
        candidates = list(range(len(paths)))
    readable, data = [], []
    for i in candidates:
        try:
            data.append(_clips.read_bytes(paths[i]))
            readable.append(i)
        except _clips.LoadFailure:
            continue  # the worker's own load reports it, by name
    if readable:
        futures = client.scatter(data, hash=False)
        for i, future in zip(readable, futures):
            sources[i] = ("bytes", paths[i], future)
    return sources
