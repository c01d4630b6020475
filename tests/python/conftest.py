"""Shared fixtures of the pytest suite of the Python module (ctest runs it
with PYTHONPATH=<build>/python, CATLAS_CLI=<the catlas binary> and
CATLAS_SOURCE_DIR=<the source tree>; docs/python.md)."""
import json
import os
import pathlib
import subprocess

import pytest

import catlas

SOURCE_DIR = pathlib.Path(
    os.environ.get("CATLAS_SOURCE_DIR",
                   pathlib.Path(__file__).resolve().parents[2]))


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
