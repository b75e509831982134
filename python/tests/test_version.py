"""One version: motionsim.__version__ is what `motionsim --version` prints
and what an index written from Python records as its writer (created_by);
all three come from the header generated from CMake's project(VERSION)."""
import motionsim
from conftest import run_cli


def test_version_agrees_with_the_cli_and_the_index_header(tmp_path):
    code, out, err = run_cli("--version")
    assert code == 0, err
    assert out == f"motionsim {motionsim.__version__}\n"
    motionsim.synth(tmp_path / "clips", movements=1, takes=2, frames=30, seed=3)
    motionsim.build_index(tmp_path / "clips", tmp_path / "lib.msidx")
    assert motionsim.index_info(tmp_path / "lib.msidx")["created_by"] == f"motionsim {motionsim.__version__}"
