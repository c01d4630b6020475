"""catlas.Scenario: loading (JSON, LOMAP environments), the properties and
their numpy shapes, and the errors (ids and locations, as the CLI's)."""
import json
import pathlib

import numpy as np
import pytest

import catlas
from conftest import SOURCE_DIR, source


def test_case_study_properties(planetary):
    sc = planetary
    assert sc.name == "planetary"
    assert sc.description == ""
    assert sc.file.endswith("planetary.json")
    # The LOMAP map: 10 x 15 cells, of which the obstacles are left out.
    assert len(sc.states) == 97 and sc.states[0] == "q1"
    assert sc.resources == ["h1", "h2"]
    assert sc.classes == ["a", "b", "c"]
    assert sc.robots == ["a.1", "a.2", "a.3", "b.1", "b.2", "b.3",
                         "c.1", "c.2", "c.3"]
    assert sc.robot_info[3] == {"id": "b.1", "class": "b", "start": "q136"}
    assert sc.class_info[1]["sensor"] == {"sigma": {"h1": 2.4, "h2": 2.4},
                                          "radius": 1}
    assert sc.class_info[0]["capacity"] == 50
    assert sc.specification.startswith("F[0,30] T(2, red")
    assert sc.horizon == 32
    assert sc.divisible == {"h1": True, "h2": True}
    labels = {label for ls in sc.labels.values() for label in ls}
    assert {"red", "yellow", "green"} <= labels
    assert all(w >= 1 for _, _, w in sc.edges)
    assert sc.settings["loop"]["exploration_weight"] == 0.001
    assert sc.settings["solver"]["threads"] == 2
    assert "97 states" in repr(sc)


def test_truth_is_a_float_array_resources_by_states(planetary):
    truth = planetary.truth
    assert isinstance(truth, np.ndarray)
    assert truth.dtype == np.float64
    assert truth.shape == (2, 97)
    q9 = planetary.states.index("q9")
    q80 = planetary.states.index("q80")
    assert truth[0, q9] == 10 and truth[1, q80] == 15
    assert truth[0].sum() == 50 and truth[1].sum() == 50
    # A copy: changing it changes nothing.
    truth[0, q9] = 99
    assert planetary.truth[0, q9] == 10


def test_with_truth_checks_like_the_file(tiny_carry):
    other = tiny_carry.with_truth(np.zeros((2, 4)))
    assert other.truth.sum() == 0 and tiny_carry.truth.sum() > 0
    bad = np.zeros((2, 4))
    bad[0, 1] = 0.5  # box is indivisible
    with pytest.raises(catlas.InputError) as e:
        tiny_carry.with_truth(bad)
    assert e.value.id == "stocks.fractional"
    assert e.value.location == "<stocks> /box/q2"
    with pytest.raises(catlas.InputError) as e:
        tiny_carry.with_truth(np.zeros((4, 2)))
    assert e.value.id == "stocks.shape"
    assert "(2, 4)" in e.value.message and "(4, 2)" in e.value.message


def test_from_json_text_and_dict_with_a_lomap_environment(planetary):
    with open(source("examples/planetary.json"), encoding="utf-8") as f:
        text = f.read()
    # The LOMAP file name is relative to the scenario's `file`.
    from_text = catlas.Scenario.from_json(text, source("examples/x.json"))
    assert from_text.states == planetary.states
    assert np.array_equal(from_text.truth, planetary.truth)
    from_dict = catlas.Scenario.from_json(json.loads(text),
                                          source("examples/y.json"))
    assert from_dict.edges == planetary.edges
    # Elsewhere the LOMAP file is not found: an io error naming it.
    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.from_json(text, "elsewhere/planetary.json")
    assert "planetary-10x15.yaml" in str(e.value)


def test_load_takes_a_path_object():
    sc = catlas.Scenario.load(SOURCE_DIR / "examples" / "tiny-line.json")
    assert sc.states == ["q1", "q2", "q3"] and sc.resources == []
    assert sc.truth.shape == (0, 3)


@pytest.mark.parametrize("name", ["bad-unknown-state", "bad-malformed",
                                  "bad-several", "bad-weight"])
def test_errors_match_the_cli(name, cli, monkeypatch):
    """Every diagnostic (id, location, message, context) is the one
    `catlas validate` prints."""
    monkeypatch.chdir(SOURCE_DIR)
    path = f"tests/cli/data/{name}.json"
    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.load(path)
    printed = cli("validate", path)
    assert printed.returncode == 2
    expected = [line for line in printed.stderr.splitlines()]
    got = []
    for d in e.value.diagnostics:
        got.extend(("catlas: error: " + str(d)).splitlines())
    assert got == expected
    assert isinstance(e.value, ValueError)


def test_error_attributes():
    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.load(source("tests/cli/data/bad-unknown-state.json"))
    err = e.value
    assert err.id == "scenario.unknown_state"
    assert err.json_path == "/environment/edges/2/to"
    assert err.location.endswith(
        "bad-unknown-state.json /environment/edges/2/to")
    assert err.message == "unknown state 'q9'; did you mean 'q1'?"
    assert [d.id for d in err.diagnostics] == ["scenario.unknown_state"] * 3
    assert err.diagnostics[1].json_path == "/robots/0/start"
    assert str(err).count("\n") == 2  # one line per problem

    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.load(source("tests/cli/data/bad-malformed.json"))
    assert e.value.id == "scenario.json_syntax"
    assert (e.value.line, e.value.column) == (5, 11)
    assert e.value.location.endswith("bad-malformed.json:5:11")

    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.load("no/such/file.json")
    assert e.value.id == "io.read" and e.value.file == "no/such/file.json"


def test_bad_lomap_file_names_the_yaml(tmp_path):
    (tmp_path / "map.yaml").write_text("this: [is not a LOMAP Ts\n")
    with open(source("examples/planetary.json"), encoding="utf-8") as f:
        scenario = json.load(f)
    scenario["environment"] = {"lomap": "map.yaml"}
    (tmp_path / "s.json").write_text(json.dumps(scenario))
    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.load(tmp_path / "s.json")
    assert e.value.id.startswith("lomap.")
    assert "map.yaml" in e.value.location


def test_description_and_schema_keys():
    document = json.loads(pathlib.Path(source("examples/tiny-line.json"))
                          .read_text())
    text = json.dumps({**document, "$schema": "scenario.schema.json",
                       "description": "three states, one robot"})
    assert catlas.Scenario.from_json(text).description == \
        "three states, one robot"

