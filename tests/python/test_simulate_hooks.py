"""catlas.simulate with what users model (a pickup fraction, a per-pickup
callback, robots that stop), and no stale satisfaction when an executor
edits the executed plan."""
import pytest

import catlas


@pytest.fixture(scope="module")
def oracle(planetary):
    return catlas.plan(planetary, stocks="truth").plan


def carried(plan):
    return sum(c["amount"] for c in plan.carries)


def test_a_pickup_fraction(planetary, oracle):
    full = catlas.simulate(planetary, oracle, 1)
    same = catlas.simulate(planetary, oracle, 1, pickup=1.0)
    assert same["executed"] == full["executed"]
    assert same["observations"] == full["observations"]
    assert full["satisfaction"] == 1
    half = catlas.simulate(planetary, oracle, 1, pickup=0.5)
    # Every load is half of what was planned (a robot takes its own load on
    # from state to state: no compounding); the mission is paid less.
    planned = {(c["robot"], c["t"], c["resource"]): c["amount"]
               for c in full["executed"].carries}
    for c in half["executed"].carries:
        assert c["amount"] == pytest.approx(
            planned[(c["robot"], c["t"], c["resource"])] / 2)
    assert carried(half["executed"]) == pytest.approx(
        carried(full["executed"]) / 2)
    assert 0 < half["satisfaction"] < 1
    assert catlas.simulate(planetary, oracle, 1, pickup=0)["satisfaction"] \
        < half["satisfaction"]
    for bad, file in [(1.5, "<pickup>"), ("half", "<pickup>")]:
        with pytest.raises(catlas.InputError) as e:
            catlas.simulate(planetary, oracle, 1, pickup=bad)
        assert e.value.file == file


def test_a_pickup_callback_is_called_once_per_pickup(planetary, oracle):
    events = []
    loser = oracle.carries[0]["robot"]  # this robot's pickups find nothing

    def pickup(event):
        events.append(event)
        return event["amount"] if event["robot"] != loser else 0

    out = catlas.simulate(planetary, oracle, 1, pickup=pickup)
    assert events and set(events[0]) == {"robot", "t", "state", "resource",
                                         "amount", "available"}
    departures = {(c["robot"], c["t"], c["from"], c["resource"])
                  for c in oracle.carries}
    for e in events:
        assert (e["robot"], e["t"], e["state"], e["resource"]) in departures
        assert 0 < e["amount"] <= e["available"] + 1e-9
    # Loads carried on are no new pickups.
    assert len(events) < len(oracle.carries)
    lost = [c for c in out["executed"].carries if c["robot"] == loser]
    assert lost and all(c["amount"] == 0 for c in lost)

    def broken(event):
        raise RuntimeError("sensor failure")
    with pytest.raises(RuntimeError, match="sensor failure"):
        catlas.simulate(planetary, oracle, 1, pickup=broken)
    with pytest.raises(catlas.InputError) as e:
        catlas.simulate(planetary, oracle, 1, pickup=lambda event: "x")
    assert e.value.file == "<pickup>"


def test_robots_that_stop(planetary, oracle):
    robot = oracle.robots[0]["id"]
    out = catlas.simulate(planetary, oracle, 1, stops={robot: 5})
    timeline = out["executed"].robots[0]["timeline"]
    stop = next(k for k in range(5, len(timeline))
                if isinstance(timeline[k], str))
    assert all(step == timeline[stop] for step in timeline[stop:])
    assert all(c["t"] < stop for c in out["executed"].robots[0]["carry"])
    assert out["satisfaction"] <= 1
    everyone = {r: 0 for r in planetary.robots}
    assert catlas.simulate(planetary, oracle, 1,
                           stops=everyone)["satisfaction"] == 0
    for stops, kind in [({"z.9": 1}, "simulate.stop"),
                        ({robot: planetary.horizon + 1}, "python.argument"),
                        ({robot: "soon"}, "python.argument")]:
        with pytest.raises(catlas.InputError) as e:
            catlas.simulate(planetary, oracle, 1, stops=stops)
        assert e.value.id == kind


def test_a_lossy_executor_via_the_hook(planetary):
    rng = catlas.Random(1)
    res = catlas.run(planetary, seed=1, max_iterations=3, threads=1,
                     executor=lambda plan, belief: catlas.simulate(
                         planetary, plan, rng, pickup=0.5))
    honest = catlas.run(planetary, seed=1, max_iterations=3, threads=1)
    lossy = [it["satisfaction_executed"] for it in res.iterations]
    assert sum(lossy) < sum(it["satisfaction_executed"]
                            for it in honest.iterations)


def zero_carries(plan):
    d = plan.to_dict()
    for robot in d["robots"]:
        for c in robot["carry"]:
            c["amounts"] = {h: 0 for h in c["amounts"]}
    return d


def test_an_edited_executed_plan_gets_its_own_satisfaction(planetary):
    rng = catlas.Random(2)
    seen = []

    def executor(plan, belief):
        out = catlas.simulate(planetary, plan, rng)
        edited = zero_carries(out["executed"])  # everything lost on the way
        seen.append((float(out["satisfaction"]), edited))
        out["executed"] = edited
        return out

    # One solver thread: the two runs make the same plans.
    res = catlas.run(planetary, seed=1, max_iterations=3, threads=1,
                     executor=executor)
    assert any(s > 0 for s, _ in seen[1:])  # the simulated plans paid
    for it, (simulated, edited) in zip(res.iterations, seen):
        replayed = catlas._catlas._replayed_satisfaction(
            planetary, catlas.Plan.from_dict(edited))
        # Recomputed from the edited plan: what it delivers pays less.
        assert it["satisfaction_executed"] == pytest.approx(replayed)
        assert replayed < simulated or simulated == 0
    # As returned, unedited: the simulator's figure stays.
    rng = catlas.Random(2)
    plain = catlas.run(planetary, seed=1, max_iterations=3, threads=1,
                       executor=lambda p, b: catlas.simulate(planetary, p,
                                                             rng))
    assert [it["satisfaction_executed"] for it in plain.iterations] == [
        s for s, _ in seen]
    # A number of the executor's own is taken as given.
    res = catlas.run(planetary, seed=1, max_iterations=1,
                     executor=lambda p, b: {
                         "executed": zero_carries(p), "observations": [],
                         "satisfaction": 0.25})
    assert res.iterations[0]["satisfaction_executed"] == 0.25
