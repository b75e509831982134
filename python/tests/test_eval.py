"""evaluate against `motionsim evaluate`: the same JSON, Table 1 records and
per-pair score records that match it, the report folder, the errors."""
import csv
import json
import math

import pytest

import motionsim
from conftest import bcu_takes, cli_error, run_cli, same_error_line

OPTIONS = dict(metrics=["pearson-euler", "kendall-displacement", "angular", "pointcloud"], bootstrap=40, seed=3,
               timing=False)
FLAGS = ["--metric", "pearson-euler", "--metric", "kendall-displacement", "--metric", "angular", "--metric",
         "pointcloud", "--bootstrap", "40", "--seed", "3", "--no-timing"]


def without_timing(text):
    result = json.loads(text)
    result.pop("timing")  # wall times: the only part that varies between runs
    return result


@pytest.fixture(scope="module")
def runs(synth_takes, tmp_path_factory):
    """(Python's Evaluation, the CLI's JSON, the CLI's scores.csv rows)."""
    report = tmp_path_factory.mktemp("cli-report")
    code, out, err = run_cli("evaluate", *synth_takes, "--json", "--report", report, *FLAGS)
    assert code == 0, err
    with open(report / "scores.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return motionsim.evaluate(synth_takes, **OPTIONS), json.loads(out), rows


def same(a, b):
    return a == b or (math.isnan(a) and math.isnan(b))


def test_json_equals_the_cli(runs):
    evaluation, cli, _ = runs
    python = without_timing(evaluation.to_json())
    cli = dict(cli)
    cli.pop("timing")
    assert python == cli


def test_table1_records_are_the_json_values(runs):
    evaluation, cli, _ = runs
    rows = evaluation.table1
    keys = [row["key"] for row in rows]
    # Rows in the paper's order: the metrics of a parameterisation, its mean, ...
    assert keys == ["pearson-euler", "mean-euler", "kendall-displacement", "mean-displacement", "mean-pearson",
                    "mean-kendall", "angular", "pointcloud"]
    for row in rows:
        source = cli["means"][row["key"]] if row["is_mean"] else cli["metrics"][row["key"]]
        for comparison in ("alignment", "similarity"):
            for statistic in ("overlap", "map"):
                value = source[comparison][statistic]
                low, high = source[comparison][statistic + "_ci"]
                assert row[f"{comparison}_{statistic}"] == value
                assert same(row[f"{comparison}_{statistic}_low"], low)
                assert same(row[f"{comparison}_{statistic}_high"], high)
                assert low <= value <= high or statistic == "map"


def test_metric_results_are_the_json_values(runs):
    evaluation, cli, _ = runs
    assert evaluation.metrics == [r["metric"] for r in evaluation.metric_results]
    for result in evaluation.metric_results:
        source = cli["metrics"][result["metric"]]
        for comparison in ("alignment", "similarity"):
            ours, theirs = result[comparison], source[comparison]
            assert ours["overlap"]["value"] == theirs["overlap"]
            assert [ours["overlap"]["low"], ours["overlap"]["high"]] == theirs["overlap_ci"]
            assert ours["map"]["value"] == theirs["map"]
            assert ours["mean_first"] == theirs["mean_more_similar_set"]
            assert ours["mean_second"] == theirs["mean_other_set"]
            assert ours["expected_direction"] == theirs["expected_direction"]


def test_score_records_are_the_cli_csv(runs):
    evaluation, cli, rows = runs
    records = evaluation.scores
    # 4 metrics x (6m + 9m + 36m + 4 C(m, 2)) pairs for m = 2 movements.
    assert len(records) == len(rows) == 4 * (12 + 18 + 72 + 4)
    for record, row in zip(records, rows):
        assert record["set"] == row["set"] and record["a"] == row["a"] and record["b"] == row["b"]
        assert record["metric"] == row["metric"]
        assert record["score"] == float(row["score"]) and record["raw_score"] == float(row["raw_score"])
    sets = {r["set"] for r in records}
    assert sets == {"aligned", "non-aligned", "similar", "dissimilar"}


def test_records_make_a_data_frame(runs):
    evaluation, _, _ = runs
    records = evaluation.scores
    # What pandas.DataFrame(records) needs: a list of flat dicts with the
    # same keys and scalar values.
    assert all(list(r) == ["utw", "set", "a", "b", "metric", "score", "raw_score"] for r in records)
    assert all(isinstance(v, (str, float)) for r in records for v in r.values())
    pandas = pytest.importorskip("pandas", reason="pandas is optional")
    frame = pandas.DataFrame(records)
    assert frame.shape == (len(records), 7)
    assert pandas.DataFrame(evaluation.table1).shape[0] == len(evaluation.table1)


def test_manifest_labels_and_every_take(synth_takes, tmp_path):
    """Labels from a manifest (one movement's takes relabelled into the
    other's: one movement of six takes, two triplets) equal the CLI's."""
    manifest = tmp_path / "labels.csv"
    rows = [(p.name, "All") for p in synth_takes] + [("unused.bvh", "All")]
    manifest.write_text("file,movement\n" + "".join(f"{f},{m}\n" for f, m in rows))
    with pytest.raises(motionsim.InvalidInputError, match="matches no input: unused.bvh"):
        motionsim.evaluate(synth_takes, labels=manifest, **OPTIONS)
    # One movement is too few; relabel into two movements of 4 and 2 takes: the second is skipped.
    manifest.write_text("file,movement\n" + "".join(f"{p.name},{'A' if i < 4 else 'B'}\n"
                                                     for i, p in enumerate(synth_takes)))
    with pytest.raises(motionsim.IncompatibleError, match="at least two movements"):
        motionsim.evaluate(synth_takes, labels=manifest, **OPTIONS)
    manifest.write_text("file,movement\n" + "".join(f"{p.name},{'A' if i < 3 else 'B'}\n"
                                                     for i, p in enumerate(synth_takes)))
    evaluation = motionsim.evaluate(synth_takes, labels=manifest, **OPTIONS)
    assert sorted(m["name"] for m in evaluation.movements) == ["A", "B"]  # in file-name order
    code, out, err = run_cli("evaluate", *synth_takes, "--labels", manifest, "--json", *FLAGS)
    assert code == 0, err
    assert without_timing(evaluation.to_json()) == without_timing(out)


def test_results_do_not_depend_on_threads(synth_takes):
    one = motionsim.evaluate(synth_takes, threads=1, **OPTIONS)
    two = motionsim.evaluate(synth_takes, threads=2, **OPTIONS)
    assert without_timing(one.to_json()) == without_timing(two.to_json())
    assert one.scores == two.scores


def test_settings_movements_and_markdown(runs, synth_takes):
    evaluation, cli, _ = runs
    assert evaluation.bootstrap == 40 and evaluation.seed == 3 and evaluation.utw_modes == ["slerp"]
    assert [m["name"] for m in evaluation.movements] == ["Jog", "Walk"]
    assert evaluation.joint_names == cli["settings"]["joints"]
    assert evaluation.timing == []
    code, text, err = run_cli("evaluate", *synth_takes, *FLAGS)
    assert code == 0, err
    assert evaluation.markdown() == text  # the command line's text output
    assert "<svg" in evaluation.html()


def test_claims_are_the_json_claims(runs):
    evaluation, cli, _ = runs
    claims = evaluation.claims
    assert [c["key"] for c in claims] == [c["key"] for c in cli["claims"]]
    for ours, theirs in zip(claims, cli["claims"]):
        assert ours["utw"] == "slerp"
        assert ours["verdict"] == theirs["verdict"] and ours["statement"] == theirs["statement"]
        assert len(ours["comparisons"]) == len(theirs["comparisons"])
        assert ours["holds"] + ours["not_separated"] + ours["reversed"] == len(ours["comparisons"])
        assert ours["task"] == theirs["task"]
        assert (ours["holds"], ours["not_separated"], ours["reversed"]) == \
               (theirs["holds"], theirs["not_separated"], theirs["reversed"])
        for a, b in zip(ours["comparisons"], theirs["comparisons"]):
            assert (a["a"], a["b"], a["verdict"]) == (b["a"]["key"], b["b"]["key"], b["verdict"])
            for ours_diff, theirs_diff in ((a["overlap"], b["overlap_diff"]), (a["map"], b["map_diff"])):
                assert ours_diff["value"] == theirs_diff["value"]
                assert [ours_diff["low"], ours_diff["high"]] == theirs_diff["ci"]
                assert ours_diff["verdict"] == theirs_diff["verdict"]


def test_both_utw_modes_equal_the_cli(synth_takes, tmp_path):
    code, out, err = run_cli("evaluate", *synth_takes, "--json", "--utw", "both", "--report", tmp_path, *FLAGS)
    assert code == 0, err
    evaluation = motionsim.evaluate(synth_takes, utw="both", **OPTIONS)
    assert evaluation.utw_modes == ["slerp", "euler"]
    python, cli = json.loads(evaluation.to_json()), json.loads(out)
    for document in (python, cli):
        for run in document["runs"]:
            run.pop("timing")
    assert python == cli
    for mode in ("slerp", "euler"):
        with open(tmp_path / f"scores-{mode}.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        records = [r for r in evaluation.scores if r["utw"] == mode]
        assert [(r["set"], r["a"], r["b"], r["metric"], r["score"]) for r in records] == \
               [(r["set"], r["a"], r["b"], r["metric"], float(r["score"])) for r in rows]
    assert {r["utw"] for r in evaluation.table1} == {"slerp", "euler"}
    assert {r["utw"] for r in evaluation.claims} == {"slerp", "euler"}


def test_timing_tables(synth_takes):
    evaluation = motionsim.evaluate(synth_takes, metrics=["angular", "kendall-euler"], bootstrap=0)
    # In the order given, as ``motionsim evaluate --metric angular --metric kendall-euler``.
    assert [t["metric"] for t in evaluation.timing] == ["angular", "kendall-euler"]
    assert "Table 2" in evaluation.markdown() or "Table 3" in evaluation.markdown()
    assert all(t["mean_us_per_frame"] > 0 and t["paper_us_per_frame"] > 0 for t in evaluation.timing)
    assert math.isnan(evaluation.table1[0]["alignment_overlap_low"])  # no bootstrap, no interval


def test_write_report(runs, synth_takes, tmp_path):
    evaluation, _, rows = runs
    evaluation.write_report(tmp_path / "report")
    for name in ("table1.md", "table1.json", "scores.csv", "report.html"):
        assert (tmp_path / "report" / name).is_file()
    with open(tmp_path / "report" / "scores.csv", newline="") as f:
        assert list(csv.DictReader(f)) == rows
    # The same viewer pages as the command line's report, byte for byte.
    code, _, err = run_cli("evaluate", *synth_takes, "--report", tmp_path / "cli", *FLAGS)
    assert code == 0, err
    pages = sorted(p.name for p in (tmp_path / "report" / "viewers").iterdir())
    assert pages and pages == sorted(p.name for p in (tmp_path / "cli" / "viewers").iterdir())
    for page in pages:
        assert (tmp_path / "report" / "viewers" / page).read_bytes() == (tmp_path / "cli" / "viewers" / page).read_bytes()
    assert (tmp_path / "report" / "table1.md").read_text() == (tmp_path / "cli" / "table1.md").read_text()
    folder = synth_takes[0].parent
    with pytest.raises(motionsim.UsageError, match="refusing"):
        motionsim.evaluate(folder, **OPTIONS).write_report(folder)


def test_errors_are_the_cli_messages(synth_takes, tmp_path):
    manifest = tmp_path / "labels.csv"
    manifest.write_text("file,movement\n" + "".join(f"{p.name},M\n" for p in synth_takes[:3]))
    cases = [
        (dict(paths=synth_takes, labels=str(manifest)), ["--labels", str(manifest)], motionsim.InvalidInputError),
        (dict(paths=synth_takes, labels=str(manifest), label_column="content"),
         ["--labels", str(manifest), "--label-column", "content"], motionsim.InvalidInputError),
        (dict(paths=synth_takes, labels=str(manifest), group="(.*)"),
         ["--labels", str(manifest), "--group", "(.*)"], motionsim.UsageError),
        (dict(paths=synth_takes, max_takes=2), ["--max-takes", "2"], motionsim.UsageError),
        (dict(paths=synth_takes[:3]), [], motionsim.IncompatibleError),  # one movement
        (dict(paths=synth_takes, bootstrap=-1), ["--bootstrap", "-1"], motionsim.UsageError),
        (dict(paths=[synth_takes[0].parent / "missing.bvh"]), [], motionsim.InvalidInputError),
        (dict(paths=synth_takes, group="("), ["--group", "("], motionsim.UsageError),
    ]
    for options, flags, error in cases:
        paths = options.pop("paths")
        code, message = cli_error("evaluate", *paths, "--no-timing", *flags)
        with pytest.raises(error) as info:
            motionsim.evaluate(paths, timing=False, **options)
        assert same_error_line(info.value, message) and info.value.code == code, (info.value, message)
    with pytest.raises(motionsim.UsageError, match="unknown metric 'cosine'"):
        motionsim.evaluate(synth_takes, metrics="cosine")
    with pytest.raises(motionsim.UsageError, match="threads"):
        motionsim.evaluate(synth_takes, threads=-1)


def test_bcu_two_movements_equal_the_cli():
    takes = bcu_takes()[:6]
    flags = ["--metric", "kendall-displacement", "--metric", "angular", "--bootstrap", "20", "--no-timing"]
    code, out, err = run_cli("evaluate", *takes, "--json", *flags)
    assert code == 0, err
    python = motionsim.evaluate(takes, metrics=["kendall-displacement", "angular"], bootstrap=20, timing=False)
    cli = json.loads(out)
    cli.pop("timing")
    assert without_timing(python.to_json()) == cli
