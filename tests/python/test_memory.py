"""Repeated calls keep no Python objects alive (tracemalloc counts the
blocks the interpreter allocates). Leaks of C++ memory are LeakSanitizer's
job in the sanitizer build (conftest.py)."""
import gc
import tracemalloc

import pytest

import catlas
from conftest import source


def blocks_kept(work, calls):
    """How many Python memory blocks `calls` calls of `work` keep allocated:
    the smallest growth of three batches after a warm-up batch (caches and
    free lists fill and drain from batch to batch; a leak grows in every
    one)."""
    growth = []
    tracemalloc.start()
    try:
        for _ in range(4):
            gc.collect()
            before = tracemalloc.take_snapshot()
            for _ in range(calls):
                work()
            gc.collect()
            after = tracemalloc.take_snapshot()
            growth.append(sum(s.count_diff
                              for s in after.compare_to(before, "filename")))
    finally:
        tracemalloc.stop()
    return min(growth[1:])


@pytest.fixture(scope="module")
def scenario():
    return catlas.Scenario.load(source("examples/tiny-carry.json"))


def test_plans_checks_and_errors_keep_nothing(scenario):
    plan = catlas.plan(scenario).plan

    def work():
        catlas.check(scenario, plan, stocks="plan")
        catlas.Plan.from_dict(plan.to_dict())
        assert scenario.truth.shape == (2, 4) and plan.robots
        with pytest.raises(catlas.InputError):
            catlas.plan(scenario, stocks={"ore": {"q1": 1}})
        with pytest.raises(catlas.InputError):
            catlas.Plan.from_json("{")
        catlas.render(scenario, plan=plan)
    # A leak of one object per call would keep 100 blocks.
    assert blocks_kept(work, 100) < 50


def test_runs_with_python_callbacks_keep_nothing(scenario):
    def executor(plan, belief):
        assert belief.mean.shape == (2, 4)
        return catlas.simulate(scenario, plan, 1)

    def work():
        res = catlas.run(scenario, max_iterations=1, executor=executor,
                         on_iteration=lambda record: None)
        assert len(res.iterations) == 1 and res.belief.omega.shape == (4,)
        assert res.plans[0].robots and res.stocks.shape == (1, 2, 4)
        with pytest.raises(catlas.InputError):
            catlas.run(scenario, max_iterations=1,
                       executor=lambda plan, belief: {"observations": 1})
    assert blocks_kept(work, 25) < 12
