"""Scenarios without travel uncertainty give the results they gave before
travel uncertainty was added: byte for byte, timings aside.

Run by ctest (`travel.baseline`) as: check_baseline.py CATLAS SOURCE_DIR
WORK_DIR. Each case runs `catlas plan` or `catlas run` and compares its output
file, with every "*_seconds" member removed, to tests/baseline/data/NAME.json,
written by the catlas of the commit before travel uncertainty with the same
command (`check_baseline.py CATLAS SOURCE_DIR WORK_DIR --write` writes them).
Changed since, on purpose: run-tiny-carry's fuel amounts 0.49999999999999983
and 0.49999999999999994 are 0.5, since plans leave solver noise out of their
amounts (canonical_amount in src/plan/schedule.hpp); nothing else moved.
plan-shape-U-G's round is solved by its until's cases (src/planner/
until_cases.hpp): the same plan and objective; its statistics add
`until_cases` and give the sizes of the case's model. run-dynamics' repair
rounds of iteration 2 start CBC from going on with a node budget scaled to
their model (StartUse::kIncumbent, SearchWork::repair_nodes_for): the same
results, stopped by work instead of the 30 s limit (`stopped_by`); its time
limit is now 300 s (in the provenance, which the comparison leaves out), far
above what the rounds take on a loaded machine, so that no safety net
decides a `stopped_by`. Every round's plan statistics add `start` (what made
its constructive start) and `plan_from` (where its plan comes from): the plans
and every other value the same (compared with the files before, those two keys
aside: scripts/compare_results.py --ignore start,plan_from). run-dynamics
changes from iteration 2 on: a robot leaving a state short by no more than it
arrived is no longer a repair trigger (a deficit carried on), so the
iteration's repairs go to piles found short (its third one is taken), and the
iterations after it follow. plan-shape-U-G: CBC's root node on the whole
model now runs before the second case (until_cases.root_node) and its bound
prunes that case; the root's plan of the whole model, the same plan and
objective, is the result, so the statistics give the whole model's sizes.
That step is now the whole model's search within a node budget, branching on
the switch first (until_cases.whole_search): the same plan, nodes and sizes;
its two cases' ceilings tie, so it runs before the first and proves the round
(solved 0, pruned 2).
"""
import json
import pathlib
import subprocess
import sys

CATLAS, SOURCE, WORK = (pathlib.Path(a) for a in sys.argv[1:4])
WRITE = "--write" in sys.argv[4:]
WORK.mkdir(parents=True, exist_ok=True)
DATA = SOURCE / "tests" / "baseline" / "data"

# name: the command's arguments (the output file is appended with -o).
CASES = {
    "plan-planetary": ["plan", "examples/planetary.json", "--alpha", "0.5",
                       "--exploration-weight", "0.001", "--threads", "1",
                       "--time-limit", "30"],
    "plan-shape-U-G": ["plan", "tests/data/shapes/g-line-U-G.json",
                       "--alpha", "0", "--threads", "1"],
    "run-planetary": ["run", "examples/planetary.json", "--seed", "3",
                      "--max-iterations", "4", "--threads", "1",
                      "--time-limit", "30", "--repair", "off", "--oracle",
                      "--quiet"],
    "run-planetary-repair": ["run", "examples/planetary.json", "--seed", "2",
                             "--max-iterations", "4", "--threads", "1",
                             "--time-limit", "30", "--risk", "0.2",
                             "--quiet"],
    "run-tiny-carry": ["run", "examples/tiny-carry.json", "--seed", "7",
                       "--threads", "1", "--quiet"],
    "run-dynamics": ["run", "examples/planetary-dynamics.json", "--seed", "1",
                     "--max-iterations", "3", "--threads", "1",
                     "--time-limit", "300", "--quiet"],
}


def without_timings(value):
    """The value without its timings and its provenance (which names the
    catlas version and settings such as the memory limit, a share of the
    machine's memory)."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items()
                if not k.endswith("_seconds") and k != "provenance"}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


failures = []
for name, args in CASES.items():
    out = WORK / (name + ".json")
    out.unlink(missing_ok=True)
    plans = WORK / (name + "-plans")
    extra = []
    if args[0] == "run":  # also every round's stocks, plan and executed plan
        plans.mkdir(exist_ok=True)
        for old in plans.iterdir():
            old.unlink()
        extra = ["--save-plans", str(plans)]
    done = subprocess.run([str(CATLAS), *args, *extra, "-o", str(out)],
                          cwd=SOURCE, capture_output=True, text=True,
                          check=False)
    if done.returncode != 0:
        failures.append(f"{name}: catlas exited {done.returncode}: "
                        f"{done.stderr.strip()}")
        continue
    document = {"output": json.loads(out.read_text())}
    if extra:
        document["saved"] = {f.name: json.loads(f.read_text())
                             for f in sorted(plans.iterdir())}
    text = json.dumps(without_timings(document), indent=1,
                      sort_keys=True) + "\n"
    golden = DATA / (name + ".json")
    if WRITE:
        golden.write_text(text)
    elif golden.read_text() != text:
        (WORK / (name + ".actual.json")).write_text(text)
        failures.append(f"{name}: differs from {golden.relative_to(SOURCE)} "
                        f"(actual in {WORK / (name + '.actual.json')})")
for line in failures:
    print("check_baseline:", line)
print(f"check_baseline: {len(CASES)} cases, {len(failures)} differ")
sys.exit(1 if failures else 0)
