"""The exception classes: hierarchy, codes and attributes, one per exit code."""
import pytest

import motionsim
from conftest import TEST_DATA

CLASSES = [
    (motionsim.UsageError, 1, ValueError),
    (motionsim.InvalidInputError, 2, ValueError),
    (motionsim.IncompatibleError, 3, ValueError),
    (motionsim.OutputError, 4, OSError),
]


@pytest.mark.parametrize("cls, code, builtin", CLASSES, ids=[c.__name__ for c, _, _ in CLASSES])
def test_hierarchy(cls, code, builtin):
    assert issubclass(cls, motionsim.Error) and issubclass(cls, builtin)
    assert issubclass(motionsim.Error, Exception)
    assert cls.__module__ == "motionsim" and cls.__doc__


def trigger(cls, tmp_path):
    m = motionsim.load(TEST_DATA / "mixed_orders.bvh")
    if cls is motionsim.UsageError:
        motionsim.compare(m, m, warp="sideways")
    elif cls is motionsim.InvalidInputError:
        motionsim.load(TEST_DATA / "broken_truncated.bvh")
    elif cls is motionsim.IncompatibleError:
        motionsim.compare(m, m)  # no paper joints on this rig
    else:
        motionsim.save_bvh(m, tmp_path / "missing" / "out.bvh")


@pytest.mark.parametrize("cls, code, builtin", CLASSES, ids=[c.__name__ for c, _, _ in CLASSES])
def test_each_code_raises_its_class(cls, code, builtin, tmp_path):
    with pytest.raises(cls) as info:
        trigger(cls, tmp_path)
    e = info.value
    assert type(e) is cls and e.code == code
    assert isinstance(e.reason, str) and e.reason and e.reason in str(e)
    assert "\n" not in str(e)
    if e.path is not None:
        assert str(e).startswith(e.path)
    if e.line is not None:
        assert str(e).startswith(f"{e.path}:{e.line}: ")


def test_file_and_line_are_attributes():
    with pytest.raises(motionsim.Error) as info:
        motionsim.load(TEST_DATA / "broken_channel_count.bvh")
    assert info.value.path == str(TEST_DATA / "broken_channel_count.bvh")
    assert isinstance(info.value.line, int) and info.value.line > 0


def test_catching_as_builtin_errors():
    with pytest.raises(ValueError):
        motionsim.load(TEST_DATA / "broken_missing_brace.bvh")
    with pytest.raises(OSError):
        motionsim.save_bvh(motionsim.load(TEST_DATA / "mixed_orders.bvh"), "/proc/motionsim/out.bvh")
