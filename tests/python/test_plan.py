"""catlas.plan, catlas.Plan (the plan file format), catlas.check and
catlas.render: the oracle round of the case study, the argument forms, and
agreement with the CLI on the same files."""
import json
import pickle
import re

import numpy as np
import pytest

import catlas
from conftest import SOURCE_DIR, read_json, source


def without_timings(plan_dict):
    """A plan's JSON without the solver's wall times."""
    stats = plan_dict.get("statistics", {})
    plan_dict["statistics"] = {k: v for k, v in stats.items()
                               if not k.endswith("_seconds")}
    return plan_dict


@pytest.fixture(scope="module")
def oracle(planetary):
    return catlas.plan(planetary, stocks="truth")


def test_oracle_round_of_the_case_study_satisfies_the_mission(planetary,
                                                              oracle):
    r = oracle
    assert r.status == "optimal"
    assert r.satisfaction == 1.0
    assert 0 < r.exploration <= 1
    assert r.best_bound == pytest.approx(1.0, abs=1e-6)
    assert r.solve_seconds >= 0 and r.build_seconds > 0
    assert r.variables > 0 and r.constraints > 0 and r.integer_variables > 0
    assert r.check.feasible and r.check.satisfaction == 1.0
    plan = r.plan
    assert plan.horizon == planetary.horizon
    assert [robot["id"] for robot in plan.robots] == planetary.robots
    assert all(len(robot["timeline"]) == plan.horizon + 1
               for robot in plan.robots)
    assert plan.satisfaction == 1.0 and plan.status == "optimal"
    report = catlas.check(planetary, plan)
    assert report.feasible and report.satisfied
    assert report.satisfaction == 1.0 and report.violations == []


def test_plan_equals_the_cli_plan(planetary, cli, tmp_path):
    out = tmp_path / "plan.json"
    printed = cli("plan", "examples/planetary.json", "--threads", "1",
                  "--time-limit", "10", "-o", out)
    assert printed.returncode == 0, printed.stderr
    r = catlas.plan(planetary, threads=1, time_limit=10)
    expected = read_json(out)
    # The CLI's plan file says what made it; catlas.plan does not yet.
    provenance = expected["statistics"].pop("provenance")
    assert provenance["command"] == "plan"
    assert provenance["settings"]["threads"] == {"value": 1,
                                                 "source": "option"}
    assert without_timings(r.plan.to_dict()) == without_timings(expected)
    assert f"satisfaction: {r.satisfaction:g}" in printed.stdout


STUCK = {
    "name": "stuck",
    "environment": {"states": [{"id": "a"}, {"id": "b", "labels": ["goal"]}],
                    "edges": [{"from": "a", "to": "b", "weight": 1}]},
    "resources": [],
    "classes": [{"name": "A", "capabilities": ["x"], "capacity": 0}],
    "robots": [{"class": "A", "start": "a"}],
    "truth": {},
    "specification": "F[0,3] T(0, goal, {(x,1)})",
}


def test_no_plan_when_the_model_is_infeasible():
    # The robot reaches b at 1 and cannot move or wait there: no walk of
    # length K = 3 exists, so the round has no plan.
    sc = catlas.Scenario.from_json(json.dumps(STUCK))
    r = catlas.plan(sc, stocks="truth", heuristic=False)
    assert r.status == "infeasible"
    assert r.plan is None and r.satisfaction is None and not r


def test_plan_file_round_trip(oracle, tmp_path):
    plan = oracle.plan
    text = plan.to_json()
    assert text.endswith("}\n")
    again = catlas.Plan.from_json(text)
    assert again == plan and again.to_json() == text
    assert catlas.Plan.from_dict(plan.to_dict()) == plan
    assert pickle.loads(pickle.dumps(plan)) == plan
    plan.save(tmp_path / "p.json")
    assert (tmp_path / "p.json").read_text() == text
    assert catlas.Plan.load(tmp_path / "p.json") == plan
    assert plan.stocks == {
        h: {q: a for q, a in stocks.items()}
        for h, stocks in read_json(tmp_path / "p.json")["stocks"].items()}
    assert plan != catlas.Plan.from_json(text.replace('"optimal"', '"x"'))


def test_plan_file_errors_have_ids_and_locations():
    with pytest.raises(catlas.InputError) as e:
        catlas.Plan.from_json('{"horizon": 3,\n "robots": [}', "p.json")
    assert e.value.id == "plan.json_syntax"
    assert (e.value.file, e.value.line) == ("p.json", 2)
    with pytest.raises(catlas.InputError) as e:
        catlas.Plan.from_dict({"horizon": 3, "robots": [], "colour": 1})
    assert e.value.id == "plan.unknown_key"
    assert e.value.json_path == "/colour"
    with pytest.raises(catlas.InputError) as e:
        catlas.Plan.from_dict({"horizon": 3, "robots": [{"id": object()}]})
    assert e.value.id == "python.json"
    assert e.value.json_path == "/robots/0/id"


def test_stocks_argument_forms_give_the_same_plan(tiny_carry, tmp_path):
    truth = tiny_carry.truth
    by_name = {h: {q: float(truth[i, j])
                   for j, q in enumerate(tiny_carry.states) if truth[i, j]}
               for i, h in enumerate(tiny_carry.resources)}
    (tmp_path / "stocks.json").write_text(__import__("json").dumps(by_name))
    reference = catlas.plan(tiny_carry, stocks="truth").plan.to_dict()
    for stocks in (truth, truth.tolist(), by_name, tmp_path / "stocks.json",
                   str(tmp_path / "stocks.json")):
        got = without_timings(
            catlas.plan(tiny_carry, stocks=stocks).plan.to_dict())
        want = without_timings(dict(reference))
        differ = {k: (got["statistics"].get(k), want["statistics"].get(k))
                  for k in set(got["statistics"]) | set(want["statistics"])
                  if got["statistics"].get(k) != want["statistics"].get(k)}
        assert not differ, f"{type(stocks).__name__}: statistics {differ}"
        assert got == want
    zero = catlas.plan(tiny_carry, stocks="zero")
    assert zero.satisfaction < 1 and zero.plan.stocks == {}


def test_until_cases_split_the_round_and_keep_its_optimum():
    sc = catlas.Scenario.load(
        source("tests/data/until/until-yellow-green.json"))
    split = catlas.plan(sc, threads=1)
    whole = catlas.plan(sc, threads=1, until_cases=False)
    assert split.status == whole.status == "optimal"
    assert split.satisfaction == pytest.approx(whole.satisfaction, abs=1e-6)
    cases = split.plan.statistics["until_cases"]
    assert cases["interval"] == [5, 15]
    assert cases["solved"] + cases["pruned"] == 11 and cases["cut"] == 0
    assert "until_cases" not in whole.plan.statistics
    assert split.options["until_cases"] is True
    assert whole.options["until_cases"] is False
    with pytest.raises(catlas.InputError, match="expected True or False"):
        catlas.plan(sc, until_cases="no")


def test_bad_stocks_and_omega_arguments(tiny_carry):
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, stocks=np.zeros((4, 2)))
    assert e.value.id == "stocks.shape" and e.value.file == "<stocks>"
    bad = tiny_carry.truth
    bad[1, 2] = -1
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, stocks=bad)
    assert e.value.id == "stocks.negative"
    assert e.value.location == "<stocks> /fuel/q3"
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, stocks={"fuel": {"q99": 1}})
    assert e.value.id == "stocks.unknown_state"
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, stocks=3)
    assert e.value.id == "stocks.type" and "found int" in e.value.message
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, stocks="no-such-file.json")
    assert e.value.id == "io.read"
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, omega=np.ones(3))
    assert e.value.id == "omega.shape"
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, omega=np.zeros(4))
    assert e.value.id == "omega.zero"
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, omega={"q1": -1})
    assert e.value.id == "omega.type" and e.value.json_path == "/q1"
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, alpha=-1)
    assert e.value.id == "python.argument" and e.value.file == "<alpha>"
    with pytest.raises(catlas.InputError) as e:
        catlas.plan(tiny_carry, time_limit=float("nan"))
    assert e.value.file == "<time_limit>"
    with pytest.raises(TypeError):
        catlas.plan(tiny_carry, "truth")  # stocks is keyword-only


def test_omega_steers_the_exploration(planetary):
    # Nothing to claim (stocks zero): the robots go where omega puts the
    # weight, a dict or an array.
    def visited(result):
        return {step for robot in result.plan.robots
                for step in robot["timeline"] if isinstance(step, str)}
    one = catlas.plan(planetary, stocks="zero", alpha=1,
                      exploration_weight=1, omega={"q80": 1})
    assert one.exploration == pytest.approx(1) and "q80" in visited(one)
    weights = np.zeros(len(planetary.states))
    weights[[planetary.states.index("q75"), planetary.states.index("q144")]] = 5
    two = catlas.plan(planetary, stocks="zero", alpha=1,
                      exploration_weight=1, omega=weights)
    assert two.exploration == pytest.approx(1)
    assert {"q75", "q144"} <= visited(two)
    assert "q80" not in visited(two)


CHECK_CASES = [
    ("examples/tiny-line.json", "tests/cli/data/plan-tiny-line.json",
     "truth"),
    ("examples/tiny-line.json", "tests/cli/data/plan-tiny-line-no-edge.json",
     "truth"),
    ("examples/tiny-carry.json", "tests/cli/data/plan-tiny-carry.json",
     "plan"),
    ("examples/tiny-carry.json",
     "tests/cli/data/plan-tiny-carry-wrong-stocks.json", "plan"),
    ("examples/tiny-carry.json",
     "tests/cli/data/plan-tiny-carry-wrong-stocks.json", "truth"),
]


@pytest.mark.parametrize("scenario,plan,stocks", CHECK_CASES)
def test_check_agrees_with_the_cli(scenario, plan, stocks, cli):
    printed = cli("check", scenario, plan, "--stocks", stocks)
    lines = printed.stdout.splitlines()
    sc = catlas.Scenario.load(source(scenario))
    report = catlas.check(sc, catlas.Plan.load(source(plan)), stocks=stocks)
    assert printed.returncode == (0 if report.feasible else 1)
    assert [f"violation: {v}" for v in report.violations] == [
        line for line in lines if line.startswith("violation: ")]
    assert f"feasible: {'yes' if report.feasible else 'no'}" in lines
    assert f"satisfied: {'yes' if report.satisfied else 'no'}" in lines
    [satisfaction] = [float(line.split(": ")[1]) for line in lines
                      if line.startswith("satisfaction: ")]
    assert report.satisfaction == pytest.approx(satisfaction, rel=1e-9,
                                                abs=1e-12)


def test_check_reports_violations_and_takes_stocks(tiny_carry, tiny_line):
    report = catlas.check(
        tiny_line, source("tests/cli/data/plan-tiny-line-no-edge.json"))
    assert not report.feasible and report.violations
    v = report.violations[0]
    assert v.id.startswith("monitor.") and v.message and str(v)
    plan = catlas.Plan.load(source("tests/cli/data/plan-tiny-carry.json"))
    on_plan = catlas.check(tiny_carry, plan, stocks="plan")
    on_zero = catlas.check(tiny_carry, plan, stocks="zero")
    assert on_plan.feasible and not on_zero.feasible
    assert on_plan.stocks.shape == (tiny_carry.horizon + 1, 2, 4)
    assert on_plan.stocks.dtype == np.float64
    assert len(on_plan.claim_credit) == len(plan.claims)
    with pytest.raises(catlas.InputError) as e:
        catlas.check(tiny_line, source("tests/cli/data/plan-bad.json"))
    assert e.value.id.startswith("plan.")


def test_check_bad_plan_ids_match_the_cli(cli, monkeypatch):
    monkeypatch.chdir(SOURCE_DIR)
    printed = cli("check", "examples/tiny-line.json",
                  "tests/cli/data/plan-bad.json")
    sc = catlas.Scenario.load("examples/tiny-line.json")
    with pytest.raises(catlas.InputError) as e:
        catlas.check(sc, "tests/cli/data/plan-bad.json")
    got = []
    for d in e.value.diagnostics:
        got.extend(("catlas: error: " + str(d)).splitlines())
    assert got == printed.stderr.splitlines()


def test_render_equals_the_cli_svg(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(SOURCE_DIR)
    out = tmp_path / "map.svg"
    printed = cli("render", "examples/tiny-carry.json",
                  "tests/cli/data/plan-tiny-carry.json", "-o", out)
    assert printed.returncode == 0, printed.stderr
    sc = catlas.Scenario.load("examples/tiny-carry.json")
    svg = catlas.render(sc, plan="tests/cli/data/plan-tiny-carry.json")
    assert svg == out.read_text()
    printed = cli("render", "examples/tiny-carry.json", "--stocks", "none",
                  "--title", "T", "-o", out)
    assert catlas.render(sc, stocks=None, title="T") == out.read_text()


def test_render_layers(planetary, oracle):
    svg = catlas.render(planetary, plan=oracle.plan)
    assert svg.startswith("<?xml") and svg.rstrip().endswith("</svg>")
    robots = re.findall(r'class="robot" data-robot="([^"]+)"', svg)
    assert robots == planetary.robots
    shaded = catlas.render(planetary, omega=np.arange(97.0) + 1)
    assert shaded.count('class="omega"') > 0
    assert catlas.render(planetary).count('class="omega"') == 0
    with pytest.raises(catlas.InputError) as e:
        catlas.render(planetary, plan=oracle.plan, result={"iterations": []})
    assert e.value.id == "python.argument"


def test_render_html_and_frames_equal_the_cli(cli, tmp_path, monkeypatch,
                                            tiny_carry):
    monkeypatch.chdir(SOURCE_DIR)
    plan = "tests/cli/data/plan-tiny-carry.json"
    for extra, kwargs, name in (
            (["--stocks", "plan"], {"stocks": "plan", "html": True},
             "view.html"),
            (["--stocks", "plan", "--time", "2"], {"stocks": "plan", "time": 2},
             "frame.svg")):
        out = tmp_path / name
        printed = cli("render", "examples/tiny-carry.json", plan, *extra,
                      "-o", out)
        assert printed.returncode == 0, printed.stderr
        assert catlas.render(tiny_carry, plan=plan, **kwargs) == \
            out.read_text(encoding="utf-8")
    frame = catlas.render(tiny_carry, plan=plan, stocks="plan", time=2)
    assert re.findall(r'<circle class="robot" data-robot="([^"]+)"', frame) \
        == ["carrier.1", "scout.1"]
    for kwargs in ({"html": True}, {"time": 1},
                   {"plan": plan, "html": True, "time": 1},
                   {"plan": plan, "html": True, "stocks": None},
                   {"plan": plan, "time": 99}):
        with pytest.raises(catlas.InputError):
            catlas.render(tiny_carry, **kwargs)


def test_the_gil_is_released_while_planning(planetary):
    """Another Python thread runs while catlas plans: with the GIL held it
    could not count during the call. (A long switch interval: the counter
    does not get the GIL between reading `before` and the call. The round
    on the truth takes about 0.1 s; the round on zero stocks is proven by
    its start in 4 ms, too short a window for the counter on a loaded
    machine.)"""
    import sys
    import threading
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1
    interval = sys.getswitchinterval()
    sys.setswitchinterval(0.05)
    thread = threading.Thread(target=counter)
    thread.start()
    try:
        before = count[0]
        r = catlas.plan(planetary, stocks="truth", alpha=1,
                        exploration_weight=1, time_limit=10)
        during = count[0] - before
    finally:
        stop.set()
        thread.join()
        sys.setswitchinterval(interval)
    assert r.plan is not None
    assert during > 1000, during
