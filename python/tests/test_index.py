"""motionsim.Index: an index opened once, searched many times (from several
threads at once), with the results of ``motionsim search --json`` (compared
key by key, leaving out only the wall time), results as objects and as a
pandas DataFrame, and the library's checks."""
import json
import os
from concurrent.futures import ThreadPoolExecutor

import pytest

import motionsim
from conftest import cli_json, run_cli
from test_threads import releases_the_gil


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    """12 synthetic clips (4 movements of 3 takes) and their index."""
    out = tmp_path_factory.mktemp("index-clips")
    motionsim.synth(out / "clips", movements=4, takes=3, frames=70, seed=5)
    files = sorted((out / "clips").glob("*.bvh"))
    index = out / "library.msidx"
    motionsim.build_index(out / "clips", index)
    return {"files": files, "index": index, "root": out}


def without_seconds(document):
    document = dict(document)
    document["stats"] = {k: v for k, v in document["stats"].items() if k != "seconds"}
    return document


def test_index_lists_its_clips_as_index_info(library):
    info = motionsim.index_info(library["index"])
    with motionsim.Index(library["index"]) as index:
        assert len(index) == info["clip_count"] == 12
        assert [(c.name, c.path, c.frames, c.fps) for c in index.clips] == [
            (c["name"], c["path"], c["frames"], c["fps"]) for c in info["clips"]]
        assert index.path == str(library["index"])
        assert not index.closed
    assert index.closed
    with pytest.raises(motionsim.UsageError, match="closed"):
        index.search(library["files"][0])
    with pytest.raises(motionsim.UsageError, match="closed"):
        len(index)


@pytest.mark.parametrize("flags, options", [
    ([], {}),
    (["-k", "3", "--band", "0.2"], {"k": 3, "band": 0.2}),
    (["--by", "position", "-k", "5"], {"by": "position", "k": 5}),
    (["--rerank", "kendall-displacement", "-k", "4"], {"rerank": "kendall-displacement", "k": 4}),
    (["--subsequence", "-k", "2"], {"subsequence": True, "k": 2}),
    (["--include-self", "-k", "12"], {"exclude_self": False, "k": 12}),
], ids=["clip", "band", "position", "rerank", "subsequence", "include-self"])
def test_search_is_motionsim_search(library, flags, options):
    with motionsim.Index(library["index"]) as index:
        for query in (library["files"][0], library["files"][7]):
            expected = cli_json("search", query, "--index", library["index"], "--json", "--threads", "1", *flags)
            results = index.search(str(query), threads=1, **options)
            document = results.to_dict()
            assert without_seconds(document) == without_seconds(expected)
            assert without_seconds(json.loads(results.to_json())) == without_seconds(expected)
            # The objects carry the document's fields, row by row.
            assert len(results) == len(expected["results"]) > 0
            for hit, row in zip(results, expected["results"]):
                assert hit.to_dict() == row
                assert (hit.rank, hit.clip, hit.path, hit.distance, hit.score, hit.index_clip) == (
                    row["rank"], row["clip"], row["path"], row["distance"], row["score"], row["index_clip"])
            assert results[-1].rank == len(results)
            assert results.stats == document["stats"]
            assert results.query == str(query)
            # The table is the command's, apart from the time at the end.
            code, out, _ = run_cli("search", query, "--index", library["index"], "--threads", "1", *flags)
            assert code == 0
            assert results.to_text().rsplit(";", 1)[0] == out.rsplit(";", 1)[0]


def test_a_query_by_motion_or_by_clip_name(library):
    query = library["files"][4]
    with motionsim.Index(library["index"]) as index:
        by_path = index.search(query, k=5, threads=1).to_dict()
        by_motion = index.search(motionsim.load(query), k=5, threads=1).to_dict()
        by_name = index.search(query.stem, k=5, threads=1).to_dict()
    assert without_seconds(by_motion) == without_seconds(by_path)
    assert by_path["excluded"] == by_name["excluded"] == query.stem
    # A clip of the index is named by its stored (absolute) path.
    assert by_name["query"] == os.path.normpath(os.path.abspath(query))
    assert by_name["results"] == by_path["results"]


def test_search_convenience_is_the_index_search(library):
    query = library["files"][2]
    with motionsim.Index(library["index"]) as index:
        expected = index.search(query, k=4, rerank="pearson-quaternion", threads=1).to_dict()
    got = motionsim.search(query, library["index"], k=4, rerank="pearson-quaternion", threads=1)
    assert without_seconds(got) == without_seconds(expected)


def test_to_frame_has_a_row_per_result(library):
    pandas = pytest.importorskip("pandas")
    with motionsim.Index(library["index"]) as index:
        results = index.search(library["files"][1], k=6, threads=1)
    frame = results.to_frame()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == ["rank", "clip", "path", "distance", "score", "start_frame", "end_frame",
                                   "start_s", "end_s", "index_clip"]
    assert frame["rank"].tolist() == list(range(1, 7))
    assert frame["distance"].tolist() == [hit.distance for hit in results]
    assert frame["clip"].tolist() == [hit.clip for hit in results]


def test_one_index_searched_from_several_threads(library):
    files = library["files"]
    with motionsim.Index(library["index"]) as index:
        serial = [without_seconds(index.search(f, k=4, band=0.3, threads=1).to_dict()) for f in files]
        with ThreadPoolExecutor(4) as pool:
            parallel = list(pool.map(lambda f: without_seconds(index.search(f, k=4, band=0.3, threads=1).to_dict()),
                                     files * 3))
        assert parallel == serial * 3
        assert releases_the_gil(lambda: [index.search(f, k=11, threads=1, rerank="kendall-displacement",
                                                      shortlist=11) for f in files])


def test_search_problems_are_all_named_before_any_file_is_read(library):
    with motionsim.Index(library["index"]) as index:
        with pytest.raises(motionsim.UsageError) as error:
            index.search("no-such-file.bvh", k=0, by="euler", band=-1.0, shortlist=3)
        message = str(error.value)
        for part in ("k must be at least 1, got 0", "unknown by 'euler'", "band must be a positive fraction",
                     "shortlist needs rerank"):
            assert part in message
        with pytest.raises(motionsim.UsageError, match="rerank applies to clip mode only"):
            index.search(library["files"][0], subsequence=True, rerank="kendall-euler")
        with pytest.raises(motionsim.InvalidInputError, match="no-such-file.bvh"):
            index.search("no-such-file.bvh")
    with pytest.raises(motionsim.InvalidInputError):
        motionsim.Index(library["root"] / "missing.msidx")


def test_distributed_search_checks_are_the_librarys(library):
    from motionsim import _core  # noqa: PLC0415

    with pytest.raises(motionsim.UsageError, match="k must be at least 1, got 0; unknown by 'x'"):
        _core._check_search(k=0, by="x")
    with pytest.raises(motionsim.UsageError, match="unknown search option 'kk'"):
        _core._check_search(kk=1)
    _core._check_search(k=3, rerank="kendall-euler", shortlist=5)
