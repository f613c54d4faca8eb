"""Builds the package ptv (python/ptv) through the project's CMake build.

pyproject.toml names setuptools as the build backend; this file gives it the
one thing setuptools cannot do alone: the extension ptv._ptv is the CMake
target ptv_python, built with the library it links (statically). Environment:
  PTV_CMAKE_ARGS       extra arguments for the cmake configure step
  PTV_BUILD_JOBS       parallel build jobs (default: the number of cores)
  PTV_CMAKE_BUILD_DIR  an already configured build folder of this source to
                       build ptv_python in instead of a fresh one (its Python
                       must be this Python's version: the file name is checked)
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
    text = (ROOT / "CMakeLists.txt").read_text()
    m = re.search(r"project\(libptv\s+VERSION\s+([0-9][0-9.]*)", text)
    if not m:
        raise RuntimeError("CMakeLists.txt: no 'project(libptv VERSION x.y.z' line")
    return m.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        reuse = os.environ.get("PTV_CMAKE_BUILD_DIR")
        build_dir = Path(reuse).resolve() if reuse else Path(self.build_temp).resolve() / "cmake"
        if reuse:
            if not (build_dir / "CMakeCache.txt").is_file():
                raise RuntimeError("PTV_CMAKE_BUILD_DIR=%s: not a configured CMake build folder" % build_dir)
        else:
            build_dir.mkdir(parents=True, exist_ok=True)
            self._run(["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                       "-DPTV_PYTHON_EXECUTABLE=" + sys.executable, "-DPTV_BUILD_PYTHON=ON",
                       "-DPTV_BUILD_TESTS=OFF", "-DPTV_BUILD_BENCH=OFF", "-DPTV_BUILD_APPS=OFF"]
                      + shlex.split(os.environ.get("PTV_CMAKE_ARGS", "")))
        jobs = os.environ.get("PTV_BUILD_JOBS", str(os.cpu_count() or 1))
        self._run(["cmake", "--build", str(build_dir), "--target", "ptv_python", "-j", jobs])
        built = build_dir / "python" / "ptv" / ("_ptv" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not built.is_file():
            raise RuntimeError("%s: not built; is %s configured for this Python (%s)?"
                               % (built, build_dir, sys.executable))
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)

    @staticmethod
    def _run(cmd):
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)


setup(
    version=project_version(),
    package_dir={"": "python"},
    packages=["ptv"],
    ext_modules=[Extension("ptv._ptv", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    # Not build/: in a working copy that is the developer's CMake build folder.
    options={"build": {"build_base": "build-pip"}},
)
