"""Travel uncertainty in the Python module: catlas.plan and
catlas.run with travel_risk=, the success probability of a plan."""
import pytest

import catlas

from conftest import source


@pytest.fixture(scope="module")
def detour():
    return catlas.Scenario.load(source("tests/data/travel/detour.json"))


def test_plan_with_a_travel_risk(detour):
    nominal = catlas.plan(detour)
    assert nominal.satisfaction == 1
    assert nominal.success_probability == pytest.approx(0.72)
    assert nominal.travel_risk_met is None
    safe = catlas.plan(detour, travel_risk=0.1)
    assert safe.satisfaction == pytest.approx(0.5)
    assert safe.success_probability == 1
    assert safe.travel_risk_met is True
    bold = catlas.plan(detour, travel_risk=0.3)
    assert bold.satisfaction == 1
    assert bold.plan.statistics["travel"]["risk"] == 0.3
    for bad in (1, -0.1, "x"):
        with pytest.raises((ValueError, TypeError)):
            catlas.plan(detour, travel_risk=bad)


def test_no_travel_uncertainty_no_success_probability():
    line = catlas.Scenario.load(source("examples/tiny-line.json"))
    r = catlas.plan(line, travel_risk=0.1)
    assert r.success_probability is None
    assert "travel" not in r.plan.statistics


def test_run_with_a_travel_risk(detour):
    res = catlas.run(detour, max_iterations=1, travel_risk=0.1, repair=False)
    record = res.iterations[0]
    assert record["satisfaction_planned"] == pytest.approx(0.5)
    assert record["success_probability"] == 1
    with pytest.raises(ValueError):
        catlas.run(detour, travel_risk=1.5)
