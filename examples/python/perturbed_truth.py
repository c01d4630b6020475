"""A custom executor: the world is not the scenario's truth. Every pile of
examples/planetary.json really holds 60-140 % of what the scenario says;
the executor runs catlas's simulator against that world, so the loop must
learn the real amounts from what the robots observe.
  PYTHONPATH=build/python python3 examples/python/perturbed_truth.py [N [SEED]]
"""
import pathlib
import sys
from typing import Any, Dict

import numpy as np

import catlas

n = int(sys.argv[1]) if len(sys.argv) > 1 else 10  # at most n iterations
seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
sc = catlas.Scenario.load(pathlib.Path(__file__).parents[1] / "planetary.json")

# The real world: each pile scaled by a factor in [0.6, 1.4], whole units.
factors = np.random.default_rng(seed).uniform(0.6, 1.4, sc.truth.shape)
world = sc.with_truth(np.round(sc.truth * factors))
noise = catlas.Random(seed)
calls = 0


def executor(plan: catlas.Plan, belief: catlas.Belief) -> Dict[str, Any]:
    """Executes `plan` in the real world; `belief` is what it was planned on
    (a real team could use it, e.g. to decide where to look twice)."""
    global calls
    calls += 1
    return catlas.simulate(world, plan, noise)


res = catlas.run(sc, seed=seed, max_iterations=n, executor=executor)
piles = world.truth > 0
for it in res.iterations:
    print(f"iter {it['iteration']}  planned {it['satisfaction_planned']:.3f}"
          f"  executed {it['satisfaction_executed']:.3f}")
error = np.abs(res.belief.mean - world.truth)[piles].mean()
print(f"{res.stop_reason} after {len(res)} iterations ({calls} executions);"
      f" mean error at the real piles {error:.2f}"
      f" (prior: {world.truth[piles].mean():.2f})")
