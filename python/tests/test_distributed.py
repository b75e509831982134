"""motionsim.distributed on a LocalCluster of worker processes on 127.0.0.1
(no dashboard), shut down by the fixtures: bit-for-bit the single-process
results for 1 and 2 workers and several task sizes, files that fail to load
reported by name while the rest completes, and the command line against
`motionsim evaluate --json` key by key. Every wait is bounded (TIMEOUT)."""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

import motionsim
from conftest import TEST_DATA, bcu_takes, cli_path
from motionsim import distributed

TIMEOUT = 180  # seconds, for any one distributed call or command


@pytest.fixture(scope="module")
def shared_client(request):
    cluster, client = distributed.start_local_cluster(2)
    request.addfinalizer(cluster.close)
    request.addfinalizer(client.close)
    return client


@pytest.fixture(scope="module", params=[1, 2], ids=["1-worker", "2-workers"])
def client(request, shared_client):
    if request.param == 2:
        return shared_client
    cluster, one = distributed.start_local_cluster(1)
    request.addfinalizer(cluster.close)
    request.addfinalizer(one.close)
    return one


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    """Twelve synthetic clips (4 takes of 3 movements) of different lengths."""
    out = tmp_path_factory.mktemp("library")
    summary = motionsim.synth(out, movements=3, takes=4, frames=40, seed=21)
    return sorted(pathlib.Path(t["bvh"]) for t in summary["takes"])


@pytest.fixture(scope="module")
def takes(tmp_path_factory):
    """An evaluation's takes: 3 movements of 3 takes."""
    out = tmp_path_factory.mktemp("takes")
    motionsim.synth(out, movements=3, takes=3, frames=40, seed=5)
    return out


def loaded(paths):
    return [motionsim.load(p) for p in paths]


@pytest.mark.parametrize("batch_size", [1, 10, 100000])
@pytest.mark.parametrize("symmetric", [True, False], ids=["symmetric", "full"])
def test_pairwise_is_the_single_process_matrix(client, library, batch_size, symmetric):
    expected = motionsim.pairwise(loaded(library), "angular", band=0.2, symmetric=symmetric)
    result = distributed.pairwise([str(p) for p in library], "angular", client=client, band=0.2, symmetric=symmetric,
                                  batch_size=batch_size, timeout=TIMEOUT)
    assert result.matrix.tobytes() == expected.tobytes()  # bit for bit, no NaN
    assert result.clips == [p.stem for p in library] and result.failed == []
    n = len(library)
    assert result.stats.units == (n * (n + 1) // 2 if symmetric else n * n)
    # One entry against compare itself: clip 3 brought onto clip 0.
    a, b = motionsim.load(library[3]), motionsim.load(library[0])
    assert result.matrix[0, 3] == motionsim.compare(a, b, metrics="angular", warp="dtw", band=0.2)["scores"]["angular"]


def test_pairwise_folder_block_and_other_metrics(client, library):
    folder = library[0].parent
    motions = loaded(library)
    result = distributed.pairwise(folder, "kendall-displacement", warp="utw", client=client, queries=library[:2],
                                  batch_size=7, timeout=TIMEOUT)
    expected = motionsim.pairwise(motions, "kendall-displacement", warp="utw", queries=motions[:2])
    assert result.matrix.tobytes() == expected.tobytes()
    assert result.queries == [library[0].stem, library[1].stem] and result.matrix.shape == (2, len(library))
    document = result.to_json_dict()
    assert document["clips"] == result.clips and document["metric"] == "kendall-displacement"
    assert document["matrix"] == expected.tolist()


@pytest.mark.parametrize("ship", ["bytes", "url"])
def test_pairwise_clips_shipped_as_bytes_or_read_by_url(client, library, ship):
    expected = motionsim.pairwise(loaded(library[:5]), "position")
    if ship == "url":
        result = distributed.pairwise([p.as_uri() for p in library[:5]], "position", client=client, timeout=TIMEOUT)
    else:
        result = distributed.pairwise(library[:5], "position", client=client, ship="bytes", timeout=TIMEOUT)
    assert result.matrix.tobytes() == expected.tobytes()


def test_pairwise_failed_files_are_named_and_the_rest_completes(client, library, tmp_path):
    broken = TEST_DATA / "broken_truncated.bvh"
    two_bone = TEST_DATA / "two_bone_zxy.bvh"  # lacks the paper's joints
    missing = tmp_path / "missing.bvh"
    paths = [library[0], broken, library[1], two_bone, library[2], missing]
    result = distributed.pairwise(paths, "angular", client=client, batch_size=4, timeout=TIMEOUT)
    failed = {f.path: f for f in result.failed}
    assert sorted(failed) == sorted(str(p) for p in [broken, two_bone, missing])
    assert failed[str(broken)].code == 2 and failed[str(broken)].message.startswith(f"{broken}:")
    assert failed[str(two_bone)].code == 3 and str(two_bone) in failed[str(two_bone)].message
    assert failed[str(missing)].code == 2 and str(missing) in failed[str(missing)].message
    good = [0, 2, 4]
    bad = [1, 3, 5]
    assert np.isnan(result.matrix[bad]).all() and np.isnan(result.matrix[:, bad]).all()
    expected = motionsim.pairwise(loaded([library[0], library[1], library[2]]), "angular")
    assert result.matrix[np.ix_(good, good)].tobytes() == expected.tobytes()


def without_timing(document):
    """An evaluation JSON without the values that measure wall time
    (timing.seconds, the stage times and the per-frame times); their keys
    are kept, so the key sets are compared too."""
    runs = document["runs"] if "runs" in document else [document]
    for run in runs:
        timing = run["timing"]
        timing["seconds"] = None
        timing["stages"] = {stage: None for stage in timing["stages"]}
        for values in timing["metrics"].values():
            values["us_per_frame"] = values["min_us_per_frame"] = None
    return document


@pytest.mark.parametrize("triplets_per_task, dissimilar_batch", [(1, 256), (2, 4), (3, 1)])
def test_evaluate_is_the_single_process_evaluation(client, takes, triplets_per_task, dissimilar_batch):
    expected = motionsim.evaluate(takes, bootstrap=60, seed=3, band=0.4)
    report = distributed.RunReport()
    result = distributed.evaluate(takes, client=client, bootstrap=60, seed=3, band=0.4,
                                  triplets_per_task=triplets_per_task, dissimilar_batch=dissimilar_batch,
                                  report=report, timeout=TIMEOUT)
    assert isinstance(result, motionsim.Evaluation)
    assert without_timing(json.loads(result.to_json())) == without_timing(json.loads(expected.to_json()))
    assert result.scores == expected.scores  # every raw and normalised score, exactly
    assert report.failed == [] and report.stats.tasks >= 1
    assert json.loads(result.to_json())["timing"]["frames_timed"] == json.loads(expected.to_json())["timing"][
        "frames_timed"]


def test_evaluate_stops_on_a_broken_take_as_one_machine_and_reports_duplicates(shared_client, takes, tmp_path):
    folder = tmp_path / "takes"
    shutil.copytree(takes, folder)
    # A fourth movement whose second take is broken, and a take duplicated
    # under another movement's name (identical motion data).
    names = sorted(p.name for p in folder.glob("*.bvh"))
    shutil.copy(folder / names[0], folder / "Zigzag_01.bvh")
    shutil.copy(TEST_DATA / "broken_missing_brace.bvh", folder / "Zigzag_02.bvh")
    shutil.copy(folder / names[1], folder / "Zigzag_03.bvh")
    broken = str(folder / "Zigzag_02.bvh")
    # The same failure policy as one machine: the run stops with the take's error.
    with pytest.raises(motionsim.InvalidInputError) as single_error:
        motionsim.evaluate(folder, bootstrap=30, timing=False)
    report = distributed.RunReport()
    with pytest.raises(motionsim.InvalidInputError) as spread_error:
        distributed.evaluate(folder, client=shared_client, bootstrap=30, timing=False, report=report,
                             timeout=TIMEOUT)
    assert str(spread_error.value) == str(single_error.value) and broken in str(spread_error.value)
    assert [f.path for f in report.failed] == [broken] and report.failed[0].code == 2

    # Without the broken take, the duplicates are warned about as motionsim.evaluate warns.
    shutil.copy(folder / names[2], folder / "Zigzag_02.bvh")
    single = motionsim.evaluate(folder, bootstrap=30, timing=False)
    spread = distributed.evaluate(folder, client=shared_client, bootstrap=30, timing=False, triplets_per_task=2,
                                  timeout=TIMEOUT)
    assert any("identical motion data" in w for w in single.warnings)
    assert spread.warnings == single.warnings
    assert without_timing(json.loads(spread.to_json())) == without_timing(json.loads(single.to_json()))


def test_evaluate_manifest_uneven_movements_joints_all_and_band_as_one_machine(shared_client, tmp_path):
    """A manifest-labelled library of uneven movements (4, 5 and 7 takes:
    several triplets each, the seeded design), every joint, a band: the Dask
    path runs the library's plan and gives one machine's numbers."""
    folder = tmp_path / "lib"
    motionsim.synth(folder, movements=3, takes=7, frames=40, seed=4)
    files = sorted(p.name for p in folder.glob("*.bvh"))
    keep = {0: 4, 1: 5, 2: 7}  # takes kept per movement, by movement order in the names
    by_movement = {}
    for name in files:
        by_movement.setdefault(name.rsplit("_", 1)[0], []).append(name)
    rows = []
    for m, (movement, names) in enumerate(sorted(by_movement.items())):
        rows += [(name, f"label-{movement}") for name in names[:keep[m]]]
    manifest = tmp_path / "labels.csv"
    manifest.write_text("file,label\n" + "".join(f"lib/{n},{label}\n" for n, label in rows))
    options = dict(labels=manifest, label_column="label", ignore_unlabelled=True, joints="all", band=0.3,
                   bootstrap=40, seed=9, timing=False)
    expected = motionsim.evaluate(folder, **options)
    document = json.loads(expected.to_json())
    assert [m["takes_used"] for m in document["library"]["movements"]] == [4, 5, 7]
    assert document["library"]["triplets"] == 2 + 2 + 3
    assert document["warning_details"][0]["kind"] == "unlisted-input"
    assert document["warning_details"][0]["count"] == 21 - 16
    result = distributed.evaluate(folder, client=shared_client, timeout=TIMEOUT, triplets_per_task=2,
                                  dissimilar_batch=8, **options)
    assert without_timing(json.loads(result.to_json())) == without_timing(document)
    assert result.scores == expected.scores
    assert result.warnings == expected.warnings


def test_evaluate_on_the_papers_fbx_takes(shared_client):
    # The first four movements of the BCU takes (All_Fours holds the set's
    # duplicated pair of takes), loaded from FBX on the workers.
    grouping = motionsim._core._group_take_files([str(p) for p in bcu_takes()])
    paths = [take for _, takes, _ in grouping["movements"][:4] for take in takes]
    options = dict(metrics=["kendall-displacement", "angular"], bootstrap=50, timing=False)
    expected = motionsim.evaluate(paths, **options)
    result = distributed.evaluate(paths, client=shared_client, timeout=TIMEOUT, **options)
    assert without_timing(json.loads(result.to_json())) == without_timing(json.loads(expected.to_json()))
    assert result.warnings == expected.warnings


def test_evaluate_refusals(shared_client, takes, tmp_path):
    with pytest.raises(motionsim.UsageError):
        distributed.evaluate(takes, client=shared_client, utw="linear")
    with pytest.raises(motionsim.InvalidInputError, match="missing-folder"):
        distributed.evaluate(tmp_path / "missing-folder", client=shared_client)
    one = tmp_path / "one"
    one.mkdir()
    for path in sorted(takes.glob("*.bvh"))[:3]:
        shutil.copy(path, one / path.name)
    with pytest.raises(motionsim.IncompatibleError, match="at least two movements"):
        distributed.evaluate(one, client=shared_client)


# ---- The command line ------------------------------------------------------

def run_distributed(*args):
    """python3 -m motionsim.distributed ...: (exit code, stdout, stderr)."""
    result = subprocess.run([sys.executable, "-m", "motionsim.distributed", *map(str, args)], capture_output=True,
                            text=True, timeout=TIMEOUT, env=os.environ.copy())
    return result.returncode, result.stdout, result.stderr


def address(client):
    return client.scheduler.address


@pytest.mark.parametrize("utw", ["slerp", "both"])
def test_cli_evaluate_json_is_motionsim_evaluate_json(shared_client, takes, utw):
    common = ["--json", "--bootstrap", "40", "--seed", "9", "--utw", utw, "--metric", "kendall-displacement",
              "--metric", "angular", "--metric", "pearson-euler"]
    single = subprocess.run([cli_path(), "evaluate", takes, *common], capture_output=True, text=True, timeout=TIMEOUT)
    assert single.returncode == 0, single.stderr
    code, out, err = run_distributed("evaluate", takes, *common, "--scheduler", address(shared_client))
    assert code == 0, err
    expected, got = json.loads(single.stdout), json.loads(out)
    # Key by key, value by value; only the wall-time measurements differ.
    assert without_timing(got) == without_timing(expected)
    assert "motionsim.distributed: 3 movements; pairs: aligned 18, non-aligned 27, similar 108, dissimilar 12" in err


def test_cli_evaluate_text_and_report(shared_client, takes, tmp_path):
    code, out, err = run_distributed("evaluate", takes, "--bootstrap", "20", "--no-timing", "--report",
                                     tmp_path / "report", "--scheduler", address(shared_client))
    assert code == 0, err
    single = subprocess.run([cli_path(), "evaluate", takes, "--bootstrap", "20", "--no-timing"], capture_output=True,
                            text=True, timeout=TIMEOUT)
    assert out == single.stdout  # the same Table 1 text (no timing tables)
    assert sorted(p.name for p in (tmp_path / "report").iterdir()) == [
        "report.html", "scores.csv", "table1.json", "table1.md", "viewers"]
    assert f"wrote {tmp_path / 'report'}/" in err


def test_cli_pairwise_json_text_and_output_file(shared_client, library, tmp_path):
    paths = [str(p) for p in library[:4]]
    code, out, err = run_distributed("pairwise", *paths, "--metric", "angular", "--band", "0.2", "--json",
                                     "-o", tmp_path / "m.json", "--batch-size", "3", "--scheduler",
                                     address(shared_client))
    assert code == 0, err
    document = json.loads(out)
    expected = motionsim.pairwise(loaded(paths), "angular", band=0.2)
    assert document["clips"] == [p.stem for p in library[:4]] and document["metric"] == "angular"
    assert document["matrix"] == expected.tolist()
    assert json.loads((tmp_path / "m.json").read_text()) == document
    code, text, err = run_distributed("pairwise", *paths, "--band", "0.2", "--scheduler", address(shared_client))
    assert code == 0, err
    lines = text.splitlines()
    assert lines[0].startswith("angular: 4 x 4")
    assert lines[2].split()[0] == library[0].stem
    assert lines[2].split()[2] == f"{expected[0, 1]:.4g}"


def test_cli_pairwise_on_local_workers_with_a_bad_file(library):
    code, out, err = run_distributed("pairwise", library[0], library[1], TEST_DATA / "broken_channel_count.bvh",
                                     "--workers", "1", "--json")
    assert code == 2
    document = json.loads(out)
    assert document["matrix"][2] == [None, None, None] and document["matrix"][0][1] is not None
    warnings = [line for line in err.splitlines() if line.startswith("motionsim.distributed: warning: ")]
    assert len(warnings) == 1 and str(TEST_DATA / "broken_channel_count.bvh") in warnings[0]


def test_cli_on_dask_scheduler_and_dask_worker_processes(library, tmp_path):
    """The same command on a cluster started by hand, as on several machines:
    Debian's dask-scheduler and dask-worker, on 127.0.0.1, no dashboards."""
    scheduler_file = tmp_path / "scheduler.json"
    common = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=os.environ.copy())
    scheduler = subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--dashboard-address", "127.0.0.1:0", "--scheduler-file", str(scheduler_file)],
                                 **common)
    worker = None
    try:
        deadline = time.monotonic() + TIMEOUT
        while not scheduler_file.exists() or not scheduler_file.read_text().strip():
            assert time.monotonic() < deadline and scheduler.poll() is None, "dask-scheduler did not start"
            time.sleep(0.1)
        address = json.loads(scheduler_file.read_text())["address"]
        worker = subprocess.Popen(["dask-worker", "--scheduler-file", str(scheduler_file), "--host", "127.0.0.1",
                                   "--nthreads", "1", "--nworkers", "2", "--no-dashboard"], **common)
        paths = [str(p) for p in library[:5]]
        code, out, err = run_distributed("pairwise", *paths, "--band", "0.3", "--json", "--scheduler", address)
        assert code == 0, err
        expected = motionsim.pairwise(loaded(paths), "angular", band=0.3)
        assert json.loads(out)["matrix"] == expected.tolist()
    finally:
        for process in (worker, scheduler):
            if process is not None:
                process.terminate()
        for process in (worker, scheduler):
            if process is not None:
                try:
                    process.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait(timeout=30)


@pytest.mark.parametrize("args, code, message", [
    (["pairwise"], 1, "the following arguments are required"),
    (["pairwise", "x.bvh", "--metric", "cosine"], 1, "unknown metric 'cosine'"),
    (["pairwise", "x.bvh", "--band", "0"], 1, "--band"),
    (["frobnicate"], 1, "invalid choice"),
    (["evaluate", "missing-folder"], 2, "missing-folder"),
    (["pairwise", "x.bvh", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], 1, "--scheduler"),
])
def test_cli_errors_are_one_line_with_the_documented_code(args, code, message):
    exit_code, out, err = run_distributed(*args)
    lines = err.strip().splitlines()
    assert exit_code == code, err
    assert len(lines) == 1 and lines[0].startswith("motionsim.distributed: error: ") and message in lines[0], err
    assert out == ""


def test_cli_incompatible_and_unwritable_output(shared_client, takes, library, tmp_path):
    one = tmp_path / "one"
    one.mkdir()
    for path in sorted(takes.glob("*.bvh"))[:3]:
        shutil.copy(path, one / path.name)
    code, _, err = run_distributed("evaluate", one, "--scheduler", address(shared_client))
    assert code == 3 and "at least two movements" in err
    code, _, err = run_distributed("pairwise", library[0], library[1], "-o", tmp_path / "no" / "such" / "m.json",
                                   "--scheduler", address(shared_client))
    assert code == 4 and err.strip().splitlines()[-1].startswith("motionsim.distributed: error: ")
    code, _, err = run_distributed("pairwise", library[0], library[1], "-o", library[0], "--scheduler",
                                   address(shared_client))
    assert code == 1 and "refusing to overwrite input" in err


# ---- Library index and search ------------------------------------------------

def cli_json_of(*args):
    result = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, timeout=TIMEOUT)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def search_library(tmp_path_factory):
    """20 synthetic clips indexed by `motionsim index build`, and a short query."""
    out = tmp_path_factory.mktemp("search")
    motionsim.synth(out / "clips", movements=4, takes=5, frames=60, seed=13)
    index = out / "library.msidx"
    cli_json_of("index", "build", out / "clips", "-o", index, "--json")
    clips = sorted((out / "clips").glob("*.bvh"))
    short = out / "short_query.bvh"
    motionsim.save_bvh(motionsim.resample(motionsim.load(clips[5]), 24), short)
    return {"folder": out / "clips", "index": index, "clips": clips, "short": short}


def without_search_stats(document):
    document = dict(document)
    stats = document.pop("stats")
    return document, stats["candidates"]


def index_info(path):
    info = cli_json_of("index", "info", path, "--json", "--verify")
    for key in ("index", "created_at"):
        info.pop(key)
    return info


def test_build_index_writes_what_motionsim_index_build_writes(shared_client, search_library, tmp_path):
    folder = tmp_path / "clips"
    shutil.copytree(search_library["folder"], folder)
    shutil.copy(TEST_DATA / "broken_truncated.bvh", folder / "m_broken.bvh")
    single = subprocess.run([cli_path(), "index", "build", folder, "-o", tmp_path / "single.msidx", "--json"],
                            capture_output=True, text=True, timeout=TIMEOUT)
    assert single.returncode == 2  # one file skipped
    report = distributed.build_index(folder, tmp_path / "spread.msidx", client=shared_client, files_per_task=3,
                                     timeout=TIMEOUT)
    expected = json.loads(single.stdout)
    assert [(f.path, f.code, f.message) for f in report.skipped] == [
        (s["path"], s["code"], s["error"]) for s in expected["skipped"]]
    assert report.clips_added == expected["clips_added"] == 20 and report.bytes == expected["bytes"]
    assert index_info(tmp_path / "spread.msidx") == index_info(tmp_path / "single.msidx")
    # The clips' data too: the same search results from either file.
    for query in search_library["clips"][:2]:
        a = cli_json_of("search", query, "--index", tmp_path / "single.msidx", "--json", "-k", "20")
        b = cli_json_of("search", query, "--index", tmp_path / "spread.msidx", "--json", "-k", "20")
        assert a["results"] == b["results"]


@pytest.mark.parametrize("shard_size", [1, 7, 1000])
@pytest.mark.parametrize("flags, options", [
    ([], {}),
    (["--band", "0.1", "-k", "4"], {"band": 0.1, "k": 4}),
    (["--rerank", "kendall-displacement", "-k", "3"], {"rerank": "kendall-displacement", "k": 3}),
    (["--rerank", "pearson-quaternion", "--shortlist", "6", "--by", "position", "-k", "4"],
     {"rerank": "pearson-quaternion", "shortlist": 6, "by": "position", "k": 4}),
    (["--include-self", "-k", "25"], {"exclude_self": False, "k": 25}),
], ids=["clip", "band", "rerank", "rerank-position", "include-self"])
def test_search_is_motionsim_search(shared_client, search_library, flags, options, shard_size):
    queries = [search_library["clips"][0], search_library["clips"][11], search_library["short"]]
    got = distributed.search(queries, search_library["index"], client=shared_client, shard_size=shard_size,
                             timeout=TIMEOUT, **options)
    for query, document in zip(queries, got):
        expected = cli_json_of("search", query, "--index", search_library["index"], "--json", *flags)
        assert without_search_stats(document) == without_search_stats(expected)
        assert sorted(document["stats"]) == sorted(expected["stats"])


@pytest.mark.parametrize("shard_size", [3, 1000])
def test_subsequence_search_is_motionsim_search(shared_client, search_library, shard_size):
    queries = [search_library["short"]]
    got = distributed.search(queries, search_library["index"], client=shared_client, k=5, subsequence=True,
                             shard_size=shard_size, timeout=TIMEOUT)
    expected = cli_json_of("search", queries[0], "--index", search_library["index"], "--json", "-k", "5",
                           "--subsequence")
    assert without_search_stats(got[0]) == without_search_stats(expected)


def test_search_reports_a_bad_query_by_name_and_searches_the_rest(shared_client, search_library):
    broken = TEST_DATA / "broken_missing_brace.bvh"
    two_bone = TEST_DATA / "two_bone_zxy.bvh"
    report = distributed.RunReport()
    got = distributed.search([broken, search_library["clips"][3], two_bone], search_library["index"],
                             client=shared_client, k=3, timeout=TIMEOUT, report=report)
    assert got[0]["error"].startswith(f"{broken}:") and got[0]["code"] == 2
    assert got[2]["code"] == 3 and str(two_bone) in got[2]["error"]
    expected = cli_json_of("search", search_library["clips"][3], "--index", search_library["index"], "--json",
                           "-k", "3")
    assert without_search_stats(got[1]) == without_search_stats(expected)
    assert [f.path for f in report.failed] == [str(broken), str(two_bone)]
    with pytest.raises(motionsim.UsageError, match="rerank needs a correlation"):
        distributed.search([broken], search_library["index"], client=shared_client, rerank="angular")


@pytest.mark.parametrize("metric", ["angular", "kendall-displacement"])
def test_pairwise_over_an_index(shared_client, search_library, metric):
    index = motionsim.Index(search_library["index"])
    n = len(index)
    pairs = np.array([(c, r) for r in range(n) for c in range(n)])
    expected = index._pair_scores(pairs, metric, 0.2).reshape(n, n)
    full = distributed.pairwise(search_library["index"], metric, client=shared_client, band=0.2, symmetric=False,
                                batch_size=30, timeout=TIMEOUT)
    assert full.matrix.tobytes() == expected.tobytes() and full.clips == [c.name for c in index.clips]
    mirrored = distributed.pairwise(search_library["index"], metric, client=shared_client, band=0.2, timeout=TIMEOUT)
    upper = np.triu_indices(n)
    assert mirrored.matrix[upper].tobytes() == expected[upper].tobytes()
    assert np.array_equal(mirrored.matrix, mirrored.matrix.T)


def test_cli_search_and_index(shared_client, search_library, tmp_path):
    code, out, err = run_distributed("index", search_library["folder"], "-o", tmp_path / "lib.msidx", "--json",
                                     "--scheduler", address(shared_client))
    assert code == 0, err
    assert json.loads(out)["clips"] == 20
    queries = [search_library["clips"][2], search_library["clips"][9]]
    code, out, err = run_distributed("search", *queries, "--index", tmp_path / "lib.msidx", "-k", "4", "--json",
                                     "--scheduler", address(shared_client))
    assert code == 0, err
    documents = json.loads(out)
    assert len(documents) == 2
    for query, document in zip(queries, documents):
        expected = cli_json_of("search", query, "--index", tmp_path / "lib.msidx", "-k", "4", "--json")
        assert without_search_stats(document) == without_search_stats(expected)
    code, text, err = run_distributed("search", queries[0], "--index", tmp_path / "lib.msidx", "-k", "2",
                                      "--scheduler", address(shared_client))
    assert code == 0, err
    assert text.splitlines()[0] == f"query: {queries[0]}" and "rank  clip" in text


# ---- Retrieval benchmark by label (index evaluate) ---------------------------

@pytest.fixture(scope="module")
def retrieval_library(search_library, tmp_path_factory):
    """search_library's 20 clips with two manifests: by movement, and a mixed
    label dealt round the clips (so the rankings score between 0 and 1 and
    every query's lists matter)."""
    out = tmp_path_factory.mktemp("retrieval")
    rows = ["file,movement,mixed"]
    for number, path in enumerate(search_library["clips"]):
        rows.append(f"{path.name},{path.stem.rsplit('_', 1)[0]},{'ABC'[number % 3]}")
    labels = out / "labels.csv"
    labels.write_text("\n".join(rows) + "\n")
    return {"index": search_library["index"], "labels": labels}


def without_seconds(document):
    return {k: v for k, v in document.items() if k != "seconds"}


@pytest.mark.parametrize("queries_per_task", [None, 1, 7])
@pytest.mark.parametrize("options", [{}, {"label_column": "mixed", "queries": 11, "band": 0.3, "k": 4}],
                         ids=["movement", "mixed-sample-band"])
def test_evaluate_index_is_motionsim_index_evaluate(client, retrieval_library, queries_per_task, options):
    expected = motionsim.evaluate_index(retrieval_library["index"], retrieval_library["labels"], **options)
    result = distributed.evaluate_index(retrieval_library["index"], retrieval_library["labels"], client=client,
                                        queries_per_task=queries_per_task, timeout=TIMEOUT, **options)
    assert without_seconds(result.to_dict()) == without_seconds(expected.to_dict())
    assert result.to_text().splitlines()[1:] == expected.to_text().splitlines()[1:]


def test_evaluate_index_with_the_index_shipped_as_bytes(shared_client, retrieval_library):
    expected = motionsim.evaluate_index(retrieval_library["index"], retrieval_library["labels"], queries=6)
    report = distributed.RunReport()
    result = distributed.evaluate_index(retrieval_library["index"], retrieval_library["labels"],
                                        client=shared_client, queries=6, ship="bytes", queries_per_task=2,
                                        report=report, timeout=TIMEOUT)
    assert without_seconds(result.to_dict()) == without_seconds(expected.to_dict())
    assert report.stats.tasks == 3 and report.stats.units == 6


def test_evaluate_index_refusals_are_the_librarys_before_any_task(shared_client, retrieval_library, tmp_path):
    index, labels = retrieval_library["index"], retrieval_library["labels"]
    with pytest.raises(motionsim.InvalidArgumentError, match="k must be at least 1"):
        distributed.evaluate_index(index, labels, client=shared_client, k=0)
    with pytest.raises(motionsim.Error, match="no 'nope' column"):
        distributed.evaluate_index(index, labels, client=shared_client, label_column="nope")
    with pytest.raises(motionsim.Error, match="none.msidx"):
        distributed.evaluate_index(tmp_path / "none.msidx", labels, client=shared_client)
    with pytest.raises(motionsim.Error, match="queries_per_task"):
        distributed.evaluate_index(index, labels, client=shared_client, queries_per_task=0)
    # What a worker is given pickles, and scores ranges of the plan's queries.
    import pickle  # noqa: PLC0415

    plan = motionsim._core._retrieval_plan(index, labels)
    work = pickle.loads(pickle.dumps(plan.work))
    with motionsim.Index(index) as opened:
        assert opened._retrieval_scores(work, 0, 2).shape == (2, 17, 4)
        with pytest.raises(motionsim.InvalidArgumentError, match="outside the plan"):
            opened._retrieval_scores(work, 0, work.queries + 1)


def test_cli_index_evaluate_json_text_and_report(shared_client, retrieval_library, tmp_path):
    index, labels = retrieval_library["index"], retrieval_library["labels"]
    code, out, err = run_distributed("index-evaluate", index, "--labels", labels, "--label-column", "mixed",
                                     "-k", "3", "--json", "--scheduler", address(shared_client))
    assert code == 0, err
    expected = cli_json_of("index", "evaluate", index, "--labels", labels, "--label-column", "mixed", "-k", "3",
                           "--json")
    assert without_seconds(json.loads(out)) == without_seconds(expected)
    code, text, err = run_distributed("index-evaluate", index, "--labels", labels, "--report", tmp_path / "report",
                                      "--scheduler", address(shared_client))
    assert code == 0, err
    assert "angular" in text and "rerank:kendall-displacement" in text
    for name in ("retrieval.json", "retrieval.txt", "report.html"):
        assert (tmp_path / "report" / name).exists()
    code, _, err = run_distributed("index-evaluate", index, "--labels", tmp_path / "none.csv",
                                   "--scheduler", address(shared_client))
    assert code == 2 and err.strip().splitlines()[-1].startswith("motionsim.distributed: error: ")
    assert "none.csv" in err
