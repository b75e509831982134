"""The library index and search API: build_index, add_to_index, index_info
and search give what `motionsim index build|add|info --json` and `motionsim
search --json` print (compared key by key, leaving out only wall times and
creation times), errors are motionsim.Error subclasses with the command
line's messages, and the long calls release the GIL."""
import json
import shutil

import pytest

import motionsim
from conftest import TEST_DATA, cli_json, run_cli
from test_threads import releases_the_gil


@pytest.fixture(scope="module")
def clips(tmp_path_factory):
    """16 synthetic clips (4 movements of 4 takes) and a short query."""
    out = tmp_path_factory.mktemp("search-clips")
    motionsim.synth(out / "clips", movements=4, takes=4, frames=60, seed=17)
    files = sorted((out / "clips").glob("*.bvh"))
    short = out / "short_query.bvh"
    motionsim.save_bvh(motionsim.resample(motionsim.load(files[6]), 24), short)
    return {"folder": out / "clips", "files": files, "short": short, "root": out}


@pytest.fixture(scope="module")
def index(clips):
    path = clips["root"] / "library.msidx"
    cli_json("index", "build", clips["folder"], "-o", path, "--json")
    return path


def without_times(report):
    return {key: value for key, value in report.items() if key not in ("seconds", "created_at")}


def without_search_seconds(document):
    document = dict(document)
    document["stats"] = {k: v for k, v in document["stats"].items() if k != "seconds"}
    return document


def without_pruning_counts(document):
    """The pruning counts depend on thread timing (docs/search.md): with
    several threads only the candidates and the keys are fixed."""
    document = without_search_seconds(document)
    stats = document["stats"]
    document["stats"] = {"candidates": stats["candidates"], "keys": sorted(stats),
                         "bounds": sorted(stats["pruned"])}
    return document


def test_build_index_is_motionsim_index_build(clips, tmp_path):
    folder = tmp_path / "clips"
    shutil.copytree(clips["folder"], folder)
    shutil.copy(TEST_DATA / "broken_truncated.bvh", folder / "m_broken.bvh")
    code, out, _ = run_cli("index", "build", folder, "-o", tmp_path / "cli.msidx", "--json")
    assert code == 2  # one file skipped
    expected = json.loads(out)
    got = motionsim.build_index(folder, tmp_path / "py.msidx", threads=2)
    expected["index"] = got["index"]
    assert without_times(got) == without_times(expected)
    assert got["clips"] == 16 and len(got["skipped"]) == 1 and got["skipped"][0]["code"] == 2
    assert got["skipped"][0]["path"].endswith("m_broken.bvh")
    # The two files hold the same clips with the same values.
    cli_info = cli_json("index", "info", tmp_path / "cli.msidx", "--json", "--verify")
    py_info = motionsim.index_info(tmp_path / "py.msidx", verify=True)
    assert py_info["verified"] is True
    for info in (cli_info, py_info):
        info.pop("index")
        info.pop("created_at")
    assert py_info == cli_info


def test_index_info_is_motionsim_index_info(index):
    expected = cli_json("index", "info", index, "--json")
    got = motionsim.index_info(str(index))
    assert got == expected
    assert got["clip_count"] == 16 and "verified" not in got


def test_add_to_index_is_motionsim_index_add(clips, index, tmp_path):
    extra = tmp_path / "extra"
    motionsim.synth(extra, movements=1, takes=2, frames=50, seed=99)
    code, out, err = run_cli("index", "add", index, extra, "-o", tmp_path / "cli.msidx", "--json")
    assert code == 0, err
    expected = json.loads(out)
    got = motionsim.add_to_index(index, [extra], out=tmp_path / "py.msidx")
    expected["index"] = got["index"]
    assert without_times(got) == without_times(expected)
    assert got["clips"] == 18 and got["clips_kept"] == 16 and got["clips_added"] == 2
    # Files already indexed are left as indexed; in place (out=None) rewrites the index.
    in_place = tmp_path / "in_place.msidx"
    shutil.copy(tmp_path / "py.msidx", in_place)
    again = motionsim.add_to_index(in_place, clips["files"][:2] + [clips["short"]])
    assert again["index"] == str(in_place) and again["clips"] == 19 and len(again["duplicates"]) == 2
    assert motionsim.index_info(in_place)["clips"][-1]["name"] == "short_query"


@pytest.mark.parametrize("flags, options", [
    ([], {}),
    (["-k", "3", "--band", "0.1"], {"k": 3, "band": 0.1}),
    (["--by", "position", "-k", "5"], {"by": "position", "k": 5}),
    (["--rerank", "kendall-displacement", "-k", "4"], {"rerank": "kendall-displacement", "k": 4}),
    (["--rerank", "pearson-quaternion", "--shortlist", "6", "-k", "4"],
     {"rerank": "pearson-quaternion", "shortlist": 6, "k": 4}),
    (["--include-self", "-k", "20"], {"exclude_self": False, "k": 20}),
    (["--exclude-self", "-k", "2"], {"exclude_self": True, "k": 2}),
], ids=["clip", "band", "position", "rerank", "shortlist", "include-self", "exclude-self"])
def test_search_is_motionsim_search(clips, index, flags, options):
    for query in (clips["files"][0], clips["files"][9], clips["short"]):
        expected = cli_json("search", query, "--index", index, "--json", *flags)
        got = motionsim.search(str(query), str(index), **options)
        assert without_pruning_counts(got) == without_pruning_counts(expected)
        # On one thread the pruning counts are fixed too: every key, every value.
        expected = cli_json("search", query, "--index", index, "--json", *flags, "--threads", "1")
        got = motionsim.search(str(query), str(index), **dict(options, threads=1))
        assert without_search_seconds(got) == without_search_seconds(expected)
    assert expected["results"] and got["stats"]["candidates"] > 0


def test_subsequence_search_is_motionsim_search(clips, index):
    expected = cli_json("search", clips["short"], "--index", index, "--json", "--subsequence", "-k", "5",
                        "--threads", "1")
    got = motionsim.search(clips["short"], index, k=5, subsequence=True, threads=1)
    assert without_search_seconds(got) == without_search_seconds(expected)
    assert got["mode"] == "subsequence" and "cells" in got["stats"]


def test_search_of_a_loaded_motion(clips, index):
    query = clips["files"][3]
    by_path = motionsim.search(str(query), index, k=4, threads=1)
    by_motion = motionsim.search(motionsim.load(query), index, k=4, threads=1)
    # A loaded motion is named by its source: the same document, its own clip excluded.
    assert without_search_seconds(by_motion) == without_search_seconds(by_path)
    assert by_path["excluded"] == query.stem


def test_search_errors_are_the_command_lines(clips, index, tmp_path):
    with pytest.raises(motionsim.UsageError, match="k must be at least 1, got 0"):
        motionsim.search(clips["files"][0], index, k=0)
    with pytest.raises(motionsim.UsageError, match="needs a correlation metric name"):
        motionsim.search(clips["files"][0], index, rerank="angular")
    with pytest.raises(motionsim.UsageError, match="shortlist needs rerank"):
        motionsim.search(clips["files"][0], index, shortlist=12)
    with pytest.raises(motionsim.UsageError, match=r"shortlist must be at least k \(10\), got 3"):
        motionsim.search(clips["files"][0], index, rerank="kendall-displacement", shortlist=3)
    with pytest.raises(motionsim.UsageError, match="clip mode only"):
        motionsim.search(clips["short"], index, subsequence=True, band=0.1)
    with pytest.raises(motionsim.UsageError, match="unknown by 'euler'"):
        motionsim.search(clips["files"][0], index, by="euler")
    broken = TEST_DATA / "broken_missing_brace.bvh"
    with pytest.raises(motionsim.InvalidInputError) as error:
        motionsim.search(broken, index)
    code, _, err = run_cli("search", broken, "--index", index)
    assert code == error.value.code == 2 and str(error.value) in err
    with pytest.raises(motionsim.IncompatibleError) as error:
        motionsim.search(TEST_DATA / "two_bone_zxy.bvh", index)
    assert error.value.code == 3 and "two_bone_zxy.bvh" in str(error.value)
    not_index = tmp_path / "not.msidx"
    not_index.write_bytes(b"not an index at all" * 10)
    with pytest.raises(motionsim.InvalidInputError, match="not.msidx"):
        motionsim.search(clips["files"][0], not_index)
    with pytest.raises(motionsim.InvalidInputError, match="not.msidx"):
        motionsim.index_info(not_index)
    with pytest.raises(motionsim.InvalidInputError):
        motionsim.add_to_index(not_index, clips["files"][:1], out=tmp_path / "out.msidx")
    with pytest.raises(motionsim.UsageError, match="overwrite"):
        motionsim.build_index(clips["files"][:2], clips["files"][0])
    with pytest.raises(motionsim.InvalidInputError):
        motionsim.build_index([broken], tmp_path / "none.msidx")
    assert not (tmp_path / "none.msidx").exists()
    with pytest.raises(motionsim.OutputError):
        motionsim.build_index(clips["files"][:2], tmp_path / "missing-folder" / "x.msidx")


def test_index_and_search_release_the_gil(clips, tmp_path):
    long_folder = tmp_path / "long"
    motionsim.synth(long_folder, movements=4, takes=6, frames=400, seed=4)
    index = tmp_path / "long.msidx"
    motionsim.build_index(long_folder, index)
    query = sorted(long_folder.glob("*.bvh"))[0]
    calls = {
        "build_index": lambda: motionsim.build_index(long_folder, tmp_path / "again.msidx", threads=1),
        "add_to_index": lambda: motionsim.add_to_index(index, [clips["short"]], out=tmp_path / "added.msidx",
                                                       threads=1),
        "search": lambda: motionsim.search(query, index, k=24, exclude_self=False, threads=1,
                                           rerank="kendall-displacement", shortlist=24),
        "index_info": lambda: [motionsim.index_info(index, verify=True) for _ in range(20)],
    }
    for name, call in calls.items():
        assert releases_the_gil(call), name


def test_every_front_end_takes_the_librarys_search_defaults():
    # One set of defaults (search_job.h, search.h): the Index method's and the
    # distributed search's signatures and the help texts print the same ones.
    import inspect

    import motionsim.distributed as distributed
    from motionsim import _core
    from motionsim.distributed import _cli

    defaults = _core._search_defaults()
    assert defaults["shortlist"] == "5 x k"
    signature = inspect.signature(distributed.search)
    assert signature.parameters["k"].default == defaults["k"]
    assert signature.parameters["by"].default == defaults["by"]
    assert "(default 5 x k)" in motionsim.Index.search.__doc__
    assert "(default 5 x k)" in _core.evaluate_index.__doc__
    help_text = _cli.build_parser()._subparsers._group_actions[0].choices["search"].format_help()
    help_text = " ".join(help_text.split())  # argparse wraps the help to the terminal's width
    assert "[10]" in help_text and "(default 5 x k)" in help_text
    code, out, _ = run_cli("search", "--help")
    assert code == 0 and "(default 5 x k)" in out
