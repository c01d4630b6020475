"""Notebooks and parallel use: the pictures of _repr_svg_/_repr_html_, the
progress of run (the CLI's lines, a callable, a tqdm bar), pickle and
deepcopy of every result and the scenario, multiprocessing.Pool.map over
seeds."""
import copy
import io
import multiprocessing
import pickle
import re

import numpy as np
import pytest

import catlas
from conftest import source


def test_pictures_for_notebooks(tiny_carry):
    assert tiny_carry._repr_svg_() == catlas.render(tiny_carry)
    r = catlas.plan(tiny_carry)
    svg = r._repr_svg_()
    assert "<svg" in svg[:100] and svg.count('class="robot"') == 2
    html = r._repr_html_()
    assert "optimal" in html and "satisfaction 1" in html and "<svg" in html
    timeline = r.plan._repr_svg_()
    assert timeline.startswith("<svg") and timeline.endswith("</svg>")
    assert "carrier.1" in timeline and "scout.1" in timeline
    assert timeline.count("<rect") >= len(tiny_carry.robots) * (
        tiny_carry.horizon + 1)
    res = catlas.run(tiny_carry, max_iterations=1)
    assert res._repr_svg_() == catlas.render(tiny_carry, result=res)
    assert res._repr_html_().startswith("<iframe srcdoc=")
    # No plan: the map and the reason.
    stuck = {"environment": {"states": [{"id": "a", "labels": ["home"]},
                                        {"id": "b"}],
                             "edges": [{"from": "a", "to": "b", "weight": 1}]},
             "classes": [{"name": "r", "capabilities": ["x"]}],
             "robots": [{"class": "r", "start": "a"}],
             "specification": "F[0,2] T(1, home, {(x,1)})"}
    with pytest.warns(catlas.ScenarioWarning):
        none = catlas.plan(catlas.Scenario.from_dict(stuck), heuristic=False)
    assert none.plan is None and "<svg" in none._repr_svg_()[:100]
    html = none._repr_html_()
    assert "infeasible" in html and "no walk" in html


def mask_timings(line):
    return re.sub(r"solve \d+\.\ds", "solve Xs", line)


def test_progress_prints_the_cli_lines(planetary, cli, capsys):
    catlas.run(planetary, seed=2, max_iterations=3, threads=1, progress=True)
    printed = capsys.readouterr()
    assert printed.out == ""
    lines = printed.err.splitlines()
    done = cli("run", "examples/planetary.json", "--seed", "2",
               "--max-iterations", "3", "--threads", "1")
    expected = [line for line in done.stdout.splitlines()
                if line.startswith("iter ")]
    assert len(lines) == 3
    assert list(map(mask_timings, lines)) == list(map(mask_timings, expected))


def test_progress_to_a_callable_and_a_tqdm_bar(tiny_carry):
    got = []
    res = catlas.run(tiny_carry, max_iterations=3, progress=got.append)
    assert len(got) == len(res) and got[0].startswith("iter 0  alpha")
    tqdm = pytest.importorskip("tqdm")
    stream = io.StringIO()
    with tqdm.tqdm(file=stream, mininterval=0) as bar:
        res = catlas.run(tiny_carry, max_iterations=3, progress=bar)
        assert bar.n == len(res)
        assert bar.total == 3  # it had none
        assert "planned" in bar.postfix
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, progress=3)
    assert e.value.file == "<progress>"


@pytest.fixture(scope="module")
def results(planetary):
    r = catlas.plan(planetary, stocks="truth")
    res = catlas.run(planetary, seed=3, max_iterations=2, oracle=True)
    return r, res


def test_every_result_pickles_and_deep_copies(planetary, results, tmp_path):
    r, res = results
    report = catlas.check(planetary, r.plan)
    bad = r.plan.to_dict()
    bad["robots"][0]["timeline"][2] = "q999"
    violations = catlas.check(planetary, catlas.Plan.from_dict(bad))
    assert violations.violations
    try:
        catlas.Scenario.load(source("tests/cli/data/bad-several.json"))
    except catlas.InputError as e:
        error = e
    for obj, same in [
            (planetary, lambda a, b: a == b),
            (r.plan, lambda a, b: a == b),
            (r, lambda a, b: (a.plan == b.plan and a.status == b.status and
                              a.options == b.options and
                              a.satisfaction == b.satisfaction and
                              a.check.satisfaction == b.check.satisfaction and
                              a._repr_svg_() == b._repr_svg_())),
            (report, lambda a, b: (a.feasible == b.feasible and
                                   np.array_equal(a.stocks, b.stocks))),
            (violations, lambda a, b: (
                [str(v) for v in a.violations] ==
                [str(v) for v in b.violations])),
            (res, lambda a, b: (
                a.to_json() == b.to_json() and a.plans == b.plans and
                a.executed == b.executed and
                a.oracle_plan == b.oracle_plan and
                np.array_equal(a.omega, b.omega) and
                np.array_equal(a.belief.variance, b.belief.variance) and
                a.stop_reason == b.stop_reason and len(a) == len(b))),
            (res.belief, lambda a, b: np.array_equal(a.mean, b.mean)),
            (error, lambda a, b: (
                str(a) == str(b) and a.id == b.id and
                [d.location for d in a.diagnostics] ==
                [d.location for d in b.diagnostics]))]:
        for copied in [pickle.loads(pickle.dumps(obj)), copy.deepcopy(obj)]:
            assert type(copied) is type(obj)
            assert same(copied, obj), type(obj)
    # The reports of a copy are the same files.
    res.report(tmp_path / "a")
    pickle.loads(pickle.dumps(res)).report(tmp_path / "b")
    assert (tmp_path / "a" / "index.html").read_text() == \
        (tmp_path / "b" / "index.html").read_text()


def test_a_random_source_pickles_where_it_is(tiny_carry):
    plan = catlas.plan(tiny_carry).plan
    rng = catlas.Random(5)
    catlas.simulate(tiny_carry, plan, rng)  # draws: the state moves on
    twin = pickle.loads(pickle.dumps(rng))
    a = catlas.simulate(tiny_carry, plan, rng)["observations"]
    b = catlas.simulate(tiny_carry, plan, twin)["observations"]
    fresh = catlas.simulate(tiny_carry, plan, 5)["observations"]
    assert a == b and a != fresh


def run_one(scenario, seed):
    # One solver thread: CBC with several threads may break ties otherwise.
    return catlas.run(scenario, seed=seed, max_iterations=2, threads=1)


def test_pool_map_over_seeds(planetary):
    seeds = [1, 2, 3]
    with multiprocessing.Pool(2) as pool:
        parallel = pool.starmap(run_one, [(planetary, s) for s in seeds])
    for seed, result in zip(seeds, parallel):
        assert isinstance(result, catlas.RunResult) and result.seed == seed
        assert result.to_dict(timings=False) == \
            run_one(planetary, seed).to_dict(timings=False)
