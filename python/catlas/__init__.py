"""catlas: route planning for heterogeneous robot teams from Capability
Temporal Logic (CaTL) missions, under uncertainty about where the resources
are (docs/python.md).

    import catlas
    sc = catlas.Scenario.load("examples/planetary.json")
    r = catlas.plan(sc, stocks="truth")          # one round on the truth
    res = catlas.run(sc, seed=1, max_iterations=10, progress=True)
    res.to_dataframe()                           # one row per iteration

Scenarios: Scenario.load(path), Scenario.from_json(text or dict),
Scenario.from_dict(d); sc.to_dict(), sc.to_json(), sc.save(path) write
them back; sc.with_truth(world) is the scenario with another ground truth.

Planning and checking: plan(sc, ...) is ``catlas plan`` (a PlanResult with
its Plan), check(sc, plan) is ``catlas check`` (a CheckReport), render(sc,
...) is ``catlas render`` (SVG or the HTML viewer).

The loop: run(sc, ...) is ``catlas run`` (a RunResult); simulate(sc, plan,
rng) is its built-in simulator, to call from an executor of your own, with
hooks for what you model (pickup=, stops=); repair(sc, plan, belief, rng)
replans a plan from its first departure (a pickup found short), as the
built-in run's repair during execution does.

Every result and the scenario pickle and deep-copy (multiprocessing works),
and show as pictures in a notebook. Bad input raises catlas.InputError
(.id, .location, .message: the ids of the command-line tool); a file that
cannot be read raises an InputFileError, also an OSError; a bug inside
catlas raises catlas.InternalError.
"""

import sys as _sys

try:
    import numpy as _numpy  # noqa: F401  (the arrays catlas takes and gives)
except ImportError as _error:  # pragma: no cover - tested in a subprocess
    raise ImportError(
        "catlas needs numpy, which this Python (" + _sys.executable +
        ") does not have: pip install numpy (or, for Debian's python3, apt "
        "install python3-numpy); pip install . installs it with catlas"
    ) from _error

from ._catlas import (  # noqa: E402
    Belief,
    CheckReport,
    Diagnostic,
    Plan,
    PlanResult,
    Random,
    RunResult,
    Scenario,
    Violation,
    __version__,
    _settings,
    check,
    plan,
    render,
    repair,
    run,
    simulate,
)
from ._errors import (  # noqa: E402
    InputError,
    InputFileError,
    InputFileNotFoundError,
    InternalError,
    ScenarioWarning,
)
from ._api import check, plan, render, repair, run, simulate  # noqa: E402

for _cls in (InputError, InputFileError, InputFileNotFoundError,
             InternalError, ScenarioWarning):
    _cls.__module__ = "catlas"
del _cls

__all__ = [
    "Belief",
    "CheckReport",
    "Diagnostic",
    "InputError",
    "InputFileError",
    "InputFileNotFoundError",
    "InternalError",
    "Plan",
    "PlanResult",
    "Random",
    "RunResult",
    "Scenario",
    "ScenarioWarning",
    "Violation",
    "__version__",
    "check",
    "plan",
    "render",
    "repair",
    "run",
    "simulate",
]
