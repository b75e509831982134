"""python3 -m motionsim.distributed: the distributed runs from a shell, with
the motionsim command line's conventions: readable output (4 significant
digits) or exact JSON with --json, progress on stderr when it is a terminal,
one-line errors "motionsim.distributed: error: <file>:<line>: <reason>", and
the exit codes 0 ok, 1 usage, 2 invalid input, 3 incompatible inputs,
4 output not writable. Inputs that fail while the rest completes are
reported as warnings, the output is still printed, and the exit code is the
failure's (2 or 3)."""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile

import motionsim
from motionsim import _core

from . import _errors

PROGRAM = "motionsim.distributed"


class UsageExit(Exception):
    pass


class Parser(argparse.ArgumentParser):
    """argparse with the CLI's usage errors: one line, exit code 1."""

    def error(self, message):
        raise UsageExit(message)


def _cluster_options(parser):
    group = parser.add_argument_group("cluster")
    group.add_argument("--scheduler", metavar="ADDRESS",
                       help="address of a running Dask scheduler (tcp://host:8786); default: start local workers")
    group.add_argument("--workers", type=int, metavar="N",
                       help="local worker processes to start (default: one per core)")
    group.add_argument("--ship", choices=["auto", "path", "bytes"], default="auto",
                       help="how workers get the files: their paths (shared filesystem, URLs), their bytes from "
                            "this process, or auto (paths where every worker sees them) [auto]")
    group.add_argument("--threads", type=int, default=1, metavar="N",
                       help="threads of the C++ core inside each task (0: all cores) [1]")


def _joint_options(parser):
    parser.add_argument("--joints", default="paper",
                        help="paper (the paper's eight), all, or a comma list of joint names [paper]")
    parser.add_argument("--joint-map", metavar="FILE", help="CSV of paper_joint,rig_joint lines for other rigs")


def _band(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid band '{text}'") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError("must be a positive fraction of the longer clip")
    return value


def build_parser():
    parser = Parser(prog=f"python3 -m {PROGRAM}",
                    description="motionsim on a Dask cluster: similarity matrices, the paper's evaluation, "
                                "library indexes and search.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    pw = commands.add_parser("pairwise", help="the similarity matrix of a library (or queries x library)")
    pw.add_argument("paths", nargs="+", help="BVH/FBX files, folders of them, or URLs (the library)")
    pw.add_argument("--metric", default="angular", help="one metric (see motionsim compare --help) [angular]")
    pw.add_argument("--warp", choices=["dtw", "utw", "none"], default="dtw",
                    help="how each column clip is brought onto its row clip [dtw]")
    pw.add_argument("--utw", choices=["slerp", "euler"], default="slerp", help="uniform resampling mode [slerp]")
    pw.add_argument("--band", type=_band, metavar="F", help="Sakoe-Chiba band of the DTW (fraction); none by default")
    _joint_options(pw)
    pw.add_argument("--queries", nargs="+", metavar="PATH", help="rows: these clips against the library")
    pw.add_argument("--full", action="store_true",
                    help="compute every ordered pair (default: each unordered pair once, mirrored)")
    pw.add_argument("--batch-size", type=int, default=1024, metavar="N", help="pairs per task [1024]")
    pw.add_argument("--json", action="store_true", help="print exact JSON")
    pw.add_argument("-o", "--output", metavar="FILE", help="write the JSON document to FILE (atomically)")
    _cluster_options(pw)

    ev = commands.add_parser("evaluate", help="the paper's evaluation (Table 1, Tables 2-3), as motionsim evaluate")
    ev.add_argument("paths", nargs="+", help="BVH/FBX files and folders of them (folders: not recursive)")
    ev.add_argument("--metric", action="append", dest="metrics", metavar="NAME",
                    help="metrics to evaluate (default all 19); repeat for several")
    defaults = _core._evaluate_defaults()  # the library's request defaults, not copies
    ev.add_argument("--group", metavar="REGEX", help="regex on the file name giving the movement")
    ev.add_argument("--labels", metavar="FILE.csv",
                    help="CSV manifest: a header row, a 'file' column and a label column giving the movement")
    ev.add_argument("--label-column", default=defaults["label_column"], metavar="NAME",
                    help=f"the manifest's column naming the movement [{defaults['label_column']}]")
    ev.add_argument("--ignore-unlabelled", action="store_true",
                    help="manifest mismatches as warnings (unlisted inputs are left out)")
    ev.add_argument("--max-takes", type=int, default=defaults["max_takes"], metavar="N",
                    help="takes kept per movement, a seeded choice (0: every take) [0]")
    ev.add_argument("--utw", choices=["slerp", "euler", "both"], default=defaults["utw"],
                    help=f"resampling of unequal-length pairs [{defaults['utw']}]")
    _joint_options(ev)
    ev.add_argument("--band", type=_band, metavar="F", help="Sakoe-Chiba band for the DTW alignments (fraction)")
    ev.add_argument("--bootstrap", type=int, default=defaults["bootstrap"], metavar="N",
                    help=f"bootstrap resamples (0: none) [{defaults['bootstrap']}]")
    ev.add_argument("--seed", type=int, default=defaults["seed"], metavar="S",
                    help=f"seed of the bootstrap and of the take design [{defaults['seed']}]")
    ev.add_argument("--no-timing", action="store_true", help="skip the per-frame timing of Tables 2 and 3")
    ev.add_argument("--report", metavar="DIR", help="write table1.md, table1.json, scores.csv and report.html here")
    ev.add_argument("--json", action="store_true", help="print the results as JSON (as motionsim evaluate --json)")
    ev.add_argument("--triplets-per-task", type=int, default=1, metavar="N",
                    help="triplets (three takes of a movement) aligned and scored per task [1]")
    _cluster_options(ev)

    se = commands.add_parser("search", help="many queries against a library index, as motionsim search")
    search_defaults = _core._search_defaults()  # the library's request defaults, not copies
    se.add_argument("queries", nargs="+", metavar="QUERY", help="query clips (BVH or FBX)")
    se.add_argument("--index", required=True, help="library index (.msidx, from motionsim index build)")
    se.add_argument("-k", type=int, default=search_defaults["k"],
                    help=f"number of results [{search_defaults['k']}]")
    se.add_argument("--by", default=search_defaults["by"],
                    help=f"DTW cost and distance: angular or position [{search_defaults['by']}]")
    se.add_argument("--band", type=_band, metavar="F", help="Sakoe-Chiba band (clip mode)")
    se.add_argument("--rerank", metavar="METRIC", help="order the shortlist by this correlation metric")
    se.add_argument("--shortlist", type=int, metavar="N",
                    help=f"shortlist size for --rerank, at least k (default {search_defaults['shortlist']})")
    se.add_argument("--subsequence", action="store_true", help="find segments of library clips matching the query")
    se.add_argument("--exclude-self", action="store_true", help="leave out the query's own clip (the default)")
    se.add_argument("--include-self", action="store_true", help="keep the query's own clip among the candidates")
    se.add_argument("--shard-size", type=int, metavar="N", help="index clips per task (default: about 4 per thread)")
    se.add_argument("--json", action="store_true", help="print a list of motionsim search --json documents")
    _cluster_options(se)

    re_ = commands.add_parser("index-evaluate",
                              help="the retrieval benchmark by label, as motionsim index evaluate")
    retrieval_defaults = _core._retrieval_defaults()  # the library's request defaults, not copies
    re_.add_argument("index", help="library index (.msidx)")
    re_.add_argument("--labels", required=True, metavar="FILE.csv",
                     help="CSV manifest with a header row, a 'file' column and a label column")
    re_.add_argument("--label-column", default=retrieval_defaults["label_column"], metavar="NAME",
                     help=f"the manifest's label column [{retrieval_defaults['label_column']}]")
    re_.add_argument("--ignore-unlabelled", action="store_true",
                     help="manifest mismatches as warnings: unlisted clips are neither queries nor candidates")
    re_.add_argument("-k", type=int, default=retrieval_defaults["k"],
                     help=f"list length of every ranking [{retrieval_defaults['k']}]")
    re_.add_argument("--shortlist", type=int, metavar="N",
                     help=f"angular shortlist reranked by each metric, at least k (default {retrieval_defaults['shortlist']})")
    re_.add_argument("--queries", type=int, metavar="N",
                     help="a seeded, class-stratified sample of this many queries (default: all)")
    re_.add_argument("--seed", type=int, default=retrieval_defaults["seed"], metavar="S",
                     help=f"seed of the sample and the bootstrap [{retrieval_defaults['seed']}]")
    re_.add_argument("--band", type=_band, metavar="F", help="Sakoe-Chiba band of every DTW (fraction)")
    re_.add_argument("--bootstrap", type=int, default=retrieval_defaults["bootstrap"], metavar="N",
                     help=f"resamples of the classes (0: no intervals) [{retrieval_defaults['bootstrap']}]")
    re_.add_argument("--queries-per-task", type=int, metavar="N",
                     help="queries scored per task (default: about 4 tasks per worker thread, at most 64)")
    re_.add_argument("--json", action="store_true", help="print JSON (as motionsim index evaluate --json)")
    re_.add_argument("--report", metavar="DIR", help="write retrieval.json, retrieval.txt and report.html here")
    _cluster_options(re_)

    ix = commands.add_parser("index", help="build a library index on the cluster, as motionsim index build")
    ix.add_argument("paths", nargs="+", help="BVH/FBX files and folders of them")
    ix.add_argument("-o", "--output", required=True, metavar="LIBRARY.msidx", help="the index to write")
    _joint_options(ix)
    ix.add_argument("--recursive", action="store_true", help="read subfolders too")
    ix.add_argument("--files-per-task", type=int, default=16, metavar="N", help="files loaded per task [16]")
    ix.add_argument("--json", action="store_true", help="print the build report as JSON")
    _cluster_options(ix)
    return parser


def warn(message):
    print(f"{PROGRAM}: warning: {message}", file=sys.stderr)


def check_output(path, inputs):
    """Refuses, before a run, an output that is one of the inputs or whose
    folder does not exist."""
    target = os.path.abspath(path)
    for item in inputs:
        item = os.fspath(item)
        if "://" not in item and os.path.exists(item) and os.path.exists(target) and os.path.samefile(item, target):
            raise _errors.usage(f"refusing to overwrite input {item}")
    if not os.path.isdir(os.path.dirname(target)):
        raise _errors.output(f"{path}: cannot write: no such folder {os.path.dirname(target)}")


def write_atomic(path, text, inputs):
    """Writes `text` to `path` through a temporary file in the same folder,
    refusing to overwrite one of `inputs`."""
    check_output(path, inputs)
    target = os.path.abspath(path)
    folder = os.path.dirname(target)
    try:
        handle, temporary = tempfile.mkstemp(prefix=".motionsim-", dir=folder)
    except OSError as error:
        raise _errors.output(f"{path}: cannot write: {error.strerror or error}") from None
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.replace(temporary, target)
    except OSError as error:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise _errors.output(f"{path}: cannot write: {error.strerror or error}") from None


def pairwise_json(document):
    """The document with one matrix row per line (exact: Python's shortest
    round-trip float repr)."""
    lines = ["{"]
    keys = list(document)
    for i, key in enumerate(keys):
        end = "," if i + 1 < len(keys) else ""
        if key == "matrix":
            rows = document[key]
            lines.append('  "matrix": [' + ("" if rows else "]" + end))
            for r, row in enumerate(rows):
                lines.append("    " + json.dumps(row) + ("," if r + 1 < len(rows) else ""))
            if rows:
                lines.append("  ]" + end)
        else:
            lines.append(f"  {json.dumps(key)}: {json.dumps(document[key])}{end}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def pairwise_text(result):
    """The matrix for people: 4 significant digits, names as row and column heads."""
    def cell(value):
        return "-" if math.isnan(value) else f"{value:.4g}"

    rows = result.rows
    cells = [[cell(v) for v in row] for row in result.matrix.tolist()]
    width = max([len(n) for n in result.clips] + [len(c) for row in cells for c in row] + [1])
    head = max([len(n) for n in rows] + [1])
    kind = "queries x library" if result.queries is not None else (
        "each pair once, mirrored" if result.symmetric else "every ordered pair")
    out = [f"{result.metric}: {len(rows)} x {len(result.clips)} ({kind}); entry = column clip brought onto row clip",
           " " * head + "  " + "  ".join(n.rjust(width) for n in result.clips)]
    for name, row in zip(rows, cells):
        out.append(name.ljust(head) + "  " + "  ".join(c.rjust(width) for c in row))
    return "\n".join(out) + "\n"


def run_pairwise(args):
    from . import pairwise  # noqa: PLC0415

    if args.metric not in motionsim.METRICS:
        raise _errors.usage(f"--metric: unknown metric '{args.metric}'; valid metrics: "
                                   f"{', '.join(motionsim.METRICS)}")
    if args.output:
        check_output(args.output, list(args.paths) + list(args.queries or []))
    result = pairwise(args.paths, args.metric, args.warp, queries=args.queries, utw=args.utw, band=args.band,
                      joints=args.joints, joint_map=args.joint_map, symmetric=not args.full,
                      batch_size=args.batch_size, ship=args.ship, scheduler=args.scheduler, workers=args.workers,
                      threads_per_task=args.threads)
    for failure in result.failed:
        warn(failure.message)
    stats = result.stats
    print(f"{PROGRAM}: {stats.units} pairs in {stats.tasks} tasks on {stats.workers} worker threads; "
          f"{stats.wall_seconds:.4g} s", file=sys.stderr)
    document = pairwise_json(result.to_json_dict())
    if args.output:
        write_atomic(args.output, document, list(args.paths) + list(args.queries or []))
        print(f"{PROGRAM}: wrote {args.output}", file=sys.stderr)
    sys.stdout.write(document if args.json else pairwise_text(result))
    return result.failed[0].code if result.failed else 0


def run_evaluate(args):
    from . import RunReport, evaluate  # noqa: PLC0415

    if args.report:
        for path in args.paths:
            if os.path.exists(path) and os.path.exists(args.report) and os.path.samefile(path, args.report):
                raise _errors.usage(f"--report: refusing to write the report into input {path}")
    if args.triplets_per_task < 1:
        raise _errors.usage("--triplets-per-task must be 1 or more")
    report = RunReport()
    result = evaluate(args.paths, metrics=args.metrics, group=args.group, labels=args.labels,
                      label_column=args.label_column, ignore_unlabelled=args.ignore_unlabelled,
                      max_takes=args.max_takes, utw=args.utw, joints=args.joints,
                      joint_map=args.joint_map, band=args.band, bootstrap=args.bootstrap, seed=args.seed,
                      timing=not args.no_timing, triplets_per_task=args.triplets_per_task, ship=args.ship,
                      scheduler=args.scheduler, workers=args.workers, threads_per_task=args.threads, report=report,
                      report_dir=args.report)
    runs = [result]
    first = runs[0]
    for message in first.warnings:
        warn(message)
    document = json.loads(first.to_json())
    sizes = (document["runs"][0] if "runs" in document else document)["pairs"]
    print(f"{PROGRAM}: {len(first.movements)} movements; pairs: aligned {sizes.get('aligned', 0)}, "
          f"non-aligned {sizes.get('non-aligned', 0)}, similar {sizes.get('similar', 0)}, dissimilar "
          f"{sizes.get('dissimilar', 0)}; {first.seconds:.4g} s ({report.stats.tasks} tasks on "
          f"{report.stats.workers} worker threads)", file=sys.stderr)
    if args.report:
        pages = report.viewer_pages
        files = "scores.csv" if len(runs) == 1 else "scores-slerp.csv,scores-euler.csv"
        print(f"{PROGRAM}: wrote {args.report}/{{table1.md,table1.json,{files},report.html}} and {len(pages)} "
              f"viewer pages in {args.report}/viewers/", file=sys.stderr)
    sys.stdout.write(_core._runs_json(runs) if args.json else _core._runs_markdown(runs))
    return report.failed[0].code if report.failed else 0


def search_text(result):
    """One query's results for people, as motionsim search prints them."""
    if isinstance(result, dict):
        return f"query: {result['query']}\nerror: {result['error']}\n"
    return result.to_text()


def run_search(args):
    from . import RunReport, search  # noqa: PLC0415

    if args.exclude_self and args.include_self:
        raise _errors.usage("--exclude-self and --include-self contradict each other")
    report = RunReport()
    documents = search(args.queries, args.index, k=args.k, by=args.by, band=args.band, rerank=args.rerank,
                       shortlist=args.shortlist, subsequence=args.subsequence, exclude_self=not args.include_self,
                       shard_size=args.shard_size, ship=args.ship, scheduler=args.scheduler, workers=args.workers,
                       threads_per_task=args.threads, report=report, _as_results=True)
    for failure in report.failed:
        warn(failure.message)
    print(f"{PROGRAM}: {len(documents)} queries in {report.stats.tasks} tasks on {report.stats.workers} worker "
          f"threads; {report.stats.wall_seconds:.4g} s", file=sys.stderr)
    if args.json:
        sys.stdout.write(json.dumps([d if isinstance(d, dict) else d.to_dict() for d in documents], indent=2) + "\n")
    else:
        sys.stdout.write("\n".join(search_text(d) for d in documents))
    return report.failed[0].code if report.failed else 0


def run_index_evaluate(args):
    from . import RunReport, evaluate_index  # noqa: PLC0415

    report = RunReport()
    result = evaluate_index(args.index, args.labels, label_column=args.label_column,
                            ignore_unlabelled=args.ignore_unlabelled, k=args.k, shortlist=args.shortlist,
                            queries=args.queries, seed=args.seed, band=args.band, bootstrap=args.bootstrap,
                            queries_per_task=args.queries_per_task, ship=args.ship, scheduler=args.scheduler,
                            workers=args.workers, threads_per_task=args.threads, report=report)
    for line in result.warnings:
        warn(line)
    print(f"{PROGRAM}: {len(result.queries)} queries x {len(result.rankings)} rankings in {report.stats.tasks} "
          f"tasks on {report.stats.workers} worker threads; {result.seconds:.4g} s", file=sys.stderr)
    sys.stdout.write(result.to_json() + "\n" if args.json else result.to_text())
    if args.report:
        result.write_report(args.report)
        print(f"{PROGRAM}: wrote {args.report}/{{retrieval.json,retrieval.txt,report.html}}", file=sys.stderr)
    return 0


def run_index(args):
    from . import build_index  # noqa: PLC0415

    result = build_index(args.paths, args.output, joints=args.joints, joint_map=args.joint_map,
                         recursive=args.recursive, files_per_task=args.files_per_task, ship=args.ship,
                         scheduler=args.scheduler, workers=args.workers)
    for failure in result.skipped:
        warn(f"skipped {failure.message}")
    print(f"{PROGRAM}: indexed {result.clips_added} of {result.files} files into {result.output} "
          f"({result.clip_count} clips, {result.bytes} bytes) in {result.seconds:.4g} s", file=sys.stderr)
    if result.skipped:
        warn(f"{len(result.skipped)} of {result.files} files skipped (see above); the index holds the others")
    if args.json:
        sys.stdout.write(json.dumps(result.document, indent=2) + "\n")
    return 2 if result.skipped else 0  # as motionsim index build


def main(argv=None):
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.workers is not None and args.workers < 1:
            raise _errors.usage("--workers must be 1 or more")
        if args.threads < 0:
            raise _errors.usage("--threads must be 0 (all cores) or more")
        runners = {"pairwise": run_pairwise, "evaluate": run_evaluate, "search": run_search, "index": run_index,
                   "index-evaluate": run_index_evaluate}
        return runners[args.command](args)
    except UsageExit as error:
        print(f"{PROGRAM}: error: {error}", file=sys.stderr)
        return 1
    except motionsim.Error as error:
        print(f"{PROGRAM}: error: {error}", file=sys.stderr)
        return error.code
    except KeyboardInterrupt:
        print(f"{PROGRAM}: interrupted", file=sys.stderr)
        return 130
    except Exception as error:  # noqa: BLE001 - a cluster failure (e.g. a task whose workers kept dying)
        name = type(error).__name__
        print(f"{PROGRAM}: error: the cluster could not finish the run ({name}: {error})".replace("\n", " "),
              file=sys.stderr)
        return 2
