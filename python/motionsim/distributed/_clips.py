"""Where the workers get clips from, and the per-process cache of loaded clips.

A clip travels to a task as a small *source* tuple, never as a Motion:

``("path", PATH)``
    a file the worker reads itself (a shared or network filesystem mounted
    at the same path on every worker);
``("url", URL)``
    an object-store or web address (``s3://``, ``gs://``, ``http://``,
    ``file://`` ...) the worker reads through fsspec (installed on the
    workers, with the filesystem's own package: s3fs, gcsfs, ...);
``("bytes", NAME, DATA)``
    the file's bytes, read by the client and shipped to the workers (DATA is
    a Dask future the scheduler resolves to the bytes), for workers that
    cannot reach the file at all.

Loaded clips are cached per worker process (least recently used first out,
bounded by MOTIONSIM_DISTRIBUTED_CACHE_MB, default 1024), so a clip used by
many tasks of one run is read and parsed once per worker: a path by its
modification time and size, shipped bytes by their hash, a URL by itself (an
object is taken not to change while it is cached).
"""
from __future__ import annotations

import collections
import hashlib
import os
import threading

import motionsim

from . import _errors

_URL_MARK = "://"


def clip_name(source_path):
    """A clip's display name: the file name without its extension."""
    base = source_path.rstrip("/").rsplit("/", 1)[-1]
    return base.rsplit(".", 1)[0] if "." in base else base


def read_bytes(location):
    """The bytes of a path or URL (fsspec for URLs)."""
    if _URL_MARK in location:
        try:
            import fsspec  # noqa: PLC0415 (optional dependency, only for URLs)
        except ImportError as error:  # pragma: no cover - fsspec ships with Debian's dask
            raise _errors.invalid(f"{location}: reading URLs needs fsspec ({error})") from None
        try:
            with fsspec.open(location, "rb") as stream:
                return stream.read()
        except (OSError, ValueError, ImportError) as error:
            raise _invalid(location, f"cannot read: {error}") from None
    try:
        with open(location, "rb") as stream:
            return stream.read()
    except OSError as error:
        raise _invalid(location, f"cannot read: {error.strerror or error}") from None


class LoadFailure(Exception):
    """A clip that could not be loaded: the library's code and one-line message."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code
        self.message = message


def _invalid(location, reason):
    return LoadFailure(2, f"{location}: {reason}")


def _estimate_bytes(motion):
    # Rotations (4), translations (3) and Euler angles (3) per joint and
    # frame, plus the skeleton: close enough for a cache budget.
    return 80 * motion.frame_count * motion.joint_count + 4096


class _Cache:
    def __init__(self):
        self._lock = threading.Lock()
        self._items = collections.OrderedDict()
        self._bytes = 0
        self.hits = 0
        self.loads = 0

    @staticmethod
    def budget():
        try:
            return int(float(os.environ.get("MOTIONSIM_DISTRIBUTED_CACHE_MB", "1024")) * 2**20)
        except ValueError:
            return 2**30

    def get(self, key):
        with self._lock:
            item = self._items.get(key)
            if item is not None:
                self._items.move_to_end(key)
                self.hits += 1
            return item

    def put(self, key, motion):
        size = _estimate_bytes(motion)
        budget = self.budget()
        with self._lock:
            self.loads += 1
            if key in self._items or size > budget:
                return
            self._items[key] = motion
            self._bytes += size
            while self._bytes > budget and self._items:
                _, old = self._items.popitem(last=False)
                self._bytes -= _estimate_bytes(old)

    def clear(self):
        with self._lock:
            self._items.clear()
            self._bytes = 0


CACHE = _Cache()


def _joint_map_key(joint_map):
    if joint_map is None:
        return None
    if isinstance(joint_map, dict):
        return tuple(sorted(joint_map.items()))
    return str(joint_map)


def load_clip(source, joint_map=None):
    """The Motion of a source tuple, from this process's cache when it holds
    it. Raises LoadFailure (code, message) when the clip cannot be loaded."""
    kind = source[0]
    try:
        if kind == "path":
            path = source[1]
            try:
                stat = os.stat(path)
                key = ("path", path, stat.st_mtime_ns, stat.st_size, _joint_map_key(joint_map))
            except OSError:
                key = None  # let load() produce the library's message
            motion = CACHE.get(key) if key else None
            if motion is None:
                motion = motionsim.load(path, joint_map=joint_map)
                if key:
                    CACHE.put(key, motion)
            return motion
        if kind == "url":
            # An object is taken not to change while it is in the cache.
            url = source[1]
            key = ("url", url, _joint_map_key(joint_map))
            motion = CACHE.get(key)
            if motion is None:
                motion = motionsim.load_bytes(read_bytes(url), url, joint_map=joint_map)
                CACHE.put(key, motion)
            return motion
        if kind == "bytes":
            name, data = source[1], source[2]
            key = ("bytes", name, hashlib.blake2b(data, digest_size=16).digest(), _joint_map_key(joint_map))
            motion = CACHE.get(key)
            if motion is None:
                motion = motionsim.load_bytes(data, name, joint_map=joint_map)
                CACHE.put(key, motion)
            return motion
    except motionsim.Error as error:
        raise LoadFailure(error.code, str(error)) from None
    raise ValueError(f"unknown clip source {kind!r}")


def local_source(location):
    """The source a location is read from by the workers themselves."""
    location = os.fspath(location)
    return ("url", location) if _URL_MARK in location else ("path", location)


def source_location(source):
    """The path or URL (or, for bytes, the name) a source stands for."""
    return source[1]
