"""The exception classes: one per kind of library error, each raised by a real
trigger, with the CLI's exit code and the attributes the C++ Error carries."""
import struct

import pytest

import motionsim
from conftest import TEST_DATA, run_cli

# (class, kind, CLI exit code, the builtin it also is)
CLASSES = [
    (motionsim.InvalidArgumentError, "invalid_argument", 1, ValueError),
    (motionsim.NotFoundError, "not_found", 2, FileNotFoundError),
    (motionsim.FormatError, "corrupt_input", 2, ValueError),
    (motionsim.UnsupportedError, "unsupported", 2, ValueError),
    (motionsim.ResourceLimitError, "resource_limit", 2, ValueError),
    (motionsim.IncompatibleError, "incompatible", 3, ValueError),
    (motionsim.OutputError, "output_not_writable", 4, OSError),
    (motionsim.InternalError, "internal", 2, RuntimeError),
]
IDS = [c.__name__ for c, *_ in CLASSES]
INPUT_ERRORS = (motionsim.NotFoundError, motionsim.FormatError, motionsim.UnsupportedError,
                motionsim.ResourceLimitError)


@pytest.mark.parametrize("cls, kind, code, builtin", CLASSES, ids=IDS)
def test_hierarchy(cls, kind, code, builtin):
    assert issubclass(cls, motionsim.Error) and issubclass(cls, builtin)
    assert issubclass(motionsim.Error, Exception)
    assert cls.__module__ == "motionsim" and cls.__doc__
    # The four input errors share the base of code written before the kinds.
    assert issubclass(cls, motionsim.InvalidInputError) == (cls in INPUT_ERRORS)


def test_old_names_still_catch():
    assert motionsim.UsageError is motionsim.InvalidArgumentError
    assert issubclass(motionsim.FormatError, motionsim.InvalidInputError)
    assert issubclass(motionsim.InvalidInputError, ValueError)
    # Not the builtins the kinds were chosen against (docs/python.md).
    assert not issubclass(motionsim.UnsupportedError, NotImplementedError)
    assert not issubclass(motionsim.ResourceLimitError, MemoryError)


def old_fbx(path):
    """A binary FBX header of version 6100, which the reader does not read."""
    header = b"Kaydara FBX Binary  \x00\x1a\x00" + struct.pack("<I", 6100)
    path.write_bytes(header + bytes(200))
    return path


def huge_joint_map(path):
    """A joint map CSV over the reader's 1 MiB limit (comment lines)."""
    path.write_text("# padding\n" * 120_000)
    return path


def trigger(cls, tmp_path):
    m = motionsim.load(TEST_DATA / "mixed_orders.bvh")
    if cls is motionsim.InvalidArgumentError:
        motionsim.compare(m, m, warp="sideways")
    elif cls is motionsim.NotFoundError:
        motionsim.load(tmp_path / "absent.bvh")
    elif cls is motionsim.FormatError:
        motionsim.load(TEST_DATA / "broken_truncated.bvh")
    elif cls is motionsim.UnsupportedError:
        motionsim.load(old_fbx(tmp_path / "old.fbx"))
    elif cls is motionsim.ResourceLimitError:
        motionsim.load(TEST_DATA / "two_bone_zxy.bvh", joint_map=huge_joint_map(tmp_path / "map.csv"))
    elif cls is motionsim.IncompatibleError:
        motionsim.compare(m, m)  # no paper joints on this rig
    elif cls is motionsim.OutputError:
        motionsim.save_bvh(m, tmp_path / "missing" / "out.bvh")


TRIGGERED = [c for c in CLASSES if c[0] is not motionsim.InternalError]


@pytest.mark.parametrize("cls, kind, code, builtin", TRIGGERED, ids=[c.__name__ for c, *_ in TRIGGERED])
def test_each_kind_raises_its_class(cls, kind, code, builtin, tmp_path):
    with pytest.raises(cls) as info:
        trigger(cls, tmp_path)
    e = info.value
    assert type(e) is cls and e.kind == kind and e.code == code
    assert isinstance(e, builtin)
    assert isinstance(e.reason, str) and e.reason and e.reason in str(e)
    assert "\n" not in str(e)
    if e.path is not None:
        assert str(e).startswith(e.path)
    if e.line is not None:
        assert str(e).startswith(f"{e.path}:{e.line}: ")


def test_internal_error_has_no_public_trigger():
    # Internal errors are broken contracts inside the library (e.g. an enum
    # value out of range): no argument reaches one, so only its class is
    # checked (test_hierarchy).
    assert issubclass(motionsim.InternalError, RuntimeError)


def test_not_found_carries_the_file_name(tmp_path):
    absent = tmp_path / "absent.bvh"
    with pytest.raises(FileNotFoundError) as info:
        motionsim.load(absent)
    assert info.value.filename == str(absent) and info.value.path == str(absent)
    assert "no such file" in info.value.reason


def test_unsupported_names_the_version(tmp_path):
    with pytest.raises(motionsim.UnsupportedError, match="unsupported FBX version 6100"):
        motionsim.load(old_fbx(tmp_path / "old.fbx"))
    with pytest.raises(motionsim.UnsupportedError, match="unsupported file type '.txt'"):
        path = tmp_path / "take.txt"
        path.write_text("HIERARCHY\n")
        motionsim.load(path)


def test_resource_limit_names_the_limit(tmp_path):
    with pytest.raises(motionsim.ResourceLimitError, match="larger than 1 MiB"):
        motionsim.load(TEST_DATA / "two_bone_zxy.bvh", joint_map=huge_joint_map(tmp_path / "map.csv"))


def test_bad_option_names_its_field():
    m = motionsim.load(TEST_DATA / "mixed_orders.bvh")
    with pytest.raises(ValueError) as info:
        motionsim.compare(m, m, warp="sideways")
    assert info.value.field == "warp" and "--" not in str(info.value)
    with pytest.raises(motionsim.IncompatibleError) as info:
        motionsim.compare(m, m)
    assert info.value.field == "joint_map"  # what would resolve it
    with pytest.raises(motionsim.FormatError) as info:
        motionsim.load(TEST_DATA / "broken_truncated.bvh")
    assert info.value.field is None


def test_file_and_line_are_attributes():
    with pytest.raises(motionsim.FormatError) as info:
        motionsim.load(TEST_DATA / "broken_channel_count.bvh")
    assert info.value.path == str(TEST_DATA / "broken_channel_count.bvh")
    assert isinstance(info.value.line, int) and info.value.line > 0


def test_catching_as_builtin_errors():
    with pytest.raises(ValueError):
        motionsim.load(TEST_DATA / "broken_missing_brace.bvh")
    with pytest.raises(OSError):
        motionsim.save_bvh(motionsim.load(TEST_DATA / "mixed_orders.bvh"), "/proc/motionsim/out.bvh")


@pytest.mark.parametrize("make, code", [
    (lambda tmp: tmp / "absent.bvh", 2),
    (lambda tmp: TEST_DATA / "broken_truncated.bvh", 2),
    (lambda tmp: old_fbx(tmp / "old.fbx"), 2),
], ids=["not_found", "corrupt", "unsupported"])
def test_code_is_the_cli_exit_status(make, code, tmp_path):
    path = make(tmp_path)
    with pytest.raises(motionsim.Error) as info:
        motionsim.load(path)
    assert info.value.code == code
    status, _, err = run_cli("info", path)
    assert status == code, err
    assert err.strip() == f"motionsim: error: {info.value}"
