"""Uses most of the API with the types the stubs give it; test_typing.py
checks it with mypy --strict (and runs it, so that it stays true)."""
import copy
import pickle
import sys
from typing import Any, Dict, List, Optional

import numpy as np
import numpy.typing as npt

import catlas


def main(source: str) -> None:
    sc: catlas.Scenario = catlas.Scenario.load(source + "/examples/tiny-carry.json")
    again: catlas.Scenario = catlas.Scenario.from_dict(sc.to_dict())
    assert again == sc and catlas.Scenario.from_json(sc.to_json()) == sc
    truth: npt.NDArray[np.float64] = sc.truth
    where: Dict[str, tuple[float, float]] = sc.positions
    warnings: List[str] = sc.warnings
    world = sc.with_truth(truth * 0)
    result: catlas.PlanResult = catlas.plan(sc, stocks="truth", time_limit=5)
    plan: Optional[catlas.Plan] = result.plan
    assert plan is not None and result.satisfaction is not None
    steps: npt.NDArray[np.int64] = plan.positions(sc)
    carries: List[Dict[str, Any]] = plan.carries
    report: catlas.CheckReport = catlas.check(sc, plan, stocks="plan")
    assert report.feasible and steps.shape[1] == plan.horizon + 1
    svg: str = catlas.render(sc, plan=plan) + result._repr_svg_()
    rng = catlas.Random(1)

    def executor(p: catlas.Plan, belief: catlas.Belief) -> Dict[str, Any]:
        out = catlas.simulate(world, p, rng, pickup=0.5, stops={"scout.1": 2})
        return out

    res: catlas.RunResult = catlas.run(sc, seed=1, max_iterations=2,
                                       executor=executor, progress=False)

    def repairing(p: catlas.Plan, belief: catlas.Belief) -> Dict[str, Any]:
        fixed: Dict[str, Any] = catlas.repair(world, p, belief, rng,
                                              iteration=0, max_repairs=2)
        repaired: catlas.Plan = fixed["plan"]
        out = catlas.simulate(world, repaired, rng)
        out["repairs"] = fixed["repairs"]
        return out

    fixed_run = catlas.run(sc, seed=1, max_iterations=1, executor=repairing,
                           repair=True)
    assert all("repairs" in it for it in fixed_run.iterations)
    variance: npt.NDArray[np.float64] = res.variance
    frame = res.to_dataframe()
    copies = [pickle.loads(pickle.dumps(res)), copy.deepcopy(res)]
    assert all(c.to_json() == res.to_json() for c in copies)
    assert len(frame) == len(res) == variance.shape[0]
    assert svg and not warnings and carries and where
    try:
        catlas.Scenario.load(source + "/no/such/file.json")
    except FileNotFoundError as error:
        assert isinstance(error, catlas.InputError) and error.id == "io.read"


if __name__ == "__main__":
    main(sys.argv[1])
