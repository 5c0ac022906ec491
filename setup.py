"""The CMake step of the setuptools build (pyproject.toml): the extension saco._saco and the
picture module beside it are built by the project's CMake build, then copied into the package.

Environment:
  SACO_PYTHON_BUILD_DIR=DIR  take the module of an existing saco build in DIR (one with the
                             Python module, e.g. build/release after `cmake --build`): nothing
                             is configured or built, its python/saco files are copied.
  SACO_CMAKE_ARGS="..."      extra arguments for the CMake configure step (shell words), e.g.
                             -DCMAKE_CXX_COMPILER_LAUNCHER=ccache.
  CMAKE_BUILD_PARALLEL_LEVEL jobs of the CMake build (default: the machine's cores).
Without SACO_PYTHON_BUILD_DIR the build folder is setuptools' build_temp (build/temp.*/cmake),
kept between installs so a second one rebuilds only what changed; with it, setuptools' own
folders (build/, saco.egg-info) go into DIR/python/setuptools, leaving the source tree as it is.
No download, no network.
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


def project_version():
    """The version of project(saco VERSION x.y.z) in CMakeLists.txt: one number for both."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    found = re.search(r"project\(\s*saco\s+VERSION\s+([0-9][0-9.]*)", text)
    if not found:
        sys.exit("setup.py: no 'project(saco VERSION ...)' in CMakeLists.txt")
    return found.group(1)


class CMakeBuild(build_ext):
    """build_ext for saco._saco: the CMake target saco_python, then the copy of its files."""

    def build_extension(self, ext):
        prebuilt = os.environ.get("SACO_PYTHON_BUILD_DIR")
        if prebuilt:
            build = Path(prebuilt).resolve()
        else:
            build = Path(self.build_temp).resolve() / "cmake"
            self._cmake(build)
        package = build / "python" / "saco"
        # The extension must be the one of this interpreter (its ABI tag), not another's.
        module = package / ("_saco" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not module.is_file():
            found = sorted(p.name for p in package.glob("_saco*")) if package.is_dir() else []
            sys.exit(f"setup.py: no {module.name} in {package} (found: {found or 'none'}); "
                     f"build the target saco_python there for {sys.executable}")
        dest = Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(module, dest)
        # saco loads its picture module from beside the library that holds it (the extension).
        for plot in package.glob("libsaco_plot.so*"):
            shutil.copy2(plot, dest.parent / plot.name)

    def _cmake(self, build):
        build.mkdir(parents=True, exist_ok=True)
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     "-DSACO_BUILD_APP=OFF", "-DSACO_BUILD_TESTS=OFF", "-DSACO_BUILD_BENCH=OFF",
                     "-DSACO_BUILD_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"]
        if shutil.which("ninja") and not (build / "CMakeCache.txt").exists():
            configure += ["-G", "Ninja"]
        configure += shlex.split(os.environ.get("SACO_CMAKE_ARGS", ""))
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        for command in (configure, ["cmake", "--build", str(build), "--target", "saco_python",
                                    "-j", jobs]):
            print("setup.py:", shlex.join(command), flush=True)
            subprocess.run(command, check=True)


def setuptools_folders():
    """Where setuptools works: inside the reused CMake build, else its defaults."""
    prebuilt = os.environ.get("SACO_PYTHON_BUILD_DIR")
    if not prebuilt:
        return {}
    base = Path(prebuilt).resolve() / "python" / "setuptools"
    base.mkdir(parents=True, exist_ok=True)
    return {"build": {"build_base": str(base / "build")}, "egg_info": {"egg_base": str(base)}}


setup(
    version=project_version(),
    options=setuptools_folders(),
    ext_modules=[Extension("saco._saco", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
)
