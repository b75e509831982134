"""load and save_bvh: the files of tests/data, the paper's takes, bad files
with the command line's messages, and BVH round trips."""
import os
import pathlib

import numpy as np
import pytest

import motionsim
from conftest import TEST_DATA, bcu_takes, cli_error, cli_json

BROKEN = sorted(TEST_DATA.glob("broken_*.bvh"))


def test_load_accepts_path_objects_and_strings():
    a = motionsim.load(TEST_DATA / "mixed_orders.bvh")
    b = motionsim.load(str(TEST_DATA / "mixed_orders.bvh"))
    np.testing.assert_array_equal(a.rotations, b.rotations)
    with pytest.raises(TypeError):
        motionsim.load(42)


@pytest.mark.parametrize("name", ["two_bone_zxy.bvh", "mixed_orders.bvh"])
def test_load_agrees_with_cli_info(name):
    path = TEST_DATA / name
    info = cli_json("info", path, "--json")
    m = motionsim.load(path)
    assert m.frame_count == info["frames"]
    assert m.fps == info["fps"]
    assert m.joint_names == [j["name"] for j in info["joints"]]
    assert m.euler_orders == [j["euler_order"] for j in info["joints"]]
    names = m.joint_names
    assert [names[p] if p >= 0 else None for p in m.parents] == [j["parent"] for j in info["joints"]]


@pytest.mark.parametrize("path", BROKEN, ids=[p.name for p in BROKEN])
def test_broken_files_raise_the_cli_message(path):
    code, message = cli_error("info", path)
    with pytest.raises(motionsim.InvalidInputError) as info:
        motionsim.load(path)
    assert code == 2 == info.value.code
    assert str(info.value) == message
    assert info.value.path == str(path)
    assert info.value.line is not None and str(info.value).startswith(f"{path}:{info.value.line}: ")


@pytest.mark.parametrize("name, expected", [("missing.bvh", motionsim.InvalidInputError),
                                            ("motion.txt", motionsim.InvalidInputError)])
def test_missing_and_unknown_files(tmp_path, name, expected):
    path = tmp_path / name
    if name.endswith(".txt"):
        path.write_text("not a motion")
    code, message = cli_error("info", path)
    with pytest.raises(expected) as info:
        motionsim.load(path)
    assert str(info.value) == message and info.value.code == code
    assert str(path) in str(info.value)


def test_save_bvh_round_trip(tmp_path):
    m = motionsim.load(TEST_DATA / "mixed_orders.bvh")
    out = tmp_path / "copy.bvh"
    motionsim.save_bvh(m, out)
    r = motionsim.load(out)
    assert r.joint_names == m.joint_names and r.euler_orders == m.euler_orders
    np.testing.assert_allclose(r.euler, m.euler, atol=1e-9)
    np.testing.assert_allclose(r.translations, m.translations, atol=1e-9)
    # The same rotations; q and -q are one rotation (unwrapped channels past
    # 180 degrees give the other sign).
    np.testing.assert_allclose(np.abs(np.sum(r.rotations * m.rotations, axis=2)), 1.0, atol=1e-12)


def test_save_bvh_of_arrays_round_trip(tmp_path):
    m = motionsim.load(TEST_DATA / "two_bone_zxy.bvh")
    arrays = motionsim.Motion.from_arrays(m.joint_names, m.parents, m.offsets, m.rotations,
                                          m.translations[:, 0], m.fps, "YXZ")
    out = tmp_path / "arrays.bvh"
    motionsim.save_bvh(arrays, out)
    r = motionsim.load(out)
    assert r.euler_orders == ["YXZ"] * 3
    np.testing.assert_allclose(np.abs(np.sum(r.rotations * m.rotations, axis=2)), 1.0, atol=1e-12)


def test_save_bvh_never_overwrites_its_input(tmp_path):
    source = tmp_path / "take.bvh"
    source.write_bytes((TEST_DATA / "mixed_orders.bvh").read_bytes())
    m = motionsim.load(source)
    with pytest.raises(motionsim.UsageError) as info:
        motionsim.save_bvh(m, source)
    assert str(source) in str(info.value)
    assert source.read_bytes() == (TEST_DATA / "mixed_orders.bvh").read_bytes()


def test_save_bvh_unwritable(tmp_path):
    m = motionsim.load(TEST_DATA / "mixed_orders.bvh")
    target = tmp_path / "no" / "such" / "folder" / "out.bvh"
    with pytest.raises(motionsim.OutputError) as info:
        motionsim.save_bvh(m, target)
    assert isinstance(info.value, OSError) and info.value.code == 4
    assert str(target) in str(info.value)


def test_joint_map_from_dict_and_csv(tmp_path):
    m = motionsim.load(TEST_DATA / "mixed_orders.bvh", joint_map={"ROOT": "Hips", "lknee": "LeftLeg"})
    assert m.joint_map == {"root": "Hips", "lknee": "LeftLeg"}
    csv = tmp_path / "map.csv"
    csv.write_text("paper_joint,rig_joint\nroot,Hips\nlknee,LeftLeg\n")
    assert motionsim.load(TEST_DATA / "mixed_orders.bvh", joint_map=csv).joint_map == m.joint_map
    with pytest.raises(motionsim.UsageError, match="unknown paper joint 'elbow'"):
        motionsim.load(TEST_DATA / "mixed_orders.bvh", joint_map={"elbow": "Spine"})
    bad = tmp_path / "bad.csv"
    bad.write_text("root,Hips\nelbow,Spine\n")
    code, message = cli_error("compare", TEST_DATA / "mixed_orders.bvh", TEST_DATA / "mixed_orders.bvh",
                              "--joint-map", bad)
    with pytest.raises(motionsim.InvalidInputError) as info:
        motionsim.load(TEST_DATA / "mixed_orders.bvh", joint_map=bad)
    assert str(info.value) == message and info.value.line == 2


def test_bvh_has_no_takes():
    path = TEST_DATA / "mixed_orders.bvh"
    assert motionsim.list_takes(path) == []
    code, message = cli_error("info", path, "--take", "Take 001")
    with pytest.raises(motionsim.Error) as info:
        motionsim.load(path, take="Take 001")
    assert str(info.value) == message and info.value.code == code
    with pytest.raises(TypeError):
        motionsim.load(path, take=1)


def test_bcu_takes_by_name():
    path = bcu_takes()[0]
    takes = motionsim.list_takes(path)
    assert takes == cli_json("info", path, "--json")["takes"]
    first = motionsim.load(path)
    named = motionsim.load(path, take=takes[0]["name"])
    np.testing.assert_array_equal(named.rotations, first.rotations)
    assert named.frame_count == takes[0]["frames"]
    code, message = cli_error("info", path, "--take", "no such take")
    with pytest.raises(motionsim.InvalidInputError) as info:
        motionsim.load(path, take="no such take")
    assert str(info.value) == message and info.value.code == code


def test_bcu_take_loads_like_cli_info():
    path = bcu_takes()[0]
    info = cli_json("info", path, "--json")
    m = motionsim.load(path)
    assert m.frame_count == info["frames"] and m.fps == info["fps"]
    assert m.joint_names == [j["name"] for j in info["joints"]]
    q = m.rotations
    np.testing.assert_allclose(np.linalg.norm(q, axis=2), 1.0, atol=1e-12)


def _numbered_copy(path, out):
    """The BVH file with every joint renamed joint_00, joint_01, ... in hierarchy order."""
    lines, n = [], 0
    for line in pathlib.Path(path).read_text().splitlines():
        words = line.split()
        if len(words) == 2 and words[0] in ("ROOT", "JOINT"):
            line = line[: line.index(words[0])] + f"{words[0]} joint_{n:02d}"
            n += 1
        lines.append(line)
    out.write_text("\n".join(lines) + "\n")
    return out


def test_joint_resolution_is_the_cli_info_one(synth_takes, tmp_path):
    """load() resolves joints as the command line does: by name, and by topology on a numbered rig."""
    for path in (synth_takes[0], _numbered_copy(synth_takes[0], tmp_path / "numbered.bvh")):
        info = cli_json("info", path, "--json")
        resolution = motionsim.load(path).joint_resolution()
        assert resolution["problem"] is None
        assert resolution["warnings"] == info["resolution_warnings"]
        assert resolution["joints"] == info["resolution"]
    numbered = motionsim.load(tmp_path / "numbered.bvh").joint_resolution()
    assert {j["rule"] for j in numbered["joints"].values()} == {"topology"}
    mapped = motionsim.load(tmp_path / "numbered.bvh", joint_map={"lknee": "joint_03"})
    assert mapped.joint_resolution()["joints"]["lknee"] == {
        "joint": "joint_03", "rule": "joint map", "detail": "joint_03"}
