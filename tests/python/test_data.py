"""Data in and out: scenarios written back (to_dict, to_json, save) and built
from code, positions and shapes, the robots' states over time, carries as
records, the run as a DataFrame, the belief's variance per iteration,
reasons and warnings as the CLI prints them, file errors as Python's, the
CLI's defaults in catlas.plan."""
import copy
import errno
import json
import pickle
import subprocess
import sys
import warnings

import numpy as np
import pytest

import catlas
from conftest import SOURCE_DIR, source

# Two states on a line and a goal: a mission of capabilities only, with no
# resources and no capacities.
CAPABILITIES_ONLY = {
    "environment": {"grid": {"rows": 1, "cols": 3,
                             "labels": {"goal": [[0, 2]]}}},
    "classes": [{"name": "rover", "capabilities": ["drive"]}],
    "robots": [{"class": "rover", "start": "r0c0"}],
    "specification": "F[0,4] T(1, goal, {(drive,1)})",
}


@pytest.mark.parametrize("name", ["planetary.json", "tiny-carry.json",
                                  "planetary-dynamics.json",
                                  "scalability-5x5-m1.json"])
def test_scenario_round_trips(name, tmp_path):
    sc = catlas.Scenario.load(source("examples/" + name))
    d = sc.to_dict()
    assert "lomap" not in d["environment"] and "grid" not in d["environment"]
    again = catlas.Scenario.from_dict(d)
    assert again == sc and again.to_dict() == d
    assert catlas.Scenario.from_json(sc.to_json()) == sc
    assert json.loads(sc.to_json()) == d
    sc.save(tmp_path / "saved.json")
    loaded = catlas.Scenario.load(tmp_path / "saved.json")
    assert loaded == sc
    for field in ["states", "edges", "labels", "resources", "classes",
                  "class_info", "robots", "robot_info", "specification",
                  "horizon", "settings", "divisible", "name", "positions",
                  "shapes"]:
        assert getattr(loaded, field) == getattr(sc, field), field
    assert np.array_equal(loaded.truth, sc.truth)
    assert np.array_equal(loaded.dynamics["production"],
                          sc.dynamics["production"])
    for copied in [pickle.loads(pickle.dumps(sc)), copy.deepcopy(sc)]:
        assert copied == sc and copied.file == sc.file


def test_an_edited_dict_is_another_scenario(tiny_carry):
    d = tiny_carry.to_dict()
    d["truth"]["fuel"]["q2"] = 0.5
    d["loop"]["seed"] = 9
    edited = catlas.Scenario.from_dict(d)
    assert edited != tiny_carry
    assert edited.truth[1, 1] == 0.5 and edited.settings["loop"]["seed"] == 9
    d["truth"]["box"]["q1"] = 0.5  # indivisible: checked like a file
    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.from_dict(d)
    assert e.value.id == "scenario.truth_amount"
    assert e.value.location == "<dict> /truth/box/q1"


def test_a_mission_of_capabilities_only_from_code():
    sc = catlas.Scenario.from_dict(CAPABILITIES_ONLY)
    assert sc.resources == [] and sc.truth.shape == (0, 3)
    assert sc.class_info[0]["capacity"] == 0
    r = catlas.plan(sc)
    assert r.status == "optimal" and r.satisfaction == 1
    res = catlas.run(sc, max_iterations=2)
    assert res.iterations[-1]["satisfaction_executed"] == 1
    assert res.to_dataframe().shape[0] == len(res)


def test_positions_and_shapes(planetary, tiny_carry):
    assert tiny_carry.positions == {"q1": (0.0, 0.0), "q2": (1.0, 0.0),
                                    "q3": (3.0, 0.0), "q4": (4.0, 0.0)}
    assert tiny_carry.shapes == {}
    # The LOMAP map: q1 is the cell at coordinate (1, 1), shape 2 x 2.
    assert planetary.positions["q1"] == (1.0, 1.0)
    assert planetary.shapes["q1"] == [(0, 0), (2, 0), (2, 2), (0, 2)]
    assert set(planetary.positions) == set(planetary.states)
    assert set(planetary.shapes) == set(planetary.states)
    # A grid's cells are at (column, row); a shape without xy: its centre.
    grid = catlas.Scenario.from_dict(CAPABILITIES_ONLY)
    assert grid.positions == {"r0c0": (0, 0), "r0c1": (1, 0), "r0c2": (2, 0)}
    d = tiny_carry.to_dict()
    del d["environment"]["states"][0]["xy"]
    d["environment"]["states"][0]["shape"] = [[0, 0], [2, 0], [2, 2], [0, 2]]
    del d["environment"]["states"][1]["xy"]
    shaped = catlas.Scenario.from_dict(d)
    assert shaped.positions["q1"] == (1.0, 1.0)
    assert "q2" not in shaped.positions


@pytest.fixture(scope="module")
def oracle(planetary):
    return catlas.plan(planetary, stocks="truth")


def test_plan_positions_are_state_indices_with_edges_marked(planetary,
                                                            oracle):
    plan = oracle.plan
    where = plan.positions(planetary)
    assert where.dtype == np.int64
    assert where.shape == (len(planetary.robots), planetary.horizon + 1)
    on_edge = 0
    for j, robot in enumerate(plan.robots):
        for k, step in enumerate(robot["timeline"]):
            if isinstance(step, dict):
                assert where[j, k] == -1
                on_edge += 1
            else:
                assert planetary.states[where[j, k]] == step
    assert on_edge > 0
    assert (where[:, 0] == [planetary.states.index(r["start"])
                            for r in planetary.robot_info]).all()
    d = plan.to_dict()
    d["robots"][0]["timeline"][3] = "q999"
    with pytest.raises(catlas.InputError) as e:
        catlas.Plan.from_dict(d).positions(planetary)
    assert e.value.id == "plan.unknown_state"
    assert e.value.json_path == "/robots/0/timeline/3"
    for horizon, kind in [(-1, "plan.horizon"),
                          (plan.horizon + 1, "plan.timeline_length")]:
        d = plan.to_dict()
        d["horizon"] = horizon
        with pytest.raises(catlas.InputError) as e:
            catlas.Plan.from_dict(d).positions(planetary)
        assert e.value.id == kind


def test_carries_and_claims_are_records(oracle):
    pandas = pytest.importorskip("pandas")
    plan = oracle.plan
    carries = pandas.DataFrame(plan.carries)
    assert list(carries.columns) == ["robot", "t", "from", "to", "resource",
                                     "amount"]
    expected = sum(amount for robot in plan.robots for c in robot["carry"]
                   for amount in c["amounts"].values())
    assert carries["amount"].sum() == pytest.approx(expected)
    assert len(carries) == sum(len(c["amounts"]) for robot in plan.robots
                               for c in robot["carry"])
    claims = pandas.DataFrame(plan.claims)
    assert list(claims.columns) == ["credit", "t", "task"]
    assert len(claims) == len(plan.claims) > 0


@pytest.fixture(scope="module")
def run3(planetary):
    return catlas.run(planetary, seed=1, max_iterations=3)


def test_to_dataframe_columns(run3, planetary):
    pytest.importorskip("pandas")
    frame = run3.to_dataframe()
    assert list(frame.columns) == [
        "iteration", "alpha", "status", "best_bound", "gap",
        "satisfaction_planned", "satisfaction_executed", "exploration",
        "estimation_error.h1", "estimation_error.h2", "uncertainty_total",
        "states_observed", "truth_total.h1", "truth_total.h2", "variables",
        "constraints", "solve_seconds", "build_seconds", "variance.h1",
        "variance.h2", "repairs"]
    assert len(frame) == 3
    for i, record in enumerate(run3.iterations):
        assert frame["satisfaction_planned"][i] == \
            record["satisfaction_planned"]
        assert frame["estimation_error.h2"][i] == \
            record["estimation_error"]["h2"]
    assert frame["variance.h1"][0] == pytest.approx(
        planetary.settings["belief"]["prior_variance"] * len(planetary.states))
    assert "solve_seconds" not in run3.to_dataframe(timings=False).columns


def test_to_dataframe_without_pandas_says_so():
    code = ("import sys; sys.modules['pandas'] = None\n"
            "import catlas\n"
            "sc = catlas.Scenario.load(sys.argv[1])\n"
            "catlas.run(sc, max_iterations=1).to_dataframe()\n")
    done = subprocess.run([sys.executable, "-c", code,
                           source("examples/tiny-line.json")],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 1
    assert "ImportError: RunResult.to_dataframe() needs pandas" in done.stderr
    assert "pip install pandas" in done.stderr


def test_without_numpy_the_import_says_so():
    done = subprocess.run([sys.executable, "-c",
                           "import sys; sys.modules['numpy'] = None\n"
                           "import catlas"], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 1
    assert "ImportError: catlas needs numpy" in done.stderr


def test_variance_per_iteration(run3, planetary):
    v = run3.variance
    assert v.shape == (3, 2, len(planetary.states)) and v.dtype == np.float64
    assert (v[0] == planetary.settings["belief"]["prior_variance"]).all()
    # Each round plans on the belief the previous iteration left.
    for i in range(1, 3):
        assert v[i].sum() == pytest.approx(
            run3.iterations[i - 1]["uncertainty_total"])
        assert (v[i] <= v[i - 1] + 1e-12).all()
    assert np.array_equal(run3.variance, pickle.loads(
        pickle.dumps(run3)).variance)


STUCK = {
    "environment": {
        "states": [{"id": "a", "labels": ["home"]}, {"id": "b"}],
        "edges": [{"from": "a", "to": "b", "weight": 1},
                  {"from": "a", "to": "a", "weight": 1}]},
    "classes": [{"name": "r", "capabilities": ["x"]}],
    "robots": [{"class": "r", "start": "a"}, {"class": "r", "start": "a"}],
    "specification": "F[0,2] T(1, home, {(x,1)})",
}


def test_reason_and_warnings_as_the_cli_prints_them(cli, tmp_path):
    # b has no way on: robots may still wait at a, so the scenario is valid
    # and plans; without the self-loop at a, no walk is at a state at K.
    stuck = json.loads(json.dumps(STUCK))
    stuck["environment"]["edges"].pop()
    path = tmp_path / "stuck.json"
    path.write_text(json.dumps(stuck))
    with pytest.warns(catlas.ScenarioWarning) as caught:
        sc = catlas.Scenario.load(path)
    validate = cli("validate", path)
    printed = [line[len("warning: "):] for line in validate.stdout.splitlines()
               if line.startswith("warning: ")]
    assert len(printed) == 2 and sc.warnings == printed
    assert [str(w.message) for w in caught] == [
        f"{path}: {w}" for w in printed]
    r = catlas.plan(sc, heuristic=False)
    assert r.status == "infeasible"
    planned = cli("plan", path)
    assert planned.returncode == 3
    assert r.reason.splitlines() == [
        line[len("reason: "):] for line in planned.stdout.splitlines()
        if line.startswith("reason: ")]
    # A scenario that works: no warning, no reason.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok = catlas.Scenario.from_dict(STUCK)
    assert ok.warnings == [] and catlas.plan(ok).reason == ""


def test_missing_files_are_file_not_found_errors(tiny_carry, tmp_path):
    cases = [lambda: catlas.Scenario.load(tmp_path / "none.json"),
             lambda: catlas.Plan.load(tmp_path / "none.json"),
             lambda: catlas.plan(tiny_carry, stocks=str(tmp_path / "none.json")),
             lambda: catlas.check(tiny_carry, str(tmp_path / "none.json"))]
    for case in cases:
        with pytest.raises(FileNotFoundError) as e:
            case()
        error = e.value
        assert isinstance(error, catlas.InputError)
        assert isinstance(error, OSError) and error.errno == errno.ENOENT
        assert error.filename == str(tmp_path / "none.json")
        assert error.id == "io.read"
        assert str(error) == f"{tmp_path / 'none.json'}: cannot read the " \
                             "file [io.read]"
        again = pickle.loads(pickle.dumps(error))
        assert type(again) is type(error) and str(again) == str(error)
        assert again.errno == errno.ENOENT and again.id == "io.read"
        assert again.diagnostics[0].location == error.location
    # The LOMAP file a scenario names: its path looked for.
    d = json.loads((SOURCE_DIR / "examples" / "planetary.json").read_text())
    d["environment"] = {"lomap": "missing.yaml"}
    (tmp_path / "s.json").write_text(json.dumps(d))
    with pytest.raises(FileNotFoundError) as e:
        catlas.Scenario.load(tmp_path / "s.json")
    assert e.value.filename == str(tmp_path / "missing.yaml")
    assert e.value.json_path == "/environment/lomap"
    # A folder: an OSError, not FileNotFoundError.
    with pytest.raises(catlas.InputFileError) as e:
        catlas.Scenario.load(tmp_path)
    assert e.value.errno == errno.EISDIR
    assert not isinstance(e.value, FileNotFoundError)


def test_plan_takes_the_scenarios_settings_like_the_cli(planetary):
    r = catlas.plan(planetary, stocks="truth")
    solver = planetary.settings["solver"]
    assert r.options["time_limit"] == solver["time_limit_s"] == 60
    assert r.options["threads"] == solver["threads"] == 2
    assert r.options["gap"] == solver["mip_gap"]
    assert r.options["isolate"] == solver["isolate"]
    given = catlas.plan(planetary, stocks="truth", time_limit=5, threads=1)
    assert given.options["time_limit"] == 5 and given.options["threads"] == 1
    for call in [lambda: catlas.plan(planetary, time_limit=0),
                 lambda: catlas.run(planetary, time_limit=0)]:
        with pytest.raises(catlas.InputError) as e:
            call()
        assert e.value.id == "python.argument"
        assert e.value.file == "<time_limit>"
