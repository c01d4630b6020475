"""Shared fixtures of the pytest suite of the Python module (ctest runs it
with PYTHONPATH=<build>/python, CATLAS_CLI=<the catlas binary> and
CATLAS_SOURCE_DIR=<the source tree>; docs/python.md)."""
import json
import os
import pathlib
import re
import subprocess

import pytest

import catlas

SOURCE_DIR = pathlib.Path(os.environ["CATLAS_SOURCE_DIR"]) if os.environ.get(
    "CATLAS_SOURCE_DIR") else pathlib.Path(__file__).resolve().parents[2]


def source(relative):
    """A file of the source tree, as str."""
    return str(SOURCE_DIR / relative)


@pytest.fixture(scope="session")
def cli():
    """Runs the catlas binary in the source tree: cli(args...) ->
    CompletedProcess (text)."""
    binary = os.environ.get("CATLAS_CLI")
    if not binary:
        pytest.skip("CATLAS_CLI is not set (ctest sets it)")

    def run(*args):
        return subprocess.run([binary, *map(str, args)], cwd=SOURCE_DIR,
                              capture_output=True, text=True, check=False)
    return run


@pytest.fixture(scope="session")
def planetary():
    return catlas.Scenario.load(source("examples/planetary.json"))


@pytest.fixture(scope="session")
def tiny_carry():
    return catlas.Scenario.load(source("examples/tiny-carry.json"))


@pytest.fixture(scope="session")
def tiny_line():
    return catlas.Scenario.load(source("examples/tiny-line.json"))


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


# The sanitizer build (CATLAS_LEAK_CHECK=1, see tests/CMakeLists.txt): after
# the tests of a file, LeakSanitizer looks for unreachable blocks; those
# allocated through the catlas module (a frame in _catlas*.so, which holds
# the library too) fail the run. The interpreter's own unreachable blocks
# (code objects and the like, there with or without catlas) are not ours.
def lsan_report():
    """Runs LeakSanitizer now; its report (stderr) as text."""
    import ctypes
    import gc
    import sys
    import tempfile
    check = ctypes.CDLL(None).__lsan_do_recoverable_leak_check
    check.restype = ctypes.c_int
    gc.collect()
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+") as report:
        os.dup2(report.fileno(), 2)
        try:
            check()
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        report.seek(0)
        return report.read()


def leak_records(report):
    """The leak records ("Direct leak of ...", "Indirect leak of ...", each
    with its stack) of a LeakSanitizer report."""
    records = re.split(r"\n(?=(?:Direct|Indirect) leak of )", report)
    return [r.strip() for r in records
            if r.lstrip().startswith(("Direct leak", "Indirect leak"))]


def pytest_sessionfinish(session, exitstatus):
    if os.environ.get("CATLAS_LEAK_CHECK") != "1":
        return
    import sys
    records = leak_records(lsan_report())
    ours = [r for r in records if "_catlas" in r]
    print(f"\nleak check: {len(records)} unreachable allocation sites, "
          f"{len(ours)} through the catlas module", file=sys.stderr)
    if ours:
        print("LeakSanitizer: memory leaked through the catlas module:\n\n"
              + "\n\n".join(ours), file=sys.stderr)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
