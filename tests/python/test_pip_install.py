"""pip install of the package (pyproject.toml, setup.py) into fresh venvs,
offline (--no-index, --no-build-isolation with Debian's setuptools), and the
examples run there; `pip wheel` makes a wheel that installs into another
venv; without numpy the import says so.

To keep it short the extension is built against the library of this build
(cmake --install into a prefix, CATLAS_PREFIX): only the bindings compile,
in a CMake folder kept in the build tree, so a second run is incremental.
ctest sets CATLAS_BUILD_TREE (the build) and CATLAS_PIP_TEST_DIR (the
folder kept)."""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

BUILD_TREE = os.environ.get("CATLAS_BUILD_TREE")
KEPT = os.environ.get("CATLAS_PIP_TEST_DIR")

pytestmark = pytest.mark.skipif(
    not BUILD_TREE or not KEPT or os.environ.get("CATLAS_LEAK_CHECK") == "1",
    reason="needs ctest's CATLAS_BUILD_TREE and CATLAS_PIP_TEST_DIR; not in "
           "the sanitizer build (the library would need its flags)")


def clean_env(**extra):
    """The environment without the build tree's module on the path."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "LD_PRELOAD", "PYTHONHOME")}
    env.update(PIP_NO_INDEX="1", PIP_NO_CACHE_DIR="1",
               PIP_DISABLE_PIP_VERSION_CHECK="1", MPLBACKEND="Agg", **extra)
    return env


def run(command, cwd, env, timeout=600):
    done = subprocess.run([str(c) for c in command], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout,
                          check=False)
    assert done.returncode == 0, (
        f"{' '.join(map(str, command))}\n{done.stdout[-3000:]}\n"
        f"{done.stderr[-3000:]}")
    return done


def venv(path, system_site_packages=True):
    shutil.rmtree(path, ignore_errors=True)
    args = [sys.executable, "-m", "venv", "--without-pip"]
    if system_site_packages:  # Debian's pip, setuptools and numpy
        args.append("--system-site-packages")
    run(args + [path], cwd=path.parent, env=clean_env())
    return path / "bin" / "python"


def copy_source(target):
    """The source tree as a user's clone has it (no build folders)."""
    shutil.rmtree(target, ignore_errors=True)
    ignore = shutil.ignore_patterns("build*", ".git", "out", "__pycache__",
                                    "*.egg-info")
    shutil.copytree(SOURCE_DIR, target, ignore=ignore)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """venv A with `pip install .` done; the wheel of `pip wheel .`; the
    source copy."""
    # The same paths every run (the prefix, the clone, the venv): the kept
    # CMake folder stays valid, and unchanged files keep their times.
    kept = pathlib.Path(KEPT)
    kept.mkdir(parents=True, exist_ok=True)
    prefix = kept / "prefix"
    run(["cmake", "--install", BUILD_TREE, "--prefix", prefix], cwd=kept,
        env=clean_env())
    source = kept / "clone"
    copy_source(source)
    build_env = clean_env(CATLAS_PREFIX=str(prefix),
                          CATLAS_BUILD_DIR=str(kept / "cmake"),
                          CMAKE_BUILD_PARALLEL_LEVEL="2")
    python = venv(kept / "venv-a")
    run([python, "-m", "pip", "install", "--no-build-isolation", source],
        cwd=kept, env=build_env)
    wheels = tmp_path_factory.mktemp("wheels")
    run([python, "-m", "pip", "wheel", "--no-build-isolation", "--no-deps",
         "-w", wheels, source], cwd=kept, env=build_env)
    return python, list(wheels.glob("catlas-*.whl")), source


def test_pip_install_then_import_and_the_examples(installed, tmp_path):
    python, _, source = installed
    where = run([python, "-c", "import catlas, sys; print(catlas.__file__); "
                 "print(catlas.__version__)"], cwd=tmp_path,
                env=clean_env()).stdout.split()
    assert pathlib.Path(where[0]).is_relative_to(python.parents[1])
    assert where[1] == catlas_version(source)
    # The stubs and the marker are installed with it.
    package = pathlib.Path(where[0]).parent
    assert (package / "py.typed").exists()
    assert (package / "_catlas.pyi").exists()
    examples = source / "examples" / "python"
    done = run([python, examples / "case_study.py", tmp_path / "curves.png",
                2], cwd=tmp_path, env=clean_env())
    assert done.stdout.splitlines()[0] == "iter 0 planned 0.0"
    assert (tmp_path / "curves.png").read_bytes().startswith(b"\x89PNG")
    done = run([python, examples / "perturbed_truth.py", 2, 1], cwd=tmp_path,
               env=clean_env())
    assert "after 2 iterations (2 executions)" in done.stdout


def test_the_wheel_installs_elsewhere(installed, tmp_path):
    _, wheels, source = installed
    assert len(wheels) == 1 and "cp3" in wheels[0].name
    python = venv(tmp_path / "venv-c")
    run([python, "-m", "pip", "install", wheels[0]], cwd=tmp_path,
        env=clean_env())
    done = run([python, source / "examples" / "python" / "perturbed_truth.py",
                1, 2], cwd=tmp_path, env=clean_env())
    assert "after 1 iterations (1 executions)" in done.stdout
    # Without numpy (a venv of its own, no system packages), the import says
    # what is missing instead of failing later.
    bare = venv(tmp_path / "venv-bare", system_site_packages=False)
    site = next((tmp_path / "venv-c" / "lib").glob("python3*/site-packages"))
    done = subprocess.run([bare, "-c", "import catlas"], cwd=tmp_path,
                          env=clean_env(PYTHONPATH=str(site)),
                          capture_output=True, text=True, check=False)
    assert done.returncode != 0
    assert "catlas needs numpy" in done.stderr
    assert "pip install numpy" in done.stderr


def catlas_version(source):
    text = (source / "CMakeLists.txt").read_text()
    return text.split("project(catlas VERSION ")[1].split()[0]
