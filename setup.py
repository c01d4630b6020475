"""Builds the Python package catlas with pip (pyproject.toml; docs/python.md,
"Installing with pip"): the extension catlas._catlas is built by CMake for the
interpreter that runs pip, and copied into the package.

Environment variables:
  CATLAS_PREFIX     build only the extension, against the catlas library
                    installed there (cmake --install build --prefix DIR)
                    instead of building the library too
  CATLAS_BUILD_DIR  the CMake build folder (default build/pip/cmake): kept
                    between builds, so that the next one is incremental
  CATLAS_CMAKE_ARGS more arguments for the CMake configure step
  CMAKE_BUILD_PARALLEL_LEVEL  parallel build jobs (default: all cores)
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


def version():
    """The project's version, from CMakeLists.txt."""
    with open(os.path.join(HERE, "CMakeLists.txt"), encoding="utf-8") as f:
        found = re.search(r"project\(catlas VERSION ([0-9.]+)", f.read())
    if not found:
        raise RuntimeError("catlas: no version in CMakeLists.txt")
    return found.group(1)


def run(command):
    """Runs a command, its output passed through; fails the build on error."""
    print(" ".join(command), flush=True)
    subprocess.run(command, check=True)


class CMakeBuild(build_ext):
    """build_ext that configures and builds the CMake target catlas_python
    for sys.executable."""

    def build_extension(self, ext):
        cmake = shutil.which("cmake")
        if not cmake:
            raise RuntimeError(
                "catlas: building the extension needs CMake >= 3.16 on PATH "
                "(Debian: apt install cmake; bash scripts/setup.sh installs "
                "every dependency)")
        build_dir = os.path.abspath(os.environ.get("CATLAS_BUILD_DIR") or
                                    os.path.join(HERE, "build", "pip",
                                                 "cmake"))
        os.makedirs(build_dir, exist_ok=True)
        prefix = os.environ.get("CATLAS_PREFIX")
        args = ["-DCMAKE_BUILD_TYPE=Release",
                "-DPython3_EXECUTABLE=" + sys.executable,
                "-DCATLAS_PYTHON=ON"]
        if prefix:  # the extension only, against an installed library
            source = os.path.join(HERE, "python")
            args.append("-DCMAKE_PREFIX_PATH=" + os.path.abspath(prefix))
            built = build_dir
        else:
            source = HERE
            args.append("-DCATLAS_BUILD_TESTS=OFF")
            built = os.path.join(build_dir, "python")
        try:  # pybind11 from pip, when it is there (else pybind11-dev's)
            import pybind11
            args.append("-Dpybind11_DIR=" + pybind11.get_cmake_dir())
        except ImportError:
            pass
        args += shlex.split(os.environ.get("CATLAS_CMAKE_ARGS", ""))
        run([cmake, "-S", source, "-B", build_dir] + args)
        build = [cmake, "--build", build_dir, "--target", "catlas_python"]
        if not os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL"):
            build += ["--parallel", str(os.cpu_count() or 1)]
        run(build)
        suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
        modules = glob.glob(os.path.join(built, "catlas", "_catlas" + suffix))
        if not modules:
            raise RuntimeError("catlas: CMake built no catlas/_catlas" +
                               suffix + " in " + built)
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(modules[0], target)


# setuptools' folders under build/pip, next to (not among) a CMake build in
# build/.
os.makedirs(os.path.join(HERE, "build", "pip"), exist_ok=True)
setup(
    version=version(),
    ext_modules=[Extension("catlas._catlas", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": os.path.join("build", "pip")},
             "egg_info": {"egg_base": os.path.join("build", "pip")}},
)
