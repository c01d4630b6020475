"""catlas from Python: CaTL route planning for heterogeneous robot teams under
resource uncertainty (docs/python.md).

    import catlas
    sc = catlas.Scenario.load("examples/planetary.json")
    r = catlas.plan(sc, stocks="truth")          # one round on the truth
    res = catlas.run(sc, seed=1, max_iterations=10)
    for it in res.iterations:
        print(it["iteration"], it["satisfaction_planned"])

Bad input raises catlas.InputError (.id, .location, .message: the ids of the
command-line tool); a bug inside catlas raises catlas.InternalError.
"""

from ._catlas import (  # noqa: F401
    Belief,
    CheckReport,
    Diagnostic,
    InputError,
    InternalError,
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
    run,
    simulate,
)

__all__ = [
    "Belief",
    "CheckReport",
    "Diagnostic",
    "InputError",
    "InternalError",
    "Plan",
    "PlanResult",
    "Random",
    "RunResult",
    "Scenario",
    "Violation",
    "check",
    "plan",
    "render",
    "run",
    "simulate",
]
