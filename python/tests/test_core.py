"""Motion: its arrays against hand-computed values, views and their lifetime,
forward kinematics, and Motion.from_arrays."""
import gc
import math

import numpy as np
import pytest

import motionsim
from conftest import TEST_DATA

TWO_BONE = TEST_DATA / "two_bone_zxy.bvh"
MIXED = TEST_DATA / "mixed_orders.bvh"
S = math.sqrt(0.5)


def test_two_bone_arrays_by_hand():
    # two_bone_zxy.bvh: Root (6 channels) -> Elbow (OFFSET 1 0 0) -> Hand
    # (OFFSET 1 0 0), ZXY rotation channels, 2 frames at 0.04 s; frame 1
    # turns the Root and the Elbow 90 degrees about Z.
    m = motionsim.load(TWO_BONE)
    assert m.joint_names == ["Root", "Elbow", "Hand"]
    assert m.parents.tolist() == [-1, 0, 1]
    assert m.frame_count == 2 and m.joint_count == 3
    assert m.fps == pytest.approx(25.0, rel=1e-12)
    assert m.duration == pytest.approx(0.04, rel=1e-12)
    assert m.euler_orders == ["ZXY", "ZXY", "ZXY"]
    assert m.offsets.tolist() == [[0, 0, 0], [1, 0, 0], [1, 0, 0]]
    assert m.path == str(TWO_BONE) and m.source == str(TWO_BONE)
    # A quarter turn about Z is (w, x, y, z) = (cos 45, 0, 0, sin 45).
    expected = np.array([[[1, 0, 0, 0]] * 3, [[S, 0, 0, S], [S, 0, 0, S], [1, 0, 0, 0]]])
    np.testing.assert_allclose(m.rotations, expected, atol=1e-15)
    assert m.rotations.shape == (2, 3, 4) and m.rotations.dtype == np.float64
    np.testing.assert_array_equal(m.euler[1], [[0, 0, 90], [0, 0, 90], [0, 0, 0]])
    np.testing.assert_array_equal(m.translations[:, 1:], [[[1, 0, 0]] * 2] * 2)


def test_global_and_root_relative_positions_by_hand():
    m = motionsim.load(TWO_BONE)
    g = m.global_positions()
    # Frame 0: a straight arm along x. Frame 1: the Root's quarter turn
    # points the Elbow along y; the Elbow's own quarter turn adds another,
    # so the Hand is one unit along -x from the Elbow.
    np.testing.assert_allclose(g[0], [[0, 0, 0], [1, 0, 0], [2, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(g[1], [[0, 0, 0], [0, 1, 0], [-1, 1, 0]], atol=1e-15)
    r = m.root_relative_positions()
    # Relative to the Root's frame the arm at frame 1 is bent at the Elbow.
    np.testing.assert_allclose(r[0], [[0, 0, 0], [1, 0, 0], [2, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(r[1], [[0, 0, 0], [1, 0, 0], [1, 1, 0]], atol=1e-15)


def test_mixed_orders_channels_as_written():
    # mixed_orders.bvh frame 0: Hips position (1, 2, 3), ZYX angles 10 20 30.
    m = motionsim.load(MIXED)
    # LeftLeg has only Z and X channels: the missing Y comes last, ZXY.
    assert m.euler_orders == ["ZYX", "XYZ", "YZX", "ZXY"]
    np.testing.assert_array_equal(m.translations[0, 0], [1, 2, 3])
    np.testing.assert_array_equal(m.euler[0, 0], [30, 20, 10])  # x, y, z order of components
    # Head has position channels: its translation is animated.
    np.testing.assert_array_equal(m.translations[:, 2], [[0, 5, 0], [0.1, 5, 0], [0.2, 5.5, 0]])


@pytest.mark.parametrize("name", ["translations", "euler", "offsets", "rotations", "parents"])
def test_arrays_are_read_only(name):
    m = motionsim.load(MIXED)
    array = getattr(m, name)
    assert not array.flags.writeable
    with pytest.raises(ValueError):
        array[0] = 0


def test_views_share_the_motion_buffers_and_copies_do_not():
    m = motionsim.load(MIXED)
    assert np.shares_memory(m.translations, m.translations)
    assert np.shares_memory(m.euler, m.euler)
    assert np.shares_memory(m.offsets, m.offsets)
    assert not np.shares_memory(m.rotations, m.rotations)


def test_arrays_survive_the_motion():
    m = motionsim.load(MIXED)
    expected = {name: np.array(getattr(m, name)) for name in ("translations", "euler", "offsets", "rotations")}
    views = {name: getattr(m, name) for name in expected}
    del m
    gc.collect()
    # Reuse the freed memory if it were freed: load and drop more motions.
    for _ in range(50):
        motionsim.load(MIXED).global_positions()
    gc.collect()
    for name, view in views.items():
        np.testing.assert_array_equal(view, expected[name], err_msg=name)
    # The values are still the file's: Hips position at frame 2.
    np.testing.assert_array_equal(views["translations"][2, 0], [2, 2, 3.5])


def own_arrays(m, **overrides):
    arrays = dict(joint_names=m.joint_names, parents=m.parents, offsets=m.offsets, rotations=m.rotations,
                  root_positions=None, fps=m.fps, euler_orders=m.euler_orders, translations=m.translations,
                  euler=m.euler, name="arrays")
    arrays.update(overrides)
    return arrays


def test_from_arrays_rebuilds_a_loaded_motion_exactly():
    m = motionsim.load(MIXED)
    r = motionsim.Motion.from_arrays(**own_arrays(m))
    for name in ("translations", "euler", "offsets", "rotations", "parents"):
        np.testing.assert_array_equal(getattr(r, name), getattr(m, name), err_msg=name)
    assert r.joint_names == m.joint_names and r.euler_orders == m.euler_orders and r.fps == m.fps
    assert r.path is None and r.source == "arrays"


def test_from_arrays_with_root_positions_and_derived_euler():
    # SMPL-like input: rotations and the root's path only.
    m = motionsim.load(TWO_BONE)
    r = motionsim.Motion.from_arrays(m.joint_names, m.parents, m.offsets, m.rotations, m.translations[:, 0], 25.0)
    np.testing.assert_array_equal(r.translations, m.translations)  # the other joints keep their offsets
    assert r.euler_orders == ["ZXY"] * 3
    # Euler channels derived from the rotations: the quarter turn about Z.
    np.testing.assert_allclose(r.euler[1, 0], [0, 0, 90], atol=1e-12)
    # float32 and int input are converted.
    r32 = motionsim.Motion.from_arrays(m.joint_names, [-1, 0, 1], m.offsets.astype(np.float32),
                                       m.rotations, np.zeros((2, 3), dtype=np.int64), 25, "XYZ")
    assert r32.euler_orders == ["XYZ"] * 3


def broken(m, **changes):
    return own_arrays(m, **changes)


def scaled_rotation(m):
    q = np.array(m.rotations)
    q[2, 3] *= 1.01
    return q


def nan_at(array, index, value=np.nan):
    a = np.array(array, dtype=float)
    a[index] = value
    return a


# mixed_orders.bvh: Hips(0) -> Spine(1) -> Head(2); LeftLeg(3) under Hips; 3 frames.
BAD = [
    ("rotations shape", lambda m: broken(m, rotations=m.rotations[:, :, :3]),
     "rotations must have shape (frames, joints, 4)"),
    ("rotations ndim", lambda m: broken(m, rotations=m.rotations[0]), "got (4, 4)"),
    ("joint count", lambda m: broken(m, offsets=m.offsets[:3]), "offsets must have shape (joints, 3)"),
    ("parents length", lambda m: broken(m, parents=[-1, 0, 1]), "parents must have shape (joints,)"),
    ("parents dtype", lambda m: broken(m, parents=[-1.0, 0.0, 1.0, 0.0]), "parents must hold integers"),
    ("rotations dtype", lambda m: broken(m, rotations=m.rotations.astype(complex)),
     "rotations must hold real numbers, got dtype complex128"),
    ("strings", lambda m: broken(m, offsets=[["a", "b", "c"]] * 4), "offsets must hold real numbers"),
    ("one name", lambda m: broken(m, joint_names="Hips"), "joint_names must be a sequence of names"),
    ("frames differ", lambda m: broken(m, translations=m.translations[:2]), "translations must have shape"),
    ("both translations", lambda m: broken(m, root_positions=m.translations[:, 0]), "either root_positions"),
    ("neither translation", lambda m: broken(m, translations=None), "either root_positions"),
    ("nan rotation", lambda m: broken(m, rotations=nan_at(m.rotations, (1, 2, 0))),
     "rotations at frame 1, joint 2 'Head' is not finite"),
    ("nan translation", lambda m: broken(m, translations=nan_at(m.translations, (2, 1, 2))),
     "translations at frame 2, joint 1 'Spine' is not finite"),
    ("inf offset", lambda m: broken(m, offsets=nan_at(m.offsets, (3, 0), np.inf)), "offset"),
    ("nan euler", lambda m: broken(m, euler=nan_at(m.euler, (0, 3, 1))), "euler at frame 0, joint 3 'LeftLeg'"),
    ("non-unit", lambda m: broken(m, rotations=scaled_rotation(m)),
     "rotations at frame 2, joint 3 'LeftLeg' has length 1.01"),
    ("cycle", lambda m: broken(m, parents=[-1, 2, 1, 0]), "parents form a cycle"),
    ("self parent", lambda m: broken(m, parents=[-1, 0, 1, 3]), "cycle: 3 'LeftLeg' -> 3 'LeftLeg'"),
    ("parent range", lambda m: broken(m, parents=[-1, 0, 9, 0]), "parent of joint 2 'Head' is 9"),
    ("two roots", lambda m: broken(m, parents=[-1, 0, 1, -1]), "both have no parent"),
    ("child first", lambda m: broken(m, parents=[-1, 3, 1, 0]), "listed before its parent"),
    ("duplicate", lambda m: broken(m, joint_names=["Hips", "Spine", "Spine", "LeftLeg"]), "Spine"),
    ("fps", lambda m: broken(m, fps=0.0), "fps must be positive"),
    ("fps nan", lambda m: broken(m, fps=float("nan")), "fps must be positive"),
    ("order", lambda m: broken(m, euler_orders="ZZZ"), "unknown rotation order 'ZZZ'"),
    ("euler disagrees", lambda m: broken(m, euler=np.asarray(m.euler) + 1.0), "gives a rotation"),
]


@pytest.mark.parametrize("case, make, message", BAD, ids=[case for case, _, _ in BAD])
def test_from_arrays_refuses(case, make, message):
    m = motionsim.load(MIXED)
    with pytest.raises(motionsim.InvalidInputError) as info:
        motionsim.Motion.from_arrays(**make(m))
    assert isinstance(info.value, ValueError)
    assert str(info.value).startswith("arrays: "), str(info.value)
    assert message in str(info.value)
    assert info.value.path == "arrays" and info.value.code == 2
