"""Resource dynamics between iterations (the scenario's "dynamics"): the
Scenario's accessors, catlas.run with the truth carried over, and a user's
executor, which cannot carry it."""
import warnings

import numpy as np
import pytest

import catlas
from conftest import read_json, source

TIMINGS = ("solve_seconds", "build_seconds")


@pytest.fixture(scope="module")
def dynamic():
    return catlas.Scenario.load(source("examples/planetary-dynamics.json"))


def test_dynamics_accessor_and_truth(dynamic, planetary):
    d = dynamic.dynamics
    assert d["reset"] is False
    assert d["production"].shape == (2, 97)
    q9 = dynamic.states.index("q9")
    q80 = dynamic.states.index("q80")
    assert d["production"][0, q9] == 4 and d["production"][1, q80] == 4
    assert d["production"].sum() == 16
    assert d["process_variance"] == [0.5, 0.5]
    # The truth accessor is the truth of the first iteration, as before.
    assert np.array_equal(dynamic.truth, planetary.truth)
    # A copy with another truth keeps the dynamics.
    other = dynamic.with_truth("zero")
    assert other.dynamics["reset"] is False
    assert other.dynamics["production"].sum() == 16
    plain = planetary.dynamics
    assert plain["reset"] is True
    assert plain["production"].sum() == 0
    assert plain["process_variance"] == [0, 0]


def test_run_carries_the_truth_like_the_cli(dynamic, cli, tmp_path):
    # Repair (on by default) handles stocks that carry over: no warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        catlas.run(dynamic, seed=1, max_iterations=1)
    res = catlas.run(dynamic, seed=1, max_iterations=3, repair=False)
    totals = [it["truth_total"] for it in res.iterations]
    assert totals[0] == {"h1": 50, "h2": 50}
    assert totals[1] == {"h1": 58, "h2": 58}  # nothing consumed, 8 produced
    assert totals[2]["h1"] < 58
    assert res.to_dict()["converged"] is False
    out = tmp_path / "result.json"
    printed = cli("run", "examples/planetary-dynamics.json", "--seed", "1",
                  "--max-iterations", "3", "--quiet", "--repair", "off",
                  "-o", out)
    assert printed.returncode == 0, printed.stderr
    expected = read_json(out)["iterations"]
    strip = lambda rs: [{k: v for k, v in r.items() if k not in TIMINGS}
                        for r in rs]
    assert strip(res.iterations) == strip(expected)


def test_a_user_executor_must_report_what_is_left(dynamic):
    def team(plan, belief):
        return {"executed": plan, "observations": []}
    with pytest.raises(catlas.InputError) as e:
        catlas.run(dynamic, seed=1, max_iterations=2, executor=team)
    assert e.value.id == "loop.dynamics"

    def bad(plan, belief):
        return {"executed": plan, "observations": [], "left": "truth"}
    with pytest.raises(catlas.InputError) as e:
        catlas.run(dynamic, seed=1, max_iterations=1, executor=bad)
    assert e.value.id == "executor.type"


def test_an_executor_on_its_own_world_is_the_built_in_run(dynamic):
    """simulate on a scenario without reset also returns 'left'; an executor
    that keeps its world (left + production, like the loop) is the default
    run, iteration by iteration."""
    production = dynamic.dynamics["production"]
    rng = catlas.Random(1)
    world = {"scenario": dynamic}

    def team(plan, belief):
        out = catlas.simulate(world["scenario"], plan, rng)
        assert out["left"].shape == (2, 97)
        assert (out["left"] >= 0).all()
        world["scenario"] = dynamic.with_truth(out["left"] + production)
        return out
    mine = catlas.run(dynamic, seed=1, max_iterations=3, executor=team)
    built_in = catlas.run(dynamic, seed=1, max_iterations=3, repair=False)
    strip = lambda rs: [{k: v for k, v in r.items() if k not in TIMINGS}
                        for r in rs]
    assert strip(mine.iterations) == strip(built_in.iterations)
    # A scenario whose truth resets gets no 'left' (as before).
    plan = built_in.plans[1]
    planetary = catlas.Scenario.load(source("examples/planetary.json"))
    assert "left" not in catlas.simulate(planetary, plan, 1)
