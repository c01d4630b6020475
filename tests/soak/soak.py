#!/usr/bin/env python3
"""The soak (ctest `soak`): every shipped example x seeds 0-19 x repair on/off
x risk {0, 0.1} x exploration weight {0.001, 1}, each run of `catlas run`
with short limits. A run must end with exit 0, never by a signal or an
internal error (exit 4); its result file must be whole and valid; no round
may report `solver_failed`, nor a plan any failed solve (a crash the isolation
contained is still a bug);
and every plan and executed plan it saved must be re-scored by `catlas check`
to the satisfaction the result states.

Usage: soak.py CATLAS_BINARY SOURCE_DIR WORK_DIR [JOBS]
"""
import concurrent.futures
import itertools
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time

SEEDS = range(20)
REPAIR = ("on", "off")
RISK = ("0", "0.1")
WEIGHT = ("0.001", "1")
TOLERANCE = 1e-6


def check(catlas, scenario, plan):
    """The monitor's J_sat of a saved plan on the stocks it declares."""
    out = subprocess.run([catlas, "check", scenario, plan, "--stocks", "plan"],
                         capture_output=True, text=True)
    if out.returncode not in (0, 1):
        return None, f"catlas check {plan} exited {out.returncode}: {out.stderr}"
    if "feasible: yes" not in out.stdout:
        return None, f"catlas check finds {plan} infeasible:\n{out.stdout}"
    for line in out.stdout.splitlines():
        if line.startswith("satisfaction:"):
            return float(line.split(":", 1)[1]), None
    return None, f"catlas check {plan} printed no satisfaction"


def one(catlas, scenario, work, seed, repair, risk, weight):
    tag = f"{pathlib.Path(scenario).stem}-s{seed}-r{repair}-e{risk}-w{weight}"
    folder = work / tag
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    result = folder / "result.json"
    plans = folder / "plans"
    command = [catlas, "run", scenario, "--seed", str(seed), "--repair", repair,
               "--risk", risk, "--exploration-weight", weight,
               "--max-iterations", "2", "--time-limit", "0.25", "--threads",
               "1", "--quiet", "-o", str(result), "--save-plans", str(plans)]
    run = subprocess.run(command, capture_output=True, text=True)
    problems = []
    if run.returncode != 0:
        how = (f"killed by signal {-run.returncode}" if run.returncode < 0
               else f"exit {run.returncode}")
        problems.append(f"{how}: {run.stderr.strip()[-400:]}")
        return tag, problems
    try:
        data = json.loads(result.read_text())
    except (OSError, ValueError) as e:
        return tag, [f"result file unreadable: {e}"]
    if "resume" in data or not data.get("iterations"):
        problems.append("the result file is not a finished run")
    for it in data.get("iterations", []):
        i = it["iteration"]
        if it["status"] == "solver_failed":
            problems.append(f"iteration {i}: the solver failed")
        for kind, key in (("plan", "satisfaction_planned"),
                          ("executed", "satisfaction_executed")):
            path = plans / f"iteration-{i}-{kind}.json"
            if not path.exists():
                continue
            failures = json.loads(path.read_text()).get(
                "statistics", {}).get("solver_failures", 0)
            if failures:
                problems.append(f"iteration {i}: {failures} solves of the "
                                f"round failed")
            value, problem = check(catlas, scenario, str(path))
            if problem:
                problems.append(problem)
            elif kind == "executed" and abs(value - it[key]) > TOLERANCE:
                problems.append(f"iteration {i}: the monitor scores the "
                                f"executed plan {value}, the result says "
                                f"{it[key]}")
            elif (kind == "plan" and risk == "0" and
                  abs(value - it[key]) > TOLERANCE):
                problems.append(f"iteration {i}: the monitor scores the plan "
                                f"{value}, the result says {it[key]}")
    if not problems:
        shutil.rmtree(folder, ignore_errors=True)
    return tag, problems


def main():
    catlas, source, work = sys.argv[1], pathlib.Path(sys.argv[2]), \
        pathlib.Path(sys.argv[3])
    jobs = int(sys.argv[4]) if len(sys.argv) > 4 else 2
    os.chdir(source)
    examples = sorted(str(p.relative_to(source))
                      for p in (source / "examples").glob("*.json"))
    work.mkdir(parents=True, exist_ok=True)
    cases = list(itertools.product(examples, SEEDS, REPAIR, RISK, WEIGHT))
    begin = time.monotonic()
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        futures = [pool.submit(one, catlas, *case[:1], work, *case[1:])
                   for case in cases]
        for future in concurrent.futures.as_completed(futures):
            tag, problems = future.result()
            if problems:
                failed += 1
                print(f"FAILED {tag}:", *problems, sep="\n  ")
    seconds = time.monotonic() - begin
    print(f"soak: {len(cases)} runs of {len(examples)} examples, "
          f"{failed} failed, {seconds:.0f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
