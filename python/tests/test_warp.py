"""align against `motionsim align`, dtw against a textbook example and a plain
Python implementation of the recursion, lockstep_costs against eq. 1 in NumPy."""
import math

import numpy as np
import pytest

import motionsim
from conftest import cli_error, cli_json


def python_dtw(cost, band=None):
    """The recursion and tie rule of docs/dtw.md, written out in Python:
    T[0][0] = C[0][0], T[i][j] = C[i][j] + min(diagonal, up, left), cells
    outside the band infinite; backtrack with ties to the diagonal, then
    (i-1, j), then (i, j-1)."""
    m, n = cost.shape
    inf = math.inf
    if band is None or m == 1 or n == 1:  # a single frame: one path, no band
        inside = lambda i, j: True
    else:
        w = math.ceil(band * max(m, n))
        inside = lambda i, j: abs(j - i * (n - 1) / (m - 1)) <= w
    t = [[inf] * n for _ in range(m)]
    for i in range(m):
        for j in range(n):
            if not inside(i, j):
                continue
            if i == 0 and j == 0:
                t[i][j] = cost[0, 0]
                continue
            best = min(t[i - 1][j - 1] if i and j else inf, t[i - 1][j] if i else inf, t[i][j - 1] if j else inf)
            t[i][j] = cost[i, j] + best
    path = [(m - 1, n - 1)]
    i, j = m - 1, n - 1
    while (i, j) != (0, 0):
        candidates = []
        if i and j:
            candidates.append((t[i - 1][j - 1], 0, (i - 1, j - 1)))
        if i:
            candidates.append((t[i - 1][j], 1, (i - 1, j)))
        if j:
            candidates.append((t[i][j - 1], 2, (i, j - 1)))
        i, j = min(candidates)[2]
        path.append((i, j))
    return path[::-1], t[m - 1][n - 1]


def test_dtw_textbook_pair():
    # x = (1, 2, 3), y = (1, 1, 2, 3) with cost |x_i - y_j|: the first x matches
    # both 1s, then 2 and 3: total cost 0.
    x, y = np.array([1.0, 2, 3]), np.array([1.0, 1, 2, 3])
    r = motionsim.dtw(np.abs(x[:, None] - y[None, :]))
    assert r.total_cost == 0.0
    assert r.path.tolist() == [[0, 0], [0, 1], [1, 2], [2, 3]]
    assert r.input_frame_of_target.tolist() == [0, 0, 1, 2]
    assert r.stored_cells == 12 and r.band_half_width is None


@pytest.mark.parametrize("shape", [(1, 1), (1, 6), (5, 1), (7, 7), (13, 9), (20, 31)])
@pytest.mark.parametrize("band", [None, 0.1, 0.3])
@pytest.mark.parametrize("ties", [False, True], ids=["real", "integer"])
def test_dtw_equals_the_recursion(shape, band, ties):
    rng = np.random.default_rng(shape[0] * 100 + shape[1])
    # Integer costs make many equal sums, so the tie rule decides the path.
    cost = rng.integers(0, 3, shape).astype(float) if ties else rng.random(shape)
    r = motionsim.dtw(cost, band=band)
    path, total = python_dtw(cost, band)
    assert r.path.tolist() == [list(p) for p in path]
    assert r.total_cost == pytest.approx(total, rel=1e-14, abs=1e-14)


def test_dtw_input_conversions():
    cost = np.arange(12).reshape(3, 4) % 5
    expected = motionsim.dtw(cost.astype(float))
    assert motionsim.dtw(cost).path.tolist() == expected.path.tolist()  # integers
    assert motionsim.dtw(np.asfortranarray(cost.astype(np.float32))).total_cost == expected.total_cost
    assert motionsim.dtw(cost.astype(float).T.copy().T).path.tolist() == expected.path.tolist()


@pytest.mark.parametrize("cost, options, message", [
    (np.zeros(5), {}, "must be 2-D"),
    (np.zeros((0, 3)), {}, "empty"),
    (np.array([[0.0, np.nan], [1.0, 2.0]]), {}, "NaN or infinite"),
    (np.zeros((4, 4)), dict(band=-0.5), "positive fraction"),
    (np.zeros((300, 300)), dict(max_cells=1000), "band"),
])
def test_dtw_bad_input(cost, options, message):
    with pytest.raises(motionsim.UsageError) as info:
        motionsim.dtw(cost, **options)
    assert message in str(info.value)


def read_path_csv(path):
    lines = path.read_text().splitlines()
    assert lines[0] == "target_frame,input_frame"
    return [[int(v) for v in line.split(",")][::-1] for line in lines[1:]]


@pytest.mark.parametrize("options, flags", [
    ({}, []),
    (dict(band=0.1), ["--band", "0.1"]),
    (dict(cost="position"), ["--cost", "position"]),
    (dict(joints="all"), ["--joints", "all"]),
])
def test_align_equals_the_cli(synth_takes, tmp_path, options, flags):
    for a, b in [(synth_takes[0], synth_takes[1]), (synth_takes[3], synth_takes[0])]:
        out, path_csv = tmp_path / "cli.bvh", tmp_path / "cli.csv"
        report = cli_json("align", a, b, "-o", out, "--path", path_csv, "--json", *flags)
        source, target = motionsim.load(a), motionsim.load(b)
        aligned, path = motionsim.align(source, target, **options)
        assert path.tolist() == read_path_csv(path_csv)
        assert path.shape == (report["path_length"], 2) and path.dtype == np.int64
        assert aligned.frame_count == target.frame_count == report["frames"]
        assert aligned.fps == target.fps
        # Frame j is the first input frame matched to target frame j.
        first = {}
        for i, j in path.tolist():
            first.setdefault(j, i)
        rows = [first[j] for j in range(target.frame_count)]
        np.testing.assert_array_equal(aligned.rotations, source.rotations[rows])
        np.testing.assert_array_equal(aligned.translations, source.translations[rows])
        np.testing.assert_array_equal(aligned.euler, source.euler[rows])
        # The CLI's BVH holds the same clip (written to 1e-9).
        written = motionsim.load(out)
        np.testing.assert_allclose(written.euler, aligned.euler, atol=1e-9)
        np.testing.assert_allclose(written.translations, aligned.translations, atol=1e-9)
        # The before/after means the CLI reports come from lockstep_costs.
        joints = len(report["joints"])
        after = motionsim.lockstep_costs(aligned, target, joints=options.get("joints")).mean() / joints
        before = motionsim.lockstep_costs(motionsim.resample(source, target.frame_count), target,
                                          joints=options.get("joints")).mean() / joints
        assert after == pytest.approx(report["mean_angular_after"], rel=1e-12)
        assert before == pytest.approx(report["mean_angular_before"], rel=1e-12)


def test_align_errors_are_the_cli_messages(synth_takes, tmp_path):
    a, b = synth_takes[0], synth_takes[1]
    code, message = cli_error("align", a, b, "-o", tmp_path / "x.bvh", "--joints", "Tail")
    with pytest.raises(motionsim.IncompatibleError) as info:
        motionsim.align(motionsim.load(a), motionsim.load(b), joints="Tail")
    assert str(info.value) == message and info.value.code == code
    with pytest.raises(motionsim.UsageError, match="unknown cost 'cosine'"):
        motionsim.align(motionsim.load(a), motionsim.load(b), cost="cosine")
    with pytest.raises(motionsim.UsageError, match="positive fraction"):
        motionsim.align(motionsim.load(a), motionsim.load(b), band=0.0)


def eq1_numpy(qa, qb):
    """(2/pi) atan2(|v|, |w|) of conj(qa) qb, w x y z quaternions (eq. 1)."""
    w = np.sum(qa * qb, axis=-1)
    va, vb = qa[..., 1:], qb[..., 1:]
    v = qa[..., :1] * vb - qb[..., :1] * va - np.cross(va, vb)
    return 2.0 / math.pi * np.arctan2(np.linalg.norm(v, axis=-1), np.abs(w))


def test_lockstep_costs_are_equation_one(synth_takes):
    a = motionsim.load(synth_takes[0])
    b = motionsim.resample(motionsim.load(synth_takes[1]), a.frame_count)
    names = ["LeftArm", "RightForeArm", "LeftLeg"]
    costs = motionsim.lockstep_costs(a, b, joints=names)
    ia = [a.joint_names.index(n) for n in names]
    ib = [b.joint_names.index(n) for n in names]
    expected = eq1_numpy(a.rotations[:, ia], b.rotations[:, ib]).sum(axis=1)
    assert costs.shape == (a.frame_count,)
    # DTW evaluates eq. 1 as acos|q_a . q_b| (docs/dtw.md), which loses up to
    # about 1e-8 for nearly equal rotations, where acos is steep; the
    # reference uses the well-conditioned atan2 form.
    np.testing.assert_allclose(costs, expected, rtol=0, atol=1e-7)
    assert np.all(np.abs(motionsim.lockstep_costs(a, a)) < 1e-7)
    with pytest.raises(motionsim.IncompatibleError, match="equal length"):
        motionsim.lockstep_costs(a, motionsim.load(synth_takes[1]))


def test_resample(synth_takes):
    m = motionsim.load(synth_takes[0])
    same = motionsim.resample(m, m.frame_count)
    np.testing.assert_allclose(same.rotations, m.rotations, atol=1e-15)
    two = motionsim.resample(m, 2, utw="euler")
    np.testing.assert_allclose(two.euler[[0, 1]], m.euler[[0, -1]], atol=1e-12)
    assert two.duration == pytest.approx(m.duration, rel=1e-12)
    with pytest.raises(motionsim.UsageError):
        motionsim.resample(m, 0)
