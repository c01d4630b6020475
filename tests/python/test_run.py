"""catlas.run (the iterative loop) and catlas.simulate: equality with
`catlas run`, custom executors, on_iteration, KeyboardInterrupt, the result
and its arrays."""
import os
import re
import signal
import threading

import numpy as np
import pytest

import catlas
from conftest import SOURCE_DIR, read_json, source

TIMINGS = ("solve_seconds", "build_seconds")


def without_timings(records):
    return [{k: v for k, v in r.items() if k not in TIMINGS} for r in records]


@pytest.fixture(scope="module")
def case_study_run(planetary):
    """The case study, seed 1, four iterations and the oracle round."""
    return catlas.run(planetary, seed=1, max_iterations=4, oracle=True,
                      repair=False)


def test_run_equals_the_cli_run(case_study_run, cli, tmp_path):
    out = tmp_path / "result.json"
    printed = cli("run", "examples/planetary.json", "--seed", "1",
                  "--max-iterations", "4", "--oracle", "--quiet",
                  "--repair", "off", "-o", out)
    assert printed.returncode == 0, printed.stderr
    expected = read_json(out)
    got = case_study_run.to_dict()
    assert without_timings(got["iterations"]) == without_timings(
        expected["iterations"])
    assert len(got["iterations"]) == 4
    del got["iterations"], expected["iterations"]
    # The CLI's result file says what made it; catlas.run does not yet.
    provenance = expected.pop("provenance")
    assert provenance["settings"]["repair"] == {"value": False,
                                                "source": "option"}
    assert got == expected  # scenario, seed, converged, interrupted, oracle
    assert case_study_run.iterations == case_study_run.to_dict()["iterations"]
    # The result file without timings is what to_json(timings=False) writes.
    assert "solve_seconds" not in case_study_run.to_json(timings=False)


def test_run_result_of_the_case_study(case_study_run, planetary):
    res = case_study_run
    its = res.iterations
    assert [it["iteration"] for it in its] == [0, 1, 2, 3]
    assert its[0]["satisfaction_planned"] == 0  # nothing known at first
    assert its[3]["satisfaction_planned"] == pytest.approx(1)
    assert its[0]["alpha"] == 1 and its[1]["alpha"] == pytest.approx(0.8)
    assert set(its[0]["estimation_error"]) == {"h1", "h2"}
    errors = [it["estimation_error"]["h1"] for it in its]
    assert errors == sorted(errors, reverse=True)  # the belief improves
    assert res.stop_reason == "max_iterations"
    assert not res.converged and not res.interrupted and len(res) == 4
    assert res.oracle_satisfaction == 1.0
    assert isinstance(res.oracle_plan, catlas.Plan)
    assert res.seed == 1
    H, Q = 2, len(planetary.states)
    assert res.stocks.shape == (4, H, Q) and res.stocks.dtype == np.float64
    assert res.omega.shape == (4, Q) and res.omega.dtype == np.float64
    assert np.allclose(res.omega.sum(axis=1), 1)
    assert np.all(res.stocks[0] == 0)  # the prior mean is 0
    assert res.belief.mean.shape == (H, Q)
    assert res.belief.variance.shape == (H, Q)
    assert res.belief.omega.shape == (Q,)
    assert res.belief.mean.dtype == np.float64
    assert len(res.plans) == 4 and all(isinstance(p, catlas.Plan)
                                       for p in res.plans)
    assert [p.status for p in res.executed] == ["executed"] * 4
    # Each round's plan relies on the stocks that round planned on.
    last = res.plans[3].stocks
    q = planetary.states.index(next(iter(last["h1"])))
    assert res.stocks[3, 0, q] == pytest.approx(next(iter(
        last["h1"].values())))


def test_python_simulator_executor_equals_the_built_in_one(planetary,
                                                           case_study_run):
    """The executor path (Python callable, catlas.simulate with the same
    seeded generator) gives the same records as the built-in simulator."""
    rng = catlas.Random(1)
    calls = []

    def executor(plan, belief):
        calls.append(belief)
        return catlas.simulate(planetary, plan, rng)

    res = catlas.run(planetary, seed=1, max_iterations=4, executor=executor)
    assert len(calls) == 4
    assert without_timings(res.iterations) == without_timings(
        case_study_run.iterations)
    assert np.array_equal(res.belief.mean, case_study_run.belief.mean)
    # The executor saw the belief each round planned on.
    assert np.all(calls[0].mean == 0) and np.all(calls[0].variance == 3)
    assert np.array_equal(np.maximum(calls[2].mean, 0),
                          case_study_run.stocks[2])
    assert np.array_equal(calls[3].omega, case_study_run.omega[3])


def test_custom_executor_is_called_once_per_iteration_and_its_observations_reach_the_belief(tiny_carry):  # noqa: E501
    sc = tiny_carry
    fuel, q2 = sc.resources.index("fuel"), sc.states.index("q2")
    seen = []

    def executor(plan, belief):
        i = len(seen)
        seen.append((plan, belief))
        return {"executed": plan,
                "observations": [{"class": "scout", "state": "q2",
                                  "resource": "fuel", "value": 7.0 + i,
                                  "sigma": 0.0},
                                 {"class": "scout", "state": "q3",
                                  "resource": "box", "value": 1.0}]}

    res = catlas.run(sc, seed=3, max_iterations=3, executor=executor)
    assert len(seen) == len(res.iterations) == 3
    assert seen[0][1].mean[fuel, q2] == 0
    assert seen[0][1].variance[fuel, q2] == 3
    for i in (1, 2):
        assert seen[i][1].mean[fuel, q2] == 7.0 + i - 1
        assert seen[i][1].variance[fuel, q2] == 0
    assert res.belief.mean[fuel, q2] == 9.0
    # No sigma given: the class's sensor noise (scout: box 0.3), so the
    # variance at q3 shrinks but stays positive.
    box, q3 = sc.resources.index("box"), sc.states.index("q3")
    assert 0 < res.belief.variance[box, q3] < 3
    # The planner used what was observed: the round after the first plans
    # on 7 units of fuel at q2.
    assert res.stocks[1, fuel, q2] == 7.0
    for i, it in enumerate(res.iterations):
        assert it["states_observed"] == 2
        # The plan executed as planned: the monitor's J_sat on its stocks.
        assert it["satisfaction_executed"] == pytest.approx(
            it["satisfaction_planned"])
        assert res.executed[i] == seen[i][0]


def test_executor_may_report_satisfaction_and_a_changed_plan(tiny_carry):
    def executor(plan, belief):
        executed = plan.to_dict()
        executed["status"] = "on the robots"
        return {"executed": executed, "observations": (),
                "satisfaction": 0.25, "states_observed": 0}

    res = catlas.run(tiny_carry, max_iterations=2, executor=executor)
    assert [it["satisfaction_executed"] for it in res.iterations] == [0.25,
                                                                     0.25]
    assert res.executed[0].status == "on the robots"
    assert res.iterations[0]["states_observed"] == 0


@pytest.mark.parametrize("returned,error_id,path", [
    (None, "executor.type", ""),
    ({"observations": [], "colour": 1}, "executor.unknown_key", "/colour"),
    ({"executed": None}, "executor.missing_key", ""),
    ({"observations": 3}, "executor.type", "/observations"),
    ({"observations": [{"class": "scout", "state": "q9", "resource": "box",
                        "value": 1}]},
     "executor.unknown_state", "/observations/0/state"),
    ({"observations": [{"class": "x", "state": "q1", "resource": "box",
                        "value": 1}]},
     "executor.unknown_class", "/observations/0/class"),
    ({"observations": [{"class": "scout", "state": "q1", "resource": "ore",
                        "value": 1}]},
     "executor.unknown_resource", "/observations/0/resource"),
    ({"observations": [{"class": "scout", "state": "q1", "resource": "box",
                        "value": 1, "sigma": -1}]},
     "executor.value", "/observations/0/sigma"),
    ({"observations": [{"class": "scout", "state": "q1", "resource": "box",
                        "value": float("nan")}]},
     "executor.value", "/observations/0/value"),
    ({"observations": [{"class": "scout", "state": "q1", "resource": "box"}]},
     "executor.missing_key", "/observations/0"),
    ({"observations": [], "satisfaction": 2}, "executor.value",
     "/satisfaction"),
    ({"observations": [], "executed": "plan.json"}, "executor.type",
     "/executed"),
])
def test_bad_executor_results_name_the_entry(tiny_carry, returned, error_id,
                                             path):
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, max_iterations=2,
                   executor=lambda plan, belief: returned)
    assert e.value.id == error_id
    assert e.value.file == "<executor>"
    assert e.value.json_path == path


def test_an_executed_plan_that_cannot_have_happened_is_refused(tiny_carry):
    def executor(plan, belief):
        executed = plan.to_dict()
        executed["robots"][0]["timeline"][1] = "q4"  # no edge q1 -> q4
        return {"executed": executed, "observations": []}
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, max_iterations=1, executor=executor)
    assert e.value.id.startswith("monitor.")
    assert e.value.location == "<executor> /executed"


def test_executor_exceptions_propagate(tiny_carry):
    class RobotFell(Exception):
        pass

    def executor(plan, belief):
        raise RobotFell("robot 2 fell over")
    with pytest.raises(RobotFell, match="robot 2 fell over"):
        catlas.run(tiny_carry, max_iterations=2, executor=executor)
    # Nothing is left behind: the next run works.
    assert len(catlas.run(tiny_carry, max_iterations=1)) == 1


def test_on_iteration_sees_every_record_and_stops_on_false(tiny_carry):
    seen = []
    res = catlas.run(tiny_carry, seed=5, max_iterations=3,
                     on_iteration=seen.append)
    assert seen == res.iterations and len(seen) == 3
    stopped = catlas.run(tiny_carry, seed=5, max_iterations=3,
                         on_iteration=lambda record: record["iteration"] < 1)
    assert len(stopped) == 2
    assert stopped.stop_reason == "stopped" and stopped.interrupted
    assert without_timings(stopped.iterations) == without_timings(
        res.iterations[:2])
    with pytest.raises(ZeroDivisionError):
        catlas.run(tiny_carry, max_iterations=3,
                   on_iteration=lambda record: 1 / 0)


def test_keyboard_interrupt_from_on_iteration_stops_after_it(tiny_carry):
    def on_iteration(record):
        if record["iteration"] == 1:
            os.kill(os.getpid(), signal.SIGINT)
    with pytest.raises(KeyboardInterrupt) as e:
        catlas.run(tiny_carry, seed=5, max_iterations=5,
                   on_iteration=on_iteration)
    partial = e.value.result
    assert isinstance(partial, catlas.RunResult)
    assert len(partial) == 2
    assert partial.interrupted and partial.stop_reason == "interrupted"
    assert partial.to_dict()["interrupted"] is True
    # Ctrl-C again works as usual afterwards (Python's handler is in place).
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_keyboard_interrupt_during_the_solves_stops_after_the_iteration(
        planetary):
    """Ctrl-C from a timer while the loop runs (mostly in CBC, the GIL
    released): the current iteration completes, then KeyboardInterrupt, with
    the iterations done, equal to those of an uninterrupted run."""
    timer = threading.Timer(0.25, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            catlas.run(planetary, seed=1, max_iterations=10)
    finally:
        timer.cancel()
    partial = e.value.result
    assert 1 <= len(partial) < 6  # the full run takes six iterations
    reference = catlas.run(planetary, seed=1, max_iterations=len(partial))
    assert without_timings(partial.iterations) == without_timings(
        reference.iterations)


def test_run_arguments(tiny_carry):
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, seed=-1)
    assert e.value.id == "python.argument" and e.value.file == "<seed>"
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, executor=3)
    assert e.value.file == "<executor>"
    with pytest.raises(catlas.InputError):
        catlas.run(tiny_carry, time_limit=-1)
    res = catlas.run(tiny_carry, max_iterations=0)
    assert len(res) == 0 and res.stocks.shape == (0, 2, 4)
    # The seed defaults to the scenario's.
    assert catlas.run(tiny_carry, max_iterations=1).seed == \
        tiny_carry.settings["loop"]["seed"]


def test_simulate(planetary, case_study_run):
    plan = case_study_run.plans[3]
    a = catlas.simulate(planetary, plan, catlas.Random(7))
    b = catlas.simulate(planetary, plan, 7)
    assert set(a) == {"executed", "satisfaction", "observations",
                      "states_observed"}
    assert a["observations"] == b["observations"]  # same seed, same noise
    assert a["executed"] == b["executed"]
    assert a["executed"].status == "executed"
    assert 0 <= a["satisfaction"] <= 1
    obs = a["observations"][0]
    assert set(obs) == {"class", "state", "resource", "value", "sigma"}
    assert a["states_observed"] == len({o["state"] for o in a["observations"]})
    assert catlas.simulate(planetary, plan, 8)["observations"] != \
        a["observations"]
    # Against another truth: nothing to pick up, nothing observed but zeros.
    empty = planetary.with_truth("zero")
    c = catlas.simulate(empty, plan, 7)
    assert all(o["value"] == 0 for o in c["observations"])
    assert c["satisfaction"] < a["satisfaction"]


def test_simulate_refuses_a_plan_that_cannot_be_executed(tiny_line):
    with pytest.raises(catlas.InputError) as e:
        catlas.simulate(tiny_line,
                        source("tests/cli/data/plan-tiny-line-no-edge.json"),
                        1)
    assert e.value.id == "monitor.no_edge"
    with pytest.raises(catlas.InputError):
        catlas.simulate(tiny_line,
                        source("tests/cli/data/plan-tiny-line.json"), -2)


def test_result_files_and_pictures(case_study_run, planetary, cli, tmp_path,
                                   monkeypatch):
    case_study_run.save(tmp_path / "result.json")
    assert read_json(tmp_path / "result.json") == case_study_run.to_dict()
    monkeypatch.chdir(SOURCE_DIR)
    printed = cli("render", "examples/planetary.json",
                  tmp_path / "result.json", "-o", tmp_path / "run.svg")
    assert printed.returncode == 0, printed.stderr
    svg = catlas.render(planetary, result=tmp_path / "result.json")
    assert svg == (tmp_path / "run.svg").read_text()
    assert catlas.render(planetary, result=case_study_run) == svg
    case_study_run.report(tmp_path / "report")
    names = sorted(p.name for p in (tmp_path / "report").iterdir())
    assert "index.html" in names and "run.svg" in names
    assert "map-belief.svg" in names and "plan-3.svg" in names


def test_the_viewer_of_a_run(case_study_run, planetary, tmp_path):
    page = catlas.render(planetary, result=case_study_run, html=True)
    assert page.startswith("<!DOCTYPE html>")
    assert page.count('<select id="iteration">') == 1
    assert len(re.findall(r'<option value="\d+"( selected)?>iteration \d+<',
                          page)) == len(case_study_run)
    case_study_run.report(tmp_path / "report")
    assert (tmp_path / "report" / "viewer.html").read_text(
        encoding="utf-8") == page
    assert '<a href="viewer.html">' in (tmp_path / "report" /
                                         "index.html").read_text()
    # In a notebook: the page in a sandboxed iframe, its text escaped.
    cell = case_study_run._repr_html_()
    assert cell.startswith('<iframe srcdoc="&lt;!DOCTYPE html&gt;')
    assert 'sandbox="allow-scripts"' in cell and "<script" not in cell
    with pytest.raises(catlas.InputError):
        catlas.render(planetary, result=case_study_run.to_dict(), html=True)


def test_integer_and_number_arguments(tiny_carry):
    # numpy integers and floats are numbers; bools, strings and floats
    # where an integer is expected are not.
    res = catlas.run(tiny_carry, seed=np.int64(2), max_iterations=np.int32(1),
                     time_limit=np.float32(5), threads=1)
    assert res.seed == 2 and len(res) == 1
    for kwargs, name in [(dict(seed=True), "<seed>"),
                         (dict(seed="1"), "<seed>"),
                         (dict(max_iterations=1.5), "<max_iterations>"),
                         (dict(threads=0), "<threads>"),
                         (dict(seed=2**70), "<seed>"),
                         (dict(exploration_weight="w"),
                          "<exploration_weight>")]:
        with pytest.raises(catlas.InputError) as e:
            catlas.run(tiny_carry, **kwargs)
        assert e.value.id == "python.argument" and e.value.file == name
    with pytest.raises(catlas.InputError) as e:
        catlas.simulate(tiny_carry, catlas.plan(tiny_carry).plan, "seed")
    assert e.value.file == "<rng>"
    with pytest.raises(TypeError):
        catlas.render(tiny_carry, title=3)


def test_run_with_repair_equals_the_cli(planetary, cli, tmp_path):
    """Repair is on by default, as in catlas run."""
    res = catlas.run(planetary, seed=4, max_iterations=3)
    out = tmp_path / "result.json"
    printed = cli("run", "examples/planetary.json", "--seed", "4",
                  "--max-iterations", "3", "--quiet", "-o", out)
    assert printed.returncode == 0, printed.stderr
    assert without_timings(res.iterations) == without_timings(
        read_json(out)["iterations"])
    assert all("repairs" in it for it in res.iterations)


def test_run_with_risk_equals_the_cli(planetary, cli, tmp_path):
    res = catlas.run(planetary, seed=2, max_iterations=2, risk=0.2)
    out = tmp_path / "result.json"
    printed = cli("run", "examples/planetary.json", "--seed", "2",
                  "--max-iterations", "2", "--quiet", "--risk", "0.2",
                  "-o", out)
    assert printed.returncode == 0, printed.stderr
    assert without_timings(res.iterations) == without_timings(
        read_json(out)["iterations"])
    assert all(it["risk"] == 0.2 for it in res.iterations)
    assert all("repairs" in it for it in res.iterations)


@pytest.mark.parametrize("kwargs, message", [
    ({"risk": 0.5}, "expected a number in [0, 0.5)"),
    ({"risk": "low"}, "expected a number in [0, 0.5)"),
    ({"repair": 1}, "expected True or False"),
])
def test_run_refuses_bad_risk_and_repair(planetary, kwargs, message):
    with pytest.raises(catlas.InputError) as e:
        catlas.run(planetary, max_iterations=1, **kwargs)
    assert message in str(e.value)


def test_a_solver_fault_fails_the_round_not_python(tiny_carry, monkeypatch):
    """A crash inside the solver (the test hook of docs/cbc.md) fails that
    round's solves: plan reports solver_failed with the reason, run goes on
    to the end, and the interpreter lives."""
    monkeypatch.setenv("CATLAS_TEST_SOLVER_FAULT", "abort")
    planned = catlas.plan(tiny_carry, stocks="truth")
    assert planned.status == "solver_failed"
    assert "signal 6" in planned.reason
    assert isinstance(planned.plan, catlas.Plan)  # the round's start
    assert catlas.check(tiny_carry, planned.plan).feasible
    monkeypatch.setenv("CATLAS_TEST_SOLVER_FAULT", "segv@2-")
    res = catlas.run(tiny_carry, seed=0)
    statuses = [it["status"] for it in res.iterations]
    assert len(statuses) == 5 and "solver_failed" in statuses
    assert not res.converged
    monkeypatch.delenv("CATLAS_TEST_SOLVER_FAULT")
    assert catlas.plan(tiny_carry, stocks="truth").status == "optimal"


def test_a_journaled_run_resumes_to_the_same_result(tiny_carry, tmp_path,
                                                    monkeypatch):
    """run(journal=) writes the result after every iteration; a run stopped
    (here: killed outright by the CLI's test hook) resumes with
    run(resume=) to the result of the run never stopped, and the CLI's
    catlas run --resume reads the same journal."""
    full = catlas.run(tiny_carry, seed=3)
    journal = tmp_path / "journal.json"
    stopped = catlas.run(tiny_carry, seed=3, journal=journal,
                         on_iteration=lambda record: record["iteration"] < 1)
    assert stopped.stop_reason == "stopped" and len(stopped) == 2
    saved = read_json(journal)
    assert "resume" in saved and len(saved["iterations"]) == 2
    resumed = catlas.run(tiny_carry, resume=journal)

    def untimed(records):
        out = without_timings(records)
        for r in out:
            r["repairs"] = [{k: v for k, v in x.items()
                             if k != "solve_seconds"}
                            for x in r.get("repairs", [])]
        return out
    assert untimed(resumed.iterations) == untimed(full.iterations)
    assert resumed.converged == full.converged
    with pytest.raises(catlas.InputError, match="leave out seed"):
        catlas.run(tiny_carry, resume=journal, seed=4)
    finished = tmp_path / "finished.json"
    full.save(finished)
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, resume=finished)
    assert e.value.id == "resume.finished"
