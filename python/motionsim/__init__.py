"""motionsim: alignment and similarity of human motions, from NumPy.

The C++ library of motionsim (Randall, Harvey and Williams, "Correlation as a
measure for alignment and similarity of human motions", CAVW 2023), with the
same results as the ``motionsim`` command line.

Motions
    load(path, take=None) -> Motion; list_takes(path); load_bytes(data, name);
    Motion.from_arrays(...);
    save_bvh(motion, path);
    Motion.rotations (frames, joints, 4) w x y z, .translations, .euler,
    .global_positions(), .root_relative_positions().
Scores
    compare(a, b) -> dict, as ``motionsim compare --json``; METRICS.
    score_pairs(motions, pairs) and pairwise(motions, metric): many pairs
    at once (a similarity matrix); motionsim.distributed runs them on a
    Dask cluster.
    pearson, spearman, kendall on 1-D arrays or row-wise on 2-D arrays.
Time warping
    align(input, target) -> (Motion, path); dtw(cost_matrix) -> DtwResult;
    lockstep_costs(a, b); resample(motion, frames).
The paper's evaluation
    evaluate(paths) -> Evaluation (.table1, .scores, .to_json(), ...);
    synth(out_dir) writes the built-in synthetic data set.
Library index and search
    build_index(paths, out), add_to_index(index, paths), index_info(index):
    as ``motionsim index build|add|info --json``. Index(path) opened once
    (a context manager): len(), .clips, .search(query, k=10, ...) ->
    SearchResults of SearchHit (.to_dict() as ``motionsim search --json``,
    .to_frame() with pandas); search(query, index, ...) -> dict in one call.
    evaluate_index(index, labels) -> Retrieval: the retrieval benchmark by
    label, as ``motionsim index evaluate``.
Errors
    Error, one class per kind: InvalidArgumentError (= UsageError, a
    ValueError), NotFoundError (a FileNotFoundError), FormatError,
    UnsupportedError, ResourceLimitError (ValueErrors, all four
    InvalidInputError), IncompatibleError (a ValueError), OutputError (an
    OSError), InternalError (a RuntimeError); str(error) is the command
    line's one-line message (docs/python.md).

Long calls release the GIL, so threads run them in parallel.
"""

from ._core import (
    METRICS,
    PAPER_JOINTS,
    DtwResult,
    Error,
    Evaluation,
    FormatError,
    IncompatibleError,
    Index,
    IndexClip,
    InternalError,
    InvalidArgumentError,
    InvalidInputError,
    Motion,
    NotFoundError,
    OutputError,
    ResourceLimitError,
    Retrieval,
    SearchHit,
    SearchResults,
    UnsupportedError,
    UsageError,
    __version__,
    add_to_index,
    align,
    build_index,
    compare,
    dtw,
    evaluate,
    evaluate_index,
    index_info,
    kendall,
    list_takes,
    load,
    load_bytes,
    lockstep_costs,
    pairwise,
    pearson,
    resample,
    save_bvh,
    score_pairs,
    search,
    spearman,
    synth,
)

__all__ = [
    "METRICS",
    "PAPER_JOINTS",
    "DtwResult",
    "Error",
    "Evaluation",
    "FormatError",
    "IncompatibleError",
    "Index",
    "IndexClip",
    "InternalError",
    "InvalidArgumentError",
    "InvalidInputError",
    "Motion",
    "NotFoundError",
    "OutputError",
    "ResourceLimitError",
    "Retrieval",
    "SearchHit",
    "SearchResults",
    "UnsupportedError",
    "UsageError",
    "__version__",
    "add_to_index",
    "align",
    "build_index",
    "compare",
    "dtw",
    "evaluate",
    "evaluate_index",
    "index_info",
    "kendall",
    "list_takes",
    "load",
    "load_bytes",
    "lockstep_costs",
    "pairwise",
    "pearson",
    "resample",
    "save_bvh",
    "score_pairs",
    "search",
    "spearman",
    "synth",
]
