"""python/install.py (what `make python` runs): into a virtual environment made
from the interpreter under test, then importable from another folder."""
import os
import pathlib
import subprocess
import sys

import pytest

import motionsim
from conftest import SOURCE_DIR

INSTALL = SOURCE_DIR / "python" / "install.py"


def run(command, **kwargs):
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)  # the build tree must not be what is imported
    env.update(kwargs.pop("env", {}))
    return subprocess.run(command, capture_output=True, text=True, env=env, timeout=300, **kwargs)


@pytest.fixture
def venv(tmp_path):
    # --system-site-packages: the environment sees Debian's NumPy, as the
    # README says to make it.
    result = run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", tmp_path / "venv"])
    assert result.returncode == 0, result.stderr
    return tmp_path / "venv"


def test_install_into_a_virtual_environment(venv, tmp_path):
    python = venv / "bin" / "python3"
    package = pathlib.Path(motionsim.__file__).parent
    env = {"VIRTUAL_ENV": str(venv), "PATH": f"{venv / 'bin'}{os.pathsep}{os.environ['PATH']}"}
    result = run([python, INSTALL, package], env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stderr + result.stdout
    site = run([python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))"]).stdout.strip()
    installed = pathlib.Path(site) / "motionsim"
    assert (installed / "__init__.py").is_file() and (installed / "_core.pyi").is_file()
    assert "(virtual environment)" in result.stdout
    # From another folder, the installed copy and a NumPy that is not the venv's own.
    check = run([python, "-c", "import motionsim, numpy; print(motionsim.__version__); print(motionsim.__file__); "
                               "print(numpy.__file__)"], cwd="/", env=env)
    assert check.returncode == 0, check.stderr
    version, where, numpy_file = check.stdout.split()
    assert version == motionsim.__version__
    assert pathlib.Path(where).parent == installed
    assert not numpy_file.startswith(str(venv))
    # Installing again replaces the copy; uninstalling removes it.
    assert run([python, INSTALL, package], env=env).returncode == 0
    assert run([python, INSTALL, "--uninstall"], env=env).returncode == 0
    assert not installed.exists()


def test_install_refuses_a_folder_without_the_package(venv, tmp_path):
    python = venv / "bin" / "python3"
    result = run([python, INSTALL, tmp_path], env={"VIRTUAL_ENV": str(venv)})
    assert result.returncode != 0 and "built package folder" in result.stderr
