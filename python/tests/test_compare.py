"""compare against `motionsim compare --json` on the same files: every metric,
every warp mode, exactly; from_arrays of a motion's own arrays scores the same."""
import numpy as np
import pytest

import motionsim
from conftest import TEST_DATA, bcu_takes, cli_error, cli_json, same_error_line

MIXED = TEST_DATA / "mixed_orders.bvh"
TWO_BONE = TEST_DATA / "two_bone_zxy.bvh"


def cli_compare(a, b, metrics=None, warp="utw", utw="slerp", joints=None, joint_map=None):
    args = ["compare", a, b, "--json", "--warp", warp, "--utw", utw]
    for metric in [metrics] if isinstance(metrics, str) else metrics or []:
        args += ["--metric", metric]
    if joints is not None:
        args += ["--joints", joints if isinstance(joints, str) else ",".join(joints)]
    if joint_map is not None:
        args += ["--joint-map", joint_map]
    return cli_json(*args)


def both(a, b, **options):
    """(Python's result, the CLI's) on files a and b."""
    cli_options = {k: v for k, v in options.items() if k != "joint_map"}
    python = motionsim.compare(motionsim.load(a, joint_map=options.get("joint_map")),
                               motionsim.load(b, joint_map=options.get("joint_map")), **cli_options)
    return python, cli_compare(str(a), str(b), **options)


@pytest.fixture(scope="module")
def stretched_mixed(tmp_path_factory):
    """mixed_orders.bvh resampled to 7 frames: a second clip of the same rig."""
    out = tmp_path_factory.mktemp("stretched") / "mixed_7.bvh"
    motionsim.save_bvh(motionsim.resample(motionsim.load(MIXED), 7), out)
    return out


@pytest.mark.parametrize("warp", ["utw", "none", "dtw"])
@pytest.mark.parametrize("path", [MIXED, TWO_BONE], ids=["mixed_orders", "two_bone_zxy"])
def test_test_data_self_comparison(path, warp):
    python, cli = both(path, path, warp=warp, joints="all")
    assert python == cli
    assert len(python["scores"]) == 19


@pytest.mark.parametrize("warp, utw", [("utw", "slerp"), ("utw", "euler"), ("dtw", "slerp")])
def test_test_data_unequal_lengths(stretched_mixed, warp, utw):
    for a, b in [(MIXED, stretched_mixed), (stretched_mixed, MIXED)]:
        python, cli = both(a, b, warp=warp, utw=utw, joints="all")
        assert python == cli


SYNTH_PAIRS = [(0, 1), (1, 2), (0, 3), (4, 2)]


@pytest.mark.parametrize("warp, utw", [("utw", "slerp"), ("utw", "euler"), ("dtw", "slerp")])
@pytest.mark.parametrize("pair", SYNTH_PAIRS, ids=[f"{i}-{j}" for i, j in SYNTH_PAIRS])
def test_synthetic_takes_every_metric(synth_takes, pair, warp, utw):
    a, b = synth_takes[pair[0]], synth_takes[pair[1]]
    python, cli = both(a, b, warp=warp, utw=utw)
    assert python == cli
    assert set(python["scores"]) == set(motionsim.METRICS)
    assert python["joints"] == ["lshoulder", "lelbow", "lhip", "lknee", "rshoulder", "relbow", "rhip", "rknee"]


def test_synthetic_takes_metric_and_joint_subsets(synth_takes):
    python, cli = both(synth_takes[0], synth_takes[4], metrics=["pointcloud", "kendall-quaternion", "angular"],
                       joints=["relbow", "LeftUpLeg"])
    assert python == cli
    assert list(python["scores"]) == ["kendall-quaternion", "angular", "pointcloud"]  # Table 1 order
    python, cli = both(synth_takes[0], synth_takes[4], metrics="velocity", joints="all")
    assert python == cli


def test_no_warp_of_equal_lengths(synth_takes):
    a = motionsim.load(synth_takes[1])
    python = motionsim.compare(a, a, warp="none")
    assert python == cli_compare(str(synth_takes[1]), str(synth_takes[1]), warp="none")
    assert python["scores"]["angular"] == 0.0


def test_joint_map_as_the_cli(synth_takes, tmp_path):
    csv = tmp_path / "map.csv"
    csv.write_text("rknee,RightUpLeg\n")  # a deliberately odd map: the right hip twice
    python, cli = both(synth_takes[0], synth_takes[1], joint_map=str(csv), metrics=["angular"])
    assert python == cli


@pytest.mark.parametrize("warp", ["utw", "dtw"])
def test_bcu_takes_every_metric(warp):
    takes = bcu_takes()
    for a, b in [(takes[0], takes[1]), (takes[2], takes[3])]:
        python, cli = both(a, b, warp=warp)
        assert python == cli


def own_arrays(m, **changes):
    arrays = dict(joint_names=m.joint_names, parents=m.parents, offsets=m.offsets, rotations=m.rotations,
                  root_positions=None, fps=m.fps, euler_orders=m.euler_orders, translations=m.translations,
                  euler=m.euler, name=m.source)
    arrays.update(changes)
    return motionsim.Motion.from_arrays(**arrays)


@pytest.mark.parametrize("warp, utw", [("utw", "slerp"), ("utw", "euler"), ("dtw", "slerp")])
def test_from_arrays_of_own_arrays_scores_exactly_the_same(synth_takes, warp, utw):
    for i, j in SYNTH_PAIRS:
        a, b = motionsim.load(synth_takes[i]), motionsim.load(synth_takes[j])
        expected = motionsim.compare(a, b, warp=warp, utw=utw)
        assert motionsim.compare(own_arrays(a), own_arrays(b), warp=warp, utw=utw) == expected
        # The synthetic takes animate only the root's position: root_positions suffices.
        rebuilt = [own_arrays(m, translations=None, root_positions=m.translations[:, 0]) for m in (a, b)]
        assert motionsim.compare(*rebuilt, warp=warp, utw=utw) == expected


def test_from_arrays_of_a_test_file_scores_exactly_the_same(stretched_mixed):
    # mixed_orders.bvh animates a non-root translation (Head) and mixes orders.
    a, b = motionsim.load(MIXED), motionsim.load(stretched_mixed)
    for warp in ["utw", "dtw"]:
        expected = motionsim.compare(a, b, warp=warp, joints="all")
        assert motionsim.compare(own_arrays(a), own_arrays(b), warp=warp, joints="all") == expected


def test_errors_are_the_cli_messages(synth_takes):
    cases = [
        (dict(paths=(TWO_BONE, MIXED)), [], motionsim.IncompatibleError),  # no paper joints
        (dict(paths=(TWO_BONE, MIXED), joints="all"), ["--joints", "all"], motionsim.IncompatibleError),
        (dict(paths=(synth_takes[0], synth_takes[1]), warp="none"), ["--warp", "none"], motionsim.IncompatibleError),
        (dict(paths=(MIXED, MIXED), metrics=["cosine"]), ["--metric", "cosine"], motionsim.UsageError),
        (dict(paths=(MIXED, MIXED), joints="Tail"), ["--joints", "Tail"], motionsim.IncompatibleError),
    ]
    for options, flags, error in cases:
        a, b = options.pop("paths")
        code, message = cli_error("compare", a, b, *flags)
        with pytest.raises(error) as info:
            motionsim.compare(motionsim.load(a), motionsim.load(b), **options)
        assert same_error_line(info.value, message), (str(info.value), message)
        assert info.value.code == code


@pytest.mark.parametrize("options, message", [
    (dict(warp="fast"), "unknown warp 'fast' (expected utw, none or dtw)"),
    (dict(utw="linear"), "unknown utw mode 'linear'"),
    (dict(joints=[]), "empty joint selection"),
    (dict(joints=["a,b"]), "cannot hold a comma"),
])
def test_bad_options(options, message):
    m = motionsim.load(MIXED)
    with pytest.raises(motionsim.UsageError, match=message.replace("(", r"\(").replace(")", r"\)")):
        motionsim.compare(m, m, **options)


def test_bad_argument_types():
    m = motionsim.load(MIXED)
    with pytest.raises(TypeError):
        motionsim.compare(m, "not a motion")
    with pytest.raises(TypeError):
        motionsim.compare(m, m, metrics=[1, 2])
