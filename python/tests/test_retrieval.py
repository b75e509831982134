"""motionsim.evaluate_index: the retrieval benchmark by label, the document
of ``motionsim index evaluate --json`` (compared key by key, leaving out only
the wall time), as a table and a pandas DataFrame, with the library's checks."""
import json

import pytest

import motionsim
from conftest import cli_json, run_cli


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    """9 synthetic clips (3 movements of 3 takes), their index and manifest."""
    out = tmp_path_factory.mktemp("retrieval")
    motionsim.synth(out / "takes", movements=3, takes=3, frames=60, seed=3)
    index = out / "lib.msidx"
    motionsim.build_index(out / "takes", index)
    rows = ["file,movement"]
    for path in sorted((out / "takes").glob("*.bvh")):
        rows.append(f"{path.name},{path.stem.rsplit('_', 1)[0]}")
    labels = out / "labels.csv"
    labels.write_text("\n".join(rows) + "\n")
    return {"index": index, "labels": labels, "root": out}


def without_seconds(document):
    return {k: v for k, v in document.items() if k != "seconds"}


@pytest.mark.parametrize("flags, options", [
    (["--bootstrap", "50"], {"bootstrap": 50}),
    (["-k", "2", "--band", "0.2", "--bootstrap", "0"], {"k": 2, "band": 0.2, "bootstrap": 0}),
    (["--queries", "4", "--seed", "7", "--bootstrap", "20"], {"queries": 4, "seed": 7, "bootstrap": 20}),
], ids=["default", "k-band", "sample"])
def test_evaluate_index_is_motionsim_index_evaluate(library, flags, options):
    expected = cli_json("index", "evaluate", library["index"], "--labels", library["labels"], "--json",
                        "--threads", "1", *flags)
    result = motionsim.evaluate_index(library["index"], library["labels"], threads=1, **options)
    assert without_seconds(result.to_dict()) == without_seconds(expected)
    assert without_seconds(json.loads(result.to_json())) == without_seconds(expected)
    assert result.rankings == [r["name"] for r in expected["rankings"]]
    assert len(result.rankings) == 17
    assert result.seconds > 0
    code, text, err = run_cli("index", "evaluate", library["index"], "--labels", library["labels"],
                              "--threads", "1", *flags)
    assert code == 0, err
    assert str(result) == result.to_text() == text


def test_the_frame_has_a_row_per_ranking_and_class(library):
    pytest.importorskip("pandas")
    result = motionsim.evaluate_index(library["index"], library["labels"], bootstrap=30)
    document = result.to_dict()
    frame = result.to_frame()
    assert len(frame) == 17 * (1 + 3)
    for ranking in document["rankings"]:
        rows = frame[frame["ranking"] == ranking["name"]]
        overall = rows[rows["class"].isna()].iloc[0]
        assert overall["precision"] == ranking["precision"]["value"]
        assert overall["map_low"] == ranking["map"]["low"]
        assert overall["queries"] == document["queries"] == 9
        by_class = rows[rows["class"].notna()]
        assert by_class["class"].tolist() == [c["label"] for c in ranking["classes"]]
        assert by_class["recall"].tolist() == [c["recall"] for c in ranking["classes"]]


def test_the_report_is_the_clis(library, tmp_path):
    result = motionsim.evaluate_index(library["index"], library["labels"], bootstrap=0)
    result.write_report(tmp_path / "report")
    assert sorted(p.name for p in (tmp_path / "report").iterdir()) == [
        "report.html", "retrieval.json", "retrieval.txt"]
    assert (tmp_path / "report" / "retrieval.txt").read_text() == result.to_text()


def test_bad_requests_are_the_librarys(library):
    with pytest.raises(motionsim.InvalidArgumentError, match="k") as bad_k:
        motionsim.evaluate_index(library["index"], library["labels"], k=0)
    assert isinstance(bad_k.value, ValueError)
    with pytest.raises(motionsim.NotFoundError):
        motionsim.evaluate_index(library["root"] / "none.msidx", library["labels"])
    with pytest.raises(motionsim.Error, match="no_such_column"):
        motionsim.evaluate_index(library["index"], library["labels"], label_column="no_such_column")
