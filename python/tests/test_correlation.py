"""pearson, spearman and kendall against scipy.stats, with and without ties,
on 1-D series and row by row on 2-D arrays."""
import math

import numpy as np
import pytest
from scipy import stats

import motionsim

TOLERANCE = 1e-12


def scipy_value(method, x, y):
    if method == "pearson":
        return stats.pearsonr(x, y)[0]
    if method == "spearman":
        return stats.spearmanr(x, y)[0]
    return stats.kendalltau(x, y, variant="b")[0]


def series(rng, n, ties):
    """Random series; with ties, values from a few levels (many equal values)."""
    if ties:
        x, y = rng.integers(0, max(2, n // 8), n).astype(float), rng.integers(0, 5, n) * 0.25
        # Never constant (the coefficient would be undefined).
        x[:2] = [0.0, 1.0]
        y[:2] = [0.0, 0.25]
        return x, y
    x = rng.standard_normal(n)
    return x, 0.3 * x + rng.standard_normal(n)


METHODS = ["pearson", "spearman", "kendall"]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("ties", [False, True], ids=["distinct", "ties"])
@pytest.mark.parametrize("n", [2, 3, 10, 97, 1000, 5000])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_one_series_against_scipy(method, ties, n, seed):
    rng = np.random.default_rng(1000 * n + seed)
    x, y = series(rng, n, ties)
    if ties and n >= 10:
        assert len(np.unique(x)) < n and len(np.unique(y)) < n
    value = getattr(motionsim, method)(x, y)
    assert isinstance(value, float)
    assert abs(value - scipy_value(method, x, y)) <= TOLERANCE


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("ties", [False, True], ids=["distinct", "ties"])
def test_rows_against_scipy(method, ties):
    rng = np.random.default_rng(24 if ties else 25)
    pairs = [series(rng, 1000, ties) for _ in range(24)]
    x = np.array([p[0] for p in pairs])
    y = np.array([p[1] for p in pairs])
    values = getattr(motionsim, method)(x, y)
    assert values.shape == (24,) and values.dtype == np.float64
    expected = [scipy_value(method, x[r], y[r]) for r in range(24)]
    np.testing.assert_allclose(values, expected, rtol=0, atol=TOLERANCE)


@pytest.mark.parametrize("method", METHODS)
def test_hand_values(method):
    # Five numbers: Pearson = Spearman = 0.8 (the values are their ranks;
    # sum of deviation products 8 over sqrt(10 * 10)); Kendall: of 10 pairs
    # two are discordant, (8 - 2) / 10 = 0.6.
    expected = {"pearson": 0.8, "spearman": 0.8, "kendall": 0.6}[method]
    assert getattr(motionsim, method)([1, 2, 3, 4, 5], [2, 1, 4, 3, 5]) == pytest.approx(expected, abs=1e-15)
    # Negative scale flips the sign, offset and positive scale do not matter.
    x, y = np.array([1.0, 2, 3, 4, 5]), np.array([2.0, 1, 4, 3, 5])
    f = getattr(motionsim, method)
    assert f(3 * x + 7, y) == pytest.approx(expected, abs=1e-14)
    assert f(-x, y) == pytest.approx(-expected, abs=1e-14)


@pytest.mark.parametrize("method", METHODS)
def test_undefined_values_are_nan(method):
    f = getattr(motionsim, method)
    assert math.isnan(f([1.0, 1.0, 1.0], [1.0, 2.0, 3.0]))  # zero variance
    assert math.isnan(f([1.0, float("nan"), 3.0], [1.0, 2.0, 3.0]))
    assert math.isnan(f([1.0], [2.0]))
    rows = f([[1.0, 2.0, 3.0], [4.0, 4.0, 4.0]], [[1.0, 2.0, 4.0], [1.0, 2.0, 3.0]])
    assert rows[0] == pytest.approx(scipy_value(method, [1, 2, 3], [1, 2, 4]), abs=TOLERANCE)
    assert math.isnan(rows[1])


@pytest.mark.parametrize("method", METHODS)
def test_input_conversions(method):
    f = getattr(motionsim, method)
    x = np.arange(10)
    y = (x * 7) % 10
    expected = scipy_value(method, x, y)
    assert abs(f(x, y) - expected) <= TOLERANCE  # integers
    assert abs(f(list(x), tuple(y)) - expected) <= TOLERANCE  # sequences
    assert abs(f(x.astype(np.float32), y) - expected) <= TOLERANCE
    strided = np.zeros((2, 20))
    strided[0, ::2] = x
    strided[1, ::2] = y
    assert abs(f(strided[0, ::2], strided[1, ::2]) - expected) <= TOLERANCE  # non-contiguous


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("x, y, message", [
    ([1.0, 2.0, 3.0], [1.0, 2.0], "same shape, got (3,) and (2,)"),
    ([[1.0, 2.0]], [1.0, 2.0], "same shape"),
    (np.zeros((2, 2, 2)), np.zeros((2, 2, 2)), "1-D or 2-D"),
    (3.0, 4.0, "1-D or 2-D"),
    (["a", "b"], ["c", "d"], "must hold real numbers"),
    ([1 + 2j, 3j], [1.0, 2.0], "must hold real numbers"),
])
def test_bad_input(method, x, y, message):
    with pytest.raises(motionsim.UsageError) as info:
        getattr(motionsim, method)(x, y)
    assert message in str(info.value)
