"""Types and documentation: the stubs pass mypy --strict on the examples and
on typed_use.py (which also runs), inspect.signature works on every public
function and method, every public name has a docstring, help(catlas) reads
without pybind11's `handle`, and unknown keywords say "did you mean"."""
import inspect
import os
import pathlib
import pydoc
import subprocess
import sys

import pytest

import catlas
from conftest import SOURCE_DIR

PACKAGE_ROOT = pathlib.Path(catlas.__file__).resolve().parents[1]
# mypy reads files only: without the sanitizer build's preloads.
MYPY_ENV = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
MYPY_ENV["MYPYPATH"] = str(PACKAGE_ROOT)
CACHE = os.environ.get("CATLAS_MYPY_CACHE") or str(
    pathlib.Path.cwd() / "mypy-cache")


def public_members(cls):
    for name, member in vars(cls).items():
        if name.startswith("__") or (name.startswith("_") and
                                     not name.startswith("_repr_")):
            continue
        yield name, member


def test_mypy_strict_on_the_examples_and_the_api():
    if subprocess.run([sys.executable, "-m", "mypy", "--version"],
                      capture_output=True, check=False,
                      env=MYPY_ENV).returncode != 0:
        pytest.fail("mypy is missing: bash scripts/setup.sh installs it "
                    "(Debian's mypy)")
    files = sorted((SOURCE_DIR / "examples" / "python").glob("*.py"))
    files.append(SOURCE_DIR / "tests" / "python" / "typed_use.py")
    done = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--config-file",
         str(SOURCE_DIR / "pyproject.toml"), "--cache-dir", CACHE,
         *map(str, files)],
        cwd=SOURCE_DIR, capture_output=True, text=True, check=False,
        env=MYPY_ENV)
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.startswith("Success")


def test_the_stubs_are_the_extension_stubtest():
    """mypy.stubtest: every name of the extension is in the stubs, with its
    parameters (the text signatures of its docstrings), and nothing else."""
    done = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "catlas._catlas",
         "--mypy-config-file", str(SOURCE_DIR / "pyproject.toml"),
         "--allowlist",
         str(SOURCE_DIR / "tests" / "python" / "stubtest-allowlist.txt")],
        cwd=SOURCE_DIR, capture_output=True, text=True, check=False,
        env=dict(os.environ, MYPYPATH=str(PACKAGE_ROOT),
                 PYTHONPATH=str(PACKAGE_ROOT)))
    assert done.returncode == 0, done.stdout + done.stderr


def test_typed_use_runs():
    done = subprocess.run(
        [sys.executable, str(SOURCE_DIR / "tests" / "python" / "typed_use.py"),
         str(SOURCE_DIR)], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr


def test_a_bad_stub_fails_mypy(tmp_path):
    """The check can fail: a use the stubs do not allow is an error."""
    bad = tmp_path / "bad.py"
    bad.write_text("import catlas\n"
                   "sc = catlas.Scenario.load('x.json')\n"
                   "n: int = sc.states\n"
                   "catlas.plan(sc, time_limt=3)\n")
    done = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", CACHE,
         str(bad)], capture_output=True, text=True, check=False,
        env=MYPY_ENV)
    assert done.returncode == 1
    assert "bad.py:3" in done.stdout and "bad.py:4" in done.stdout


def test_every_public_name_has_a_docstring():
    missing = []
    assert catlas.__doc__ and len(catlas.__doc__) > 500
    for name in catlas.__all__:
        if name == "__version__":
            continue
        obj = getattr(catlas, name)
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(obj) and obj.__module__ == "catlas":
            for member_name, member in public_members(obj):
                if not (getattr(member, "__doc__", None) or "").strip():
                    missing.append(f"{name}.{member_name}")
    assert missing == []


def test_signatures_of_functions_and_methods():
    for name in ["plan", "check", "render", "run", "simulate",
                 "repair"]:
        sig = inspect.signature(getattr(catlas, name))
        assert "scenario" in sig.parameters
        assert sig.return_annotation is not inspect.Signature.empty
    assert list(inspect.signature(catlas.plan).parameters)[:3] == [
        "scenario", "stocks", "omega"]
    assert inspect.signature(catlas.plan).parameters["threads"].default \
        is None
    checked = 0
    for cls in [catlas.Scenario, catlas.Plan, catlas.RunResult,
                catlas.PlanResult, catlas.Random]:
        for name, member in public_members(cls):
            if callable(member) or isinstance(member, staticmethod):
                function = getattr(cls, name)
                inspect.signature(function)  # raises where there is none
                checked += 1
    assert checked >= 20
    assert list(inspect.signature(catlas.Scenario.load).parameters) == [
        "path"]
    sc = catlas.Scenario.load(SOURCE_DIR / "examples" / "tiny-line.json")
    assert list(inspect.signature(sc.with_truth).parameters) == ["truth"]
    assert list(inspect.signature(catlas.RunResult.to_dict).parameters) == [
        "self", "timings"]


def test_help_reads_well():
    text = pydoc.render_doc(catlas, renderer=pydoc.plaintext)
    assert "handle" not in text
    for needle in ["Scenario.load(path)", "plan(scenario: 'Scenario', *",
                   "run(scenario: 'Scenario', *", "class InputError",
                   "with_truth(self, truth)", "positions(self, scenario)"]:
        assert needle in text, needle


def test_unknown_keywords_say_did_you_mean(tiny_line):
    with pytest.raises(TypeError) as e:
        catlas.plan(tiny_line, time_limt=1)
    assert "did you mean 'time_limit'?" in str(e.value)
    with pytest.raises(TypeError) as e:
        catlas.run(tiny_line, max_iteration=1)
    assert "did you mean 'max_iterations'?" in str(e.value)
    with pytest.raises(TypeError) as e:
        catlas.simulate(tiny_line, "p.json", 1, stop={})
    assert "did you mean 'stops'?" in str(e.value)
    with pytest.raises(TypeError) as e:
        catlas.render(tiny_line, zzz=1)
    assert "unexpected keyword argument 'zzz'" in str(e.value)
    with pytest.raises(TypeError):
        catlas.plan(tiny_line, "truth")  # stocks is keyword-only
