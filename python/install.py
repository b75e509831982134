#!/usr/bin/env python3
"""Install the built motionsim package for the interpreter running this script.

    PYTHON python/install.py BUILD/python/motionsim     (what `make python` runs)
    PYTHON python/install.py --uninstall

Where it goes (never through pip, so Debian's externally-managed-environment
guard, which protects /usr/lib/python3/dist-packages from pip, is not involved):
- an active virtual environment: its site-packages;
- otherwise the interpreter's own folder for locally installed packages,
  sysconfig's platlib (for Debian's /usr/bin/python3: /usr/local/lib/python3.X/dist-packages),
  or, when that is not writable (not root), the user's site-packages
  (~/.local/lib/python3.X/site-packages), which Debian's Python also reads.

Then the `python3` first on PATH, when it is another interpreter of the same
Python version and ABI (pyenv's, here) that cannot see those folders, gets one
file in its site-packages, motionsim-debian.pth, listing them (appended after
its own folders): it then imports this motionsim and Debian's NumPy, as the
package was built and tested. Nothing is written for an interpreter that has
a NumPy of its own (its NumPy would come first) or another version; the
script says so. --uninstall removes the package and that file.
"""
import argparse
import os
import pathlib
import shutil
import site
import subprocess
import sys
import sysconfig
import tempfile

PACKAGE = "motionsim"
PTH_NAME = "motionsim-debian.pth"
PROBE = ("import sys, sysconfig, site\n"
         "print(sys.executable)\n"
         "print('%d.%d' % sys.version_info[:2])\n"
         "print(sysconfig.get_config_var('EXT_SUFFIX'))\n"
         "print(sysconfig.get_path('purelib'))\n"
         "print(site.getusersitepackages() if site.ENABLE_USER_SITE else '')\n")


def in_virtualenv():
    return sys.prefix != sys.base_prefix


def writable(folder):
    folder = pathlib.Path(folder)
    while not folder.exists():
        folder = folder.parent
    return os.access(folder, os.W_OK)


def destination():
    platlib = pathlib.Path(sysconfig.get_path("platlib"))
    if in_virtualenv() or writable(platlib):
        return platlib
    return pathlib.Path(site.getusersitepackages())


def clean_env():
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    env.pop("PYTHONHOME", None)
    return env


def run_python(python, code):
    """Runs `code` under `python` from / (so no build or source folder is on the path)."""
    result = subprocess.run([python, "-c", code], cwd="/", env=clean_env(), capture_output=True, text=True)
    return result.returncode, result.stdout.strip().splitlines(), result.stderr.strip()


def copy_package(source, target_dir):
    """Replaces target_dir/motionsim by the files of `source`, through a
    temporary folder beside it, so a failed copy leaves the old one."""
    target_dir.mkdir(parents=True, exist_ok=True)
    staging = pathlib.Path(tempfile.mkdtemp(prefix=".motionsim-", dir=target_dir))
    try:
        for item in sorted(source.iterdir()):
            if item.name == "__pycache__":
                continue
            if item.is_dir():  # subpackages (motionsim.distributed)
                shutil.copytree(item, staging / item.name, ignore=shutil.ignore_patterns("__pycache__"))
            else:
                shutil.copy2(item, staging / item.name)
        final = target_dir / PACKAGE
        old = None
        if final.exists():
            old = target_dir / (staging.name + "-old")
            final.rename(old)
        staging.rename(final)
        if old is not None:
            shutil.rmtree(old)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return target_dir / PACKAGE


def package_folders(dest):
    """The folders this interpreter finds packages in that another one needs:
    the install destination and Debian's dist-packages (NumPy)."""
    folders = [str(dest)]
    for folder in site.getsitepackages():
        if pathlib.Path(folder).is_dir() and folder not in folders:
            folders.append(folder)
    return folders


def link_path_python3(dest):
    """Makes the python3 on PATH see this install, when it is another
    interpreter of the same version (see the module docstring)."""
    python3 = shutil.which("python3")
    if python3 is None or in_virtualenv():
        return
    code, lines, err = run_python(python3, PROBE)
    if code != 0 or len(lines) < 5:
        print(f"note: could not ask {python3} about itself: {err}")
        return
    executable, version, suffix, purelib, user_site = lines[:5]
    if os.path.realpath(executable) == os.path.realpath(sys.executable):
        return
    mine = "%d.%d" % sys.version_info[:2]
    if version != mine or suffix != sysconfig.get_config_var("EXT_SUFFIX"):
        print(f"note: python3 on PATH is {executable} (Python {version}); motionsim is built for {sys.executable} "
              f"(Python {mine}): run it with {sys.executable}, or `make python PYTHON={executable}` "
              f"with NumPy installed for that interpreter")
        return
    code, _, _ = run_python(python3, "import numpy")
    if code == 0:
        code, lines, _ = run_python(python3, "import numpy; print(numpy.__file__)")
        numpy_file = lines[0] if lines else "?"
        if not any(numpy_file.startswith(folder) for folder in package_folders(dest)[1:]):
            print(f"note: {executable} has its own NumPy ({numpy_file}); not linking Debian's packages into it. "
                  f"Use {sys.executable}, or `make python PYTHON={executable}`")
            return
    target = pathlib.Path(purelib) if writable(purelib) else pathlib.Path(user_site) if user_site else None
    if target is None:
        print(f"note: cannot write into {purelib}; run motionsim with {sys.executable}")
        return
    target.mkdir(parents=True, exist_ok=True)
    pth = target / PTH_NAME
    pth.write_text("# Written by motionsim's `make python` (python/install.py): the package folders of\n"
                   f"# {sys.executable}, for {executable}. Remove this file to undo.\n" +
                   "".join(folder + "\n" for folder in package_folders(dest)))
    print(f"linked {executable} (python3 on PATH) to them: {pth}")
    check(python3, dest)


def check(python, dest):
    code, lines, err = run_python(python, "import motionsim, numpy\n"
                                          "print(motionsim.__file__)\nprint(motionsim.__version__)\n"
                                          "print(numpy.__file__)")
    if code != 0:
        sys.exit(f"install.py: {python} cannot import motionsim after installing it: {err}")
    where, version, numpy_file = lines
    if not pathlib.Path(where).resolve().is_relative_to(dest.resolve()):
        sys.exit(f"install.py: {python} imports motionsim from {where}, not from {dest}")
    print(f"{python}: motionsim {version} from {pathlib.Path(where).parent}, NumPy from {pathlib.Path(numpy_file).parent}")


def uninstall():
    folders = [destination()]
    if not in_virtualenv() and site.ENABLE_USER_SITE:
        folders.append(pathlib.Path(site.getusersitepackages()))
    for folder in folders:
        if (folder / PACKAGE / "__init__.py").exists():
            shutil.rmtree(folder / PACKAGE)
            print(f"removed {folder / PACKAGE}")
    python3 = shutil.which("python3")
    if python3:
        code, lines, _ = run_python(python3, PROBE)
        if code == 0:
            for folder in lines[3:5]:
                pth = pathlib.Path(folder) / PTH_NAME if folder else None
                if pth and pth.exists():
                    pth.unlink()
                    print(f"removed {pth}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("package", nargs="?", type=pathlib.Path, help="the built package folder (BUILD/python/motionsim)")
    parser.add_argument("--uninstall", action="store_true")
    args = parser.parse_args()
    if args.uninstall:
        uninstall()
        return
    if args.package is None or not (args.package / "__init__.py").exists():
        parser.error("give the built package folder, BUILD/python/motionsim")
    if not any(args.package.glob("_core*" + sysconfig.get_config_var("EXT_SUFFIX"))):
        sys.exit(f"install.py: {args.package} has no extension built for {sys.executable} "
                 f"({sysconfig.get_config_var('EXT_SUFFIX')}); run `make python PYTHON={sys.executable}`")
    dest = destination()
    installed = copy_package(args.package, dest)
    print(f"installed {installed} for {sys.executable}" + (" (virtual environment)" if in_virtualenv() else ""))
    check(sys.executable, dest)
    link_path_python3(dest)


if __name__ == "__main__":
    main()
