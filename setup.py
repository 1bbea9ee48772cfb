"""Builds the Python package of dkf with the project's CMake (pyproject.toml, docs/install.md).

  python3 -m venv --system-site-packages VENV && VENV/bin/pip install --no-build-isolation .

What the wheel holds, all from one CMake build tree (Release; no tests, no benchmarks):
  dkf.cpython-*.so       the extension module (python/, target dkf_python) -> site-packages
  bin/dkf                the command-line program                           -> VENV/bin/dkf
  share/dkf/...          what `dkf plot` runs                               -> VENV/share/dkf
bin/ and share/ are `cmake --install --component cli` copied as they are (the wheel's data files):
the environment then has the layout of a CMake install prefix, where the program finds its plot
script (bin/../share/dkf), and `dkf` is the program itself, with no Python launcher before it.

Environment:
  DKF_CMAKE_BUILD_DIR   an existing, configured dkf build tree to take the module and the program
                        from (e.g. CI's build/, already built: nothing is compiled twice); it is
                        built as configured, so it must build the module for this Python
  DKF_CMAKE_ARGS        extra options for a new build tree (as scripts/setup.sh)
  CMAKE_CXX_COMPILER_LAUNCHER=ccache   read by CMake itself
The build tree is build-pip/ (beside build/, at the same depth, so that ccache with base_dir finds
the compiles of build/); setuptools' own files go under build-pip/setuptools.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
BUILD = ROOT / "build-pip"
STAGE = BUILD / "stage"


def project_version():
    """The one version of the project: CMakeLists.txt's project(dkf VERSION x.y.z)."""
    text = (ROOT / "CMakeLists.txt").read_text()
    m = re.search(r"project\(\s*dkf\s+VERSION\s+([0-9]+\.[0-9]+\.[0-9]+)", text)
    if not m:
        sys.exit("setup.py: CMakeLists.txt has no project(dkf VERSION x.y.z)")
    return m.group(1)


def run(cmd):
    print("setup.py: " + " ".join(shlex.quote(str(c)) for c in cmd), flush=True)
    r = subprocess.run([str(c) for c in cmd])
    if r.returncode != 0:
        sys.exit(f"setup.py: {cmd[0]} {cmd[1]} ... failed (exit status {r.returncode})")


class CMakeBuild(build_ext):
    """Builds the module and the program with CMake, stages bin/ and share/ for the wheel."""

    def build_extension(self, ext):
        reuse = os.environ.get("DKF_CMAKE_BUILD_DIR")
        if reuse:
            tree = Path(reuse).resolve()
            if not (tree / "CMakeCache.txt").is_file():
                sys.exit(f"setup.py: DKF_CMAKE_BUILD_DIR={reuse}: no CMakeCache.txt there (not a configured build tree)")
            if not (tree / "python" / "cmake_install.cmake").is_file():
                sys.exit(f"setup.py: DKF_CMAKE_BUILD_DIR={reuse} was configured without the Python module "
                         "(DKF_BUILD_PYTHON off, or pybind11-dev / python3-dev missing)")
        else:
            tree = BUILD
            configure = ["cmake", "-S", ROOT, "-B", tree, "-DCMAKE_BUILD_TYPE=Release", "-DDKF_BUILD_TESTS=OFF",
                         "-DDKF_BUILD_BENCH=OFF", "-DDKF_BUILD_PYTHON=ON",
                         # The interpreter itself, not a virtual environment's link to it: the same
                         # build tree serves every environment made from it.
                         f"-DPython3_EXECUTABLE={os.path.realpath(sys.executable)}"]
            if not (tree / "CMakeCache.txt").exists() and shutil.which("ninja"):
                configure += ["-G", "Ninja"]
            run(configure + shlex.split(os.environ.get("DKF_CMAKE_ARGS", "")))
        run(["cmake", "--build", tree, "-j", str(os.cpu_count() or 1), "--target", "dkf", "dkf_python"])
        shutil.rmtree(STAGE, ignore_errors=True)
        run(["cmake", "--install", tree, "--component", "cli", "--prefix", STAGE / "cli"])
        run(["cmake", "--install", tree, "--component", "python", "--prefix", STAGE / "python"])

        # The module must be the one this interpreter imports (a reused tree may be for another).
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = sorted((STAGE / "python").glob("dkf.*.so"))
        if len(built) != 1 or not built[0].name.endswith(suffix):
            sys.exit(f"setup.py: {tree} built {[b.name for b in built]}, not dkf{suffix} for "
                     f"{sys.executable} (Python {sys.version.split()[0]}): point DKF_CMAKE_BUILD_DIR "
                     "at a tree configured for it, or leave it unset")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)

        # bin/ and share/ of the install, as data files relative to the environment's prefix.
        files = {}
        for f in sorted(p for p in (STAGE / "cli").rglob("*") if p.is_file()):
            rel = f.relative_to(STAGE / "cli")
            files.setdefault(str(rel.parent), []).append(os.path.relpath(f, ROOT))
        if "bin" not in files:
            sys.exit(f"setup.py: cmake --install {tree} --component cli installed no bin/dkf")
        self.distribution.data_files = sorted(files.items())


setup(
    version=project_version(),
    ext_modules=[Extension("dkf", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    # Nothing but the extension module: the source tree's folders are not Python packages.
    packages=[],
    py_modules=[],
    options={"build": {"build_base": str(BUILD / "setuptools")}},
    zip_safe=False,
)
