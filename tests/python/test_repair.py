"""catlas.repair, repair during execution asked for by an executor of one's
own: the same repairs as the built-in repairing run, a repaired plan that
achieves no less than going on with the old one, its records in the run's
records with repair=True, and its errors."""
import pickle

import pytest

import catlas
from conftest import source

TIMINGS = {"solve_seconds", "build_seconds"}


def untimed(records):
    """Iteration records without the wall times (also of their repairs)."""
    out = []
    for record in records:
        r = {k: v for k, v in record.items() if k not in TIMINGS}
        if "repairs" in r:
            r["repairs"] = [{k: v for k, v in x.items() if k not in TIMINGS}
                            for x in r["repairs"]]
        out.append(r)
    return out


def repairing_executor(world, seed, calls=None, **options):
    """An executor that asks catlas.repair for a repair (with `options`, the
    run's), then executes the plan it returns with catlas.simulate, on one
    generator: the built-in repairing simulator's steps."""
    rng = catlas.Random(seed)
    iteration = [0]

    def execute(plan, belief):
        repaired = catlas.repair(world, plan, belief, rng,
                                 iteration=iteration[0], **options)
        iteration[0] += 1
        out = catlas.simulate(world, repaired["plan"], rng)
        out["repairs"] = repaired["repairs"]
        if calls is not None:
            calls.append(repaired)
        return out
    return execute


# tiny-carry where part of the fuel lies elsewhere than the scenario says: a
# plan on the scenario's amounts finds 1 of 1.5 at q2 (going on pays half the
# mission), the missing 0.5 lies at q1, where the carrier can go back for it.
MOVED_FUEL = {"box": {"q1": 2}, "fuel": {"q1": 0.5, "q2": 1.0, "q3": 0.5}}
BELIEVED = {"box": {"q1": 2}, "fuel": {"q2": 1.5, "q3": 0.5}}


@pytest.fixture(scope="module")
def moved(tiny_carry):
    return tiny_carry.with_truth(MOVED_FUEL)


@pytest.fixture(scope="module")
def learned(moved):
    """A belief close to the moved world's truth: the final belief of a few
    iterations on it."""
    return catlas.run(moved, seed=1, max_iterations=4, repair=False,
                      threads=1).belief


@pytest.fixture(scope="module")
def stale_plan(moved):
    """The plan on what the robots believed before: fuel 1.5 at q2."""
    planned = catlas.plan(moved, stocks=BELIEVED, threads=1)
    assert planned.satisfaction == 1
    return planned.plan


def test_a_shortfall_is_repaired_and_the_repair_pays_more(moved, learned,
                                                          stale_plan):
    rng = catlas.Random(3)
    state = pickle.dumps(rng)
    r = catlas.repair(moved, stale_plan, learned, rng, threads=1)
    assert pickle.dumps(rng) == state, "repair advanced the generator"
    assert set(r) == {"plan", "repairs"}
    assert isinstance(r["plan"], catlas.Plan) and r["repairs"]
    first = r["repairs"][0]
    assert first["trigger"]["resource"] == "fuel"
    assert first["trigger"]["state"] == "q2"
    assert first["trigger"]["expected"] == pytest.approx(1.5)
    assert first["trigger"]["found"] == pytest.approx(1.0)
    assert "cause" not in first["trigger"]
    assert any(x["accepted"] for x in r["repairs"])
    assert r["plan"].status == "repaired"
    # On the truth: the repaired plan executed pays no less than going on
    # with the old plan, here more, and the records say what each pays.
    going_on = catlas.simulate(moved, stale_plan, 3)["satisfaction"]
    repaired = catlas.simulate(moved, r["plan"], 3)["satisfaction"]
    assert repaired >= going_on
    assert repaired > going_on, "the test shows no repair"
    assert first["satisfaction_before"] == pytest.approx(going_on)
    last = [x for x in r["repairs"] if x["accepted"]][-1]
    assert last["satisfaction_after"] == pytest.approx(repaired)
    assert last["expected_after"] > last["expected_before"]
    # The monitor replays the repaired plan on the truth: a plan that can
    # be executed, its pickups within what is there.
    report = catlas.check(moved, r["plan"])
    assert report.feasible, [str(v) for v in report.violations]
    assert report.satisfaction == pytest.approx(repaired)
    # The prefix before the trigger is the old plan's.
    t = first["time"]
    for old, new in zip(stale_plan.robots, r["plan"].robots):
        assert old["timeline"][:t + 1] == new["timeline"][:t + 1]


def test_without_a_departure_the_plan_stays(tiny_carry):
    plan = catlas.plan(tiny_carry, stocks="truth", threads=1).plan
    r = catlas.repair(tiny_carry, plan, None, 1)
    assert r["repairs"] == [] and r["plan"] == plan


def test_max_repairs_zero_repairs_nothing(moved, learned, stale_plan):
    r = catlas.repair(moved, stale_plan, learned, 3, max_repairs=0)
    assert r["repairs"] == [] and r["plan"] == stale_plan


@pytest.mark.parametrize("moved_fuel, seed", [(False, 7), (True, 3)])
def test_an_executor_that_repairs_is_the_built_in_repairing_run(
        tiny_carry, moved, moved_fuel, seed):
    """The same seed, the same repairs: catlas.repair and catlas.simulate on
    one generator give the records of catlas.run's repairing simulator (on
    the moved world, seed 3 repairs twice in one iteration)."""
    world = moved if moved_fuel else tiny_carry
    built_in = catlas.run(world, seed=seed, max_iterations=5, threads=1)
    assert built_in.iterations and all("repairs" in it
                                       for it in built_in.iterations)
    calls = []
    mine = catlas.run(world, seed=seed, max_iterations=5, threads=1,
                      repair=True,
                      executor=repairing_executor(world, seed, calls,
                                                  threads=1))
    assert untimed(mine.iterations) == untimed(built_in.iterations)
    made = sum(len(it["repairs"]) for it in built_in.iterations)
    assert made > 0, "no repair made: the test shows nothing"
    assert [len(c["repairs"]) for c in calls] == [
        len(it["repairs"]) for it in mine.iterations]
    for a, b in zip(mine.executed, built_in.executed):
        assert a.robots == b.robots and a.claims == b.claims


def test_records_need_repair_true(moved):
    with pytest.raises(catlas.InputError) as e:
        catlas.run(moved, seed=3, max_iterations=5, threads=1,
                   executor=repairing_executor(moved, 3, threads=1))
    assert e.value.id == "executor.repairs"
    assert e.value.file == "<executor>" and e.value.json_path == "/repairs"
    # An executor that reports no repairs runs as before, also with
    # repair=True: its records then list none.
    rng = catlas.Random(1)
    res = catlas.run(moved, seed=1, max_iterations=2, threads=1, repair=True,
                     executor=lambda plan, belief: catlas.simulate(moved,
                                                                   plan, rng))
    assert [it["repairs"] for it in res.iterations] == [[], []]


@pytest.mark.parametrize("records, id_, path", [
    ("none", "executor.type", "/repairs"),
    ([3], "executor.type", "/repairs/0"),
    ([{"time": 1}], "executor.missing_key", "/repairs/0"),
    ([{"time": 1, "accepted": "yes"}], "executor.type",
     "/repairs/0/accepted"),
    ([{"time": 99, "accepted": True}], "executor.value", "/repairs/0/time"),
    ([{"time": 1, "accepted": True, "why": 1}], "executor.unknown_key",
     "/repairs/0/why"),
    ([{"time": 1, "accepted": True, "trigger": {"robot": "nobody"}}],
     "executor.unknown_robot", "/repairs/0/trigger/robot"),
    ([{"time": 1, "accepted": True, "trigger": {"cause": "rain"}}],
     "executor.value", "/repairs/0/trigger/cause"),
    ([{"time": 1, "accepted": True, "trigger": {"state": "q9"}}],
     "executor.unknown_state", "/repairs/0/trigger/state"),
    ([{"time": 1, "accepted": True, "stopped_by": "later"}],
     "executor.value", "/repairs/0/stopped_by"),
])
def test_bad_repair_records(tiny_carry, records, id_, path):
    def execute(plan, belief):
        return {"observations": [], "repairs": records}
    with pytest.raises(catlas.InputError) as e:
        catlas.run(tiny_carry, max_iterations=1, repair=True,
                   executor=execute)
    assert e.value.id == id_ and e.value.json_path == path, str(e.value)


def test_own_repair_records_are_listed(tiny_carry):
    """Records an executor makes itself (its own repair) are listed as
    given, the keys left out at their defaults."""
    def execute(plan, belief):
        return {"observations": [], "repairs": [
            {"time": 2, "accepted": True,
             "trigger": {"robot": "scout.1", "cause": "breakdown"}}]}
    res = catlas.run(tiny_carry, max_iterations=1, repair=True,
                     executor=execute)
    [record] = res.iterations[0]["repairs"]
    assert record["time"] == 2 and record["accepted"] is True
    assert record["trigger"]["time"] == 2
    assert record["trigger"]["robot"] == "scout.1"
    assert record["trigger"]["cause"] == "breakdown"


def test_repair_records_say_what_stopped_them(tiny_carry):
    """A record's stopped_by (time_limit, memory_limit, work) is listed,
    and the iteration says the strongest of its round's and its repairs'."""
    for why in ("work", "memory_limit", "time_limit"):
        def execute(plan, belief, why=why):
            return {"observations": [], "repairs": [
                {"time": 2, "accepted": False, "stopped_by": why}]}
        res = catlas.run(tiny_carry, max_iterations=1, repair=True,
                         executor=execute)
        [record] = res.iterations[0]["repairs"]
        assert record["stopped_by"] == why
        assert res.iterations[0]["stopped_by"] == why


def test_bad_arguments(tiny_carry, planetary, stale_plan, learned):
    for kwargs, name in [({"iteration": -1}, "<iteration>"),
                         ({"max_repairs": 1001}, "<max_repairs>"),
                         ({"risk": 0.5}, "<risk>"),
                         ({"alpha": -1}, "<alpha>"),
                         ({"time_limit": 0}, "<time_limit>"),
                         ({"threads": 0}, "<threads>")]:
        with pytest.raises(catlas.InputError) as e:
            catlas.repair(tiny_carry, stale_plan, learned, 1, **kwargs)
        assert e.value.id == "python.argument" and e.value.file == name, \
            kwargs
    with pytest.raises(catlas.InputError) as e:
        catlas.repair(tiny_carry, stale_plan, "belief", 1)
    assert e.value.file == "<belief>"
    other = catlas.run(planetary, max_iterations=1, repair=False,
                       threads=1).belief
    with pytest.raises(catlas.InputError) as e:
        catlas.repair(tiny_carry, stale_plan, other, 1)
    assert e.value.file == "<belief>" and "shape" in e.value.message
    with pytest.raises(catlas.InputError) as e:
        catlas.repair(tiny_carry, stale_plan, learned, "seed")
    assert e.value.file == "<rng>"
    with pytest.raises(catlas.InputError) as e:  # a plan of another scenario
        catlas.repair(planetary, stale_plan, None, 1)
    assert e.value.id == "plan.stocks"
    jump = stale_plan.to_dict()  # from q1 to q4 in one step: no such edge
    jump["robots"][0]["timeline"][1] = "q4"
    with pytest.raises(catlas.InputError) as e:
        catlas.repair(tiny_carry, catlas.Plan.from_dict(jump), learned, 1)
    assert e.value.file == "<plan>" and e.value.id.startswith("monitor.")
    with pytest.raises(TypeError) as e:
        catlas.repair(tiny_carry, stale_plan, learned, 1, iterations=2)
    assert "did you mean 'iteration'?" in str(e.value)


def test_a_repaired_plan_keeps_its_declared_stocks_and_executes(tiny_carry):
    """The repaired plan declares the stocks the old plan declared; a claim
    those stocks pay only in part (fractional boxes) does not stop
    catlas.simulate from executing it on the truth, where it is paid."""
    world = tiny_carry.with_truth({"box": {"q1": 2},
                                   "fuel": {"q2": 1.0, "q3": 1.0}})
    belief = catlas.run(world, seed=1, max_iterations=4, repair=False,
                        threads=1).belief
    plan = catlas.plan(world, stocks=BELIEVED, threads=1).plan
    r = catlas.repair(world, plan, belief, 3, threads=1)
    assert r["repairs"] and r["plan"].stocks == plan.stocks
    out = catlas.simulate(world, r["plan"], 3)
    assert out["satisfaction"] == r["repairs"][-1]["satisfaction_after"]
    assert out["satisfaction"] >= catlas.simulate(world, plan,
                                                  3)["satisfaction"]


def test_a_closed_edge_is_repaired_on_the_travel_simulate_draws():
    """With travel uncertainty the repair meets the closed edges,
    breakdowns and durations that catlas.simulate draws next from the same
    generator: in tests/data/travel/diamond.json, seed 5 closes an edge of
    the plan, going on pays nothing, the repair goes round it."""
    sc = catlas.Scenario.load(source("tests/data/travel/diamond.json"))
    plan = catlas.plan(sc, stocks="truth", threads=1).plan
    rng = catlas.Random(5)
    r = catlas.repair(sc, plan, None, rng, threads=1)
    [record] = r["repairs"]
    assert record["trigger"]["cause"] == "closed" and record["accepted"]
    repaired = catlas.simulate(sc, r["plan"], rng)["satisfaction"]
    going_on = catlas.simulate(sc, plan, 5)["satisfaction"]
    assert repaired == pytest.approx(record["satisfaction_after"])
    assert going_on == pytest.approx(record["satisfaction_before"])
    assert repaired > going_on
