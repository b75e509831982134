"""load_bytes, score_pairs and pairwise: against load, compare and align
(each pair scored as compare scores it), the matrix layout by hand, and the
refusals."""
import numpy as np
import pytest

import motionsim
from conftest import TEST_DATA


@pytest.fixture(scope="module")
def library(synth_takes):
    # Six takes of two movements, of different lengths: every pair needs a warp.
    return [motionsim.load(p) for p in synth_takes]


def test_load_bytes_is_load(synth_takes):
    for path in [synth_takes[0], TEST_DATA / "mixed_orders.bvh"]:
        a = motionsim.load(path)
        b = motionsim.load_bytes(path.read_bytes(), str(path))
        np.testing.assert_array_equal(a.rotations, b.rotations)
        np.testing.assert_array_equal(a.translations, b.translations)
        assert a.joint_names == b.joint_names and a.fps == b.fps
        assert b.source == str(path) and b.path is None


@pytest.mark.parametrize("path", sorted(TEST_DATA.glob("broken_*.bvh")), ids=lambda p: p.name)
def test_load_bytes_errors_are_loads(path):
    with pytest.raises(motionsim.InvalidInputError) as from_file:
        motionsim.load(path)
    with pytest.raises(motionsim.InvalidInputError) as from_bytes:
        motionsim.load_bytes(path.read_bytes(), str(path))
    assert str(from_bytes.value) == str(from_file.value)
    with pytest.raises(motionsim.InvalidInputError, match="s3://bucket/take.txt"):
        motionsim.load_bytes(b"HIERARCHY", "s3://bucket/take.txt")


def test_compare_band_is_align_with_the_band(library):
    # A band of 3% (3 frames) is narrower than some unconstrained paths stray:
    # every pair is align-with-the-band then scored, and some pair differs
    # from its unconstrained score.
    changed = 0
    for a, b in [(library[i], library[j]) for i in range(len(library)) for j in range(len(library)) if i != j]:
        banded = motionsim.compare(a, b, warp="dtw", band=0.03)
        aligned, _ = motionsim.align(a, b, band=0.03)
        assert banded["scores"] == motionsim.compare(aligned, b, warp="none")["scores"]
        changed += banded["scores"] != motionsim.compare(a, b, warp="dtw")["scores"]
    assert changed > 0
    with pytest.raises(motionsim.UsageError):
        motionsim.compare(library[0], library[4], warp="dtw", band=0.0)


def test_score_pairs_is_compare_for_every_metric(library):
    pairs = np.array([[0, 1], [1, 0], [2, 5], [5, 5], [3, 4]])
    scores = motionsim.score_pairs(library, pairs, band=0.3)
    assert scores.shape == (5, 19) and scores.dtype == np.float64
    for p, (a, b) in enumerate(pairs):
        expected = motionsim.compare(library[a], library[b], warp="dtw", band=0.3)["scores"]
        assert scores[p].tolist() == [expected[m] for m in motionsim.METRICS]
    # One clip aligned onto itself: correlations 1, distances 0.
    assert scores[3, :15].tolist() == [1.0] * 15 and scores[3, 15:].tolist() == [0.0] * 4
    one_thread = motionsim.score_pairs(library, pairs, metrics=["angular", "spearman-logmap"], warp="utw", threads=1)
    assert one_thread.tobytes() == motionsim.score_pairs(library, pairs, metrics=["spearman-logmap", "angular"],
                                                         warp="utw").tobytes()
    assert motionsim.score_pairs(library, np.zeros((0, 2), dtype=int)).shape == (0, 19)


def test_pairwise_matrix_layout(library):
    matrix = motionsim.pairwise(library, "angular", band=0.3)
    full = motionsim.pairwise(library, "angular", band=0.3, symmetric=False)
    n = len(library)
    assert matrix.shape == full.shape == (n, n)
    for i in range(n):
        for j in range(n):
            # Row i is the query: clip j brought onto clip i.
            expected = motionsim.compare(library[j], library[i], metrics="angular", warp="dtw", band=0.3)
            assert full[i, j] == expected["scores"]["angular"]
            assert matrix[i, j] == full[min(i, j), max(i, j)]
    assert np.diag(matrix).tolist() == [0.0] * n
    assert not np.array_equal(full, full.T)  # DTW alignment does not commute
    block = motionsim.pairwise(library[2:], "kendall-displacement", queries=library[:2])
    assert block.shape == (2, n - 2)
    assert block[1, 3] == motionsim.compare(library[5], library[1], metrics="kendall-displacement",
                                            warp="dtw")["scores"]["kendall-displacement"]


def test_refusals(library):
    with pytest.raises(motionsim.UsageError, match="out of range"):
        motionsim.score_pairs(library, [[0, 6]])
    with pytest.raises(motionsim.UsageError, match="shape"):
        motionsim.score_pairs(library, [0, 1, 2])
    with pytest.raises(motionsim.UsageError, match="unknown metric"):
        motionsim.pairwise(library, "cosine")
    with pytest.raises(TypeError):
        motionsim.score_pairs([library[0], "a.bvh"], [[0, 1]])
    two_bone = motionsim.load(TEST_DATA / "two_bone_zxy.bvh")
    with pytest.raises(motionsim.IncompatibleError, match="two_bone_zxy.bvh"):
        motionsim.score_pairs([library[0], two_bone], [[0, 0], [1, 0]])
    with pytest.raises(motionsim.IncompatibleError, match="two_bone_zxy.bvh"):
        motionsim._core._check_pairwise_clip(two_bone)
    motionsim._core._check_pairwise_clip(two_bone, joints="all")
