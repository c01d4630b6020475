"""Bad values that pass a first check but broke something deeper: each ends
in a located catlas.InputError (or a result), never a crash of the
interpreter."""
import json

import numpy as np
import pytest

import catlas
from conftest import source


def nested(depth):
    """[[...[]...]], `depth` lists deep."""
    value = []
    for _ in range(depth):
        value = [value]
    return value


def cyclic():
    value = {"a": 1}
    value["self"] = value
    return value


def scenario_dict():
    with open(source("examples/tiny-carry.json"), encoding="utf-8") as f:
        return json.load(f)


def assert_located(error, id_, file, path_prefix=""):
    assert error.id == id_
    assert error.file == file
    assert error.json_path.startswith(path_prefix)
    assert str(error).startswith(file)


# Every entry point that converts a Python value to JSON: a cycle or a
# nesting deeper than the JSON reader's limit (100) overflowed the C stack
# (SIGSEGV) before.
def entry_points(tiny_carry, plan):
    def executor_returning(executed):
        return lambda p, belief: {"executed": executed, "observations": []}

    return {
        "scenario": ("<string>", "/extra",
                     lambda v: catlas.Scenario.from_json(
                         dict(scenario_dict(), extra=v))),
        "plan": ("<plan>", "/stocks",
                 lambda v: catlas.Plan.from_dict(
                     dict(plan.to_dict(), stocks=v))),
        "stocks": ("<stocks>", "/box",
                   lambda v: catlas.plan(tiny_carry, stocks={"box": v})),
        "omega": ("<omega>", "/q1",
                  lambda v: catlas.plan(tiny_carry, omega={"q1": v})),
        "with_truth": ("<stocks>", "/box",
                       lambda v: tiny_carry.with_truth({"box": v})),
        "executor": ("<executor>", "/executed/stocks",
                     lambda v: catlas.run(
                         tiny_carry, max_iterations=1, repair=False,
                         executor=executor_returning(
                             dict(plan.to_dict(), stocks=v)))),
        "render": ("<result>", "/iterations",
                   lambda v: catlas.render(tiny_carry,
                                           result={"iterations": v})),
    }


@pytest.mark.parametrize("name", ["scenario", "plan", "stocks", "omega",
                                  "with_truth", "executor", "render"])
def test_deep_and_cyclic_values_are_refused(tiny_carry, name):
    plan = catlas.plan(tiny_carry).plan
    file, prefix, call = entry_points(tiny_carry, plan)[name]
    with pytest.raises(catlas.InputError) as e:
        call(nested(100000))
    assert_located(e.value, "limit.json_depth", file, prefix)
    assert "limit of 100 levels" in e.value.message
    with pytest.raises(catlas.InputError) as e:
        call(cyclic())
    assert_located(e.value, "python.json", file, prefix)
    assert "cycle" in e.value.message
    # A list held twice (no cycle) is fine for the conversion.
    shared = [1]
    with pytest.raises(catlas.InputError) as e:
        call({"x": shared, "y": shared})
    assert e.value.id != "python.json"


def test_nesting_at_the_limit_is_converted(tiny_carry):
    # 100 levels in all (the scenario object is the first): converted, and
    # the scenario reader reports the bad value at its path.
    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.from_json(dict(scenario_dict(), name=nested(98)))
    assert e.value.id == "scenario.type" and e.value.json_path == "/name"
    with pytest.raises(catlas.InputError) as e:
        catlas.Scenario.from_json(dict(scenario_dict(), name=nested(99)))
    assert e.value.id == "limit.json_depth"


def test_plan_arguments_have_the_cli_ranges(tiny_carry):
    # Each passed the old check (>= 0, finite, or an int) and reached CBC:
    # travel_penalty=1e300 tripped Clp's assertion (SIGABRT), threads=2**40
    # raised pybind11's TypeError, time_limit=1e300 gave a wrong round.
    for kwargs in [dict(travel_penalty=1e300), dict(travel_penalty=1e10),
                   dict(alpha=1e300), dict(exploration_weight=1e10),
                   dict(gap=1e300), dict(time_limit=0),
                   dict(time_limit=1e300), dict(threads=2**40),
                   dict(threads=1025), dict(threads=0), dict(threads="two"),
                   dict(alpha=True)]:
        (name,) = kwargs
        with pytest.raises(catlas.InputError) as e:
            catlas.plan(tiny_carry, **kwargs)
        assert e.value.id == "python.argument", kwargs
        assert e.value.file == f"<{name}>", kwargs
    for kwargs in [dict(time_limit=0), dict(time_limit=2e9),
                   dict(exploration_weight=1e10), dict(threads=1025)]:
        (name,) = kwargs
        with pytest.raises(catlas.InputError) as e:
            catlas.run(tiny_carry, max_iterations=1, **kwargs)
        assert e.value.file == f"<{name}>", kwargs
    # The largest values the CLI takes are taken here too.
    assert catlas.plan(tiny_carry, travel_penalty=1e9, threads=2).plan
    assert catlas.plan(tiny_carry, time_limit=np.float64(1e9), alpha=1e9)


def test_every_input_error_is_located(tiny_carry, tmp_path):
    plan = catlas.plan(tiny_carry).plan
    calls = {
        "<path>": [lambda: catlas.Scenario.load(b"x.json"),
                   lambda: catlas.Scenario.load(""),
                   lambda: catlas.Plan.load(""),
                   lambda: plan.save("")],
        "<stocks>": [lambda: catlas.plan(tiny_carry, stocks="")],
        "<omega>": [lambda: catlas.plan(tiny_carry, omega="")],
        "<plan>": [lambda: catlas.check(tiny_carry, "")],
        "<result>": [lambda: catlas.render(tiny_carry, result=""),
                     lambda: catlas.render(tiny_carry, result={})],
        "<string>": [lambda: catlas.Scenario.from_json("{}", file=""),
                     lambda: catlas.Plan.from_json("x", file="")],
    }
    for file, fs in calls.items():
        for f in fs:
            with pytest.raises(catlas.InputError) as e:
                f()
            for d in e.value.diagnostics:
                assert d.file == file, str(e.value)
    res = catlas.run(tiny_carry, max_iterations=1)
    for f in [lambda: res.save(""), lambda: res.report("")]:
        with pytest.raises(catlas.InputError) as e:
            f()
        assert e.value.file in ("<path>", "<directory>")


def test_tiny_risk_and_tiny_sigma(tiny_carry):
    # risk=5e-324 passed valid_risk and stopped the interpreter in the
    # quantile's check (1 - eps == 1); a sigma whose square underflows made
    # the belief NaN (0/0) and the round an internal error.
    res = catlas.run(tiny_carry, max_iterations=2, risk=5e-324)
    assert len(res) == 2
    assert np.isfinite(res.stocks).all()
    state = tiny_carry.states.index("q1")

    def exact(plan, belief):
        return {"observations": [
            {"class": "scout", "state": "q1", "resource": "box", "value": 2,
             "sigma": 1e-200}] * 2}
    res = catlas.run(tiny_carry, max_iterations=2, repair=False,
                     executor=exact)
    assert res.belief.mean[0, state] == 2
    assert res.belief.variance[0, state] == 0
    assert np.isfinite(res.belief.mean).all()


def test_executor_states_observed_must_be_whole(tiny_carry):
    # 2.7 was taken as 2 without a word.
    def executor(plan, belief):
        return {"observations": [], "states_observed": 2.7}
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, max_iterations=1, repair=False,
                   executor=executor)
    assert e.value.id == "executor.value"
    assert e.value.location == "<executor> /states_observed"
