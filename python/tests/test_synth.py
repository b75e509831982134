"""synth writes exactly the files of `motionsim synth`."""
import json

import pytest

import motionsim
from conftest import cli_error, run_cli, same_error_line


def test_synth_files_equal_the_cli(tmp_path):
    summary = motionsim.synth(tmp_path / "py", movements=3, takes=2, frames=40, fps=60.0, seed=11)
    code, _, err = run_cli("synth", "--out", tmp_path / "cli", "--movements", 3, "--takes", 2, "--frames", 40,
                           "--fps", 60, "--seed", 11)
    assert code == 0, err
    python_files = sorted(p.name for p in (tmp_path / "py").iterdir())
    assert python_files == sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert len(python_files) == 3 * 2 * 2 + 1  # a BVH and a warp file per take, and the manifest
    for name in python_files:
        if name == "manifest.json":
            continue  # names its own folder
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    manifest = json.loads((tmp_path / "py" / "manifest.json").read_text())
    assert summary["manifest"] == str(tmp_path / "py" / "manifest.json")
    assert len(summary["takes"]) == 6
    for take in summary["takes"]:
        m = motionsim.load(take["bvh"])
        assert m.frame_count == take["frames"] and m.fps == 60.0
    assert manifest  # a JSON document


@pytest.mark.parametrize("options, flags", [
    (dict(movements=0), ["--movements", "0"]),
    (dict(takes=10001), ["--takes", "10001"]),
    (dict(frames=5), ["--frames", "5"]),
    (dict(fps=-1.0), ["--fps", "-1"]),
])
def test_bad_options_are_the_cli_messages(tmp_path, options, flags):
    code, message = cli_error("synth", "--out", tmp_path / "x", *flags)
    with pytest.raises(motionsim.UsageError) as info:
        motionsim.synth(tmp_path / "x", **options)
    assert same_error_line(info.value, message) and info.value.code == code == 1
    assert info.value.field == flags[0][2:]  # the CLI words the field as its flag
    assert not (tmp_path / "x").exists()


def test_unwritable_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(motionsim.OutputError) as info:
        motionsim.synth(blocker / "sub", movements=1, takes=1, frames=10)
    assert str(blocker / "sub") in str(info.value)
