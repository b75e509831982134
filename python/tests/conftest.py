"""Shared fixtures of the Python tests.

CTest runs every file under the interpreter the package was built for, with
PYTHONPATH pointing at the build tree's package (python/CMakeLists.txt). The
checks below make sure neither is silently something else.
"""
import json
import os
import pathlib
import subprocess
import sys

import pytest

import motionsim

SOURCE_DIR = pathlib.Path(os.environ.get("MOTIONSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
TEST_DATA = SOURCE_DIR / "tests" / "data"
BCU_DIR = SOURCE_DIR.parent / "shared" / "data" / "bcu-mocap" / "fbx"
UNDER_CI = os.environ.get("CI") == "true"


def pytest_report_header(config):
    return [f"motionsim {motionsim.__version__} from {motionsim.__file__}", f"interpreter {sys.executable}"]


def pytest_sessionstart(session):
    expected_python = os.environ.get("MOTIONSIM_PYTHON")
    if expected_python:
        assert os.path.realpath(sys.executable) == os.path.realpath(expected_python), (
            f"tests run under {sys.executable}, the package was built for {expected_python}")
    package = os.environ.get("MOTIONSIM_PYTHON_PACKAGE")
    if package:
        assert pathlib.Path(motionsim.__file__).parent.resolve() == pathlib.Path(package).resolve(), (
            f"imported {motionsim.__file__}, not the build tree's package in {package}")


def cli_path():
    path = os.environ.get("MOTIONSIM_CLI")
    if not path:
        pytest.skip("MOTIONSIM_CLI is not set (run the tests through ctest)")
    return path


def run_cli(*args):
    """Runs the motionsim command line: (exit code, stdout, stderr)."""
    result = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, timeout=600)
    return result.returncode, result.stdout, result.stderr


def cli_json(*args):
    code, out, err = run_cli(*args)
    assert code == 0, err
    return json.loads(out)


def same_error_line(error, cli_message):
    """Whether the CLI's error line (without 'motionsim: error: ') is Python's
    str(error): the same, or with the flag of the error's field first (the
    CLI words a field as its flag, Python keeps the library's message)."""
    text = str(error)
    if cli_message == text:
        return True
    flag, _, rest = cli_message.partition(": ")
    return error.field is not None and (flag.startswith("-") or flag.isupper()) and rest == text


def cli_error(*args):
    """The exit code and the message of a failing command (without 'motionsim: error: ')."""
    code, _, err = run_cli(*args)
    assert code != 0
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("motionsim: error: "), err
    return code, lines[0][len("motionsim: error: "):]


def bcu_takes():
    """The paper's takes, sorted; skips outside CI when absent, fails under CI=true."""
    files = sorted(BCU_DIR.glob("*.fbx")) if BCU_DIR.is_dir() else []
    if not files:
        if UNDER_CI:
            pytest.fail("CI=true but ../shared/data/bcu-mocap/fbx is missing")
        pytest.skip("../shared/data/bcu-mocap/fbx not found next to the project: skipped")
    return files


@pytest.fixture(scope="session")
def synth_takes(tmp_path_factory):
    """Two synthetic movements of three takes (the paper's joints, different lengths)."""
    out = tmp_path_factory.mktemp("synth")
    summary = motionsim.synth(out, movements=2, takes=3, frames=90, seed=7)
    return [pathlib.Path(take["bvh"]) for take in summary["takes"]]
