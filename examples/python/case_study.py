"""The paper's case study from Python: the loop on examples/planetary.json
(seed 1, then the oracle round) and its curves, drawn with matplotlib.
  PYTHONPATH=build/python python3 examples/python/case_study.py [OUT.png [N]]
"""
import pathlib
import sys

import matplotlib
matplotlib.use("Agg")  # no display needed: write a PNG
import matplotlib.pyplot as plt  # noqa: E402

import catlas  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "case-study.png"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 10  # at most n iterations
sc = catlas.Scenario.load(pathlib.Path(__file__).parents[1] / "planetary.json")
res = catlas.run(sc, seed=1, max_iterations=n, oracle=True,
                 on_iteration=lambda it: print(
                     "iter", it["iteration"], "planned",
                     round(it["satisfaction_planned"], 3)))
its = res.iterations
k = [it["iteration"] for it in its]
fig, (sat, err) = plt.subplots(1, 2, figsize=(10, 4))
sat.plot(k, [it["satisfaction_planned"] for it in its], "o-", label="planned")
sat.plot(k, [it["satisfaction_executed"] for it in its], "s--",
         label="executed")
sat.axhline(res.oracle_satisfaction, color="gray", ls=":", label="oracle")
sat.set(xlabel="iteration", ylabel="satisfaction J_sat", ylim=(-0.05, 1.05))
for h in sc.resources:
    err.plot(k, [it["estimation_error"][h] for it in its], "o-", label=h)
err.set(xlabel="iteration", ylabel="estimation error")
sat.legend()
err.legend()
fig.tight_layout()
pathlib.Path(out).parent.mkdir(parents=True, exist_ok=True)
fig.savefig(out, dpi=100)
print(res.stop_reason, "after", len(res), "iterations; oracle",
      res.oracle_satisfaction, "; plot:", out)
