"""The functions of catlas (plan, check, render, run, simulate, repair)
with their signatures and types, and what the classes of the extension have
in Python (RunResult.to_dataframe, the pictures of a Plan). docs/python.md
documents all of it."""

from __future__ import annotations

import difflib
import functools
import importlib
import inspect
import os
from typing import (Any, Callable, Dict, List, Mapping, Optional, TypeVar,
                    Union, cast)

import numpy.typing as npt

from . import _catlas
from ._catlas import Belief, CheckReport, Plan, PlanResult, Random, RunResult
from ._catlas import Scenario

#: A file name.
Path = Union[str, "os.PathLike[str]"]
#: Stocks: "truth", "zero", a stocks file, {resource: {state: amount}} or an
#: array (resources, states).
Stocks = Union[str, "os.PathLike[str]", Mapping[str, Mapping[str, float]],
               npt.ArrayLike]
#: An uncertainty map: "uniform", a file, {state: weight} or an array
#: (states,).
Omega = Union[str, "os.PathLike[str]", Mapping[str, float], npt.ArrayLike]
#: What an executor returns (docs/python.md, "Executors").
Outcome = Dict[str, Any]
#: executor(plan, belief) -> outcome.
Executor = Callable[[Plan, Belief], Outcome]
#: A tqdm-like progress bar: update(n), and set_postfix_str when it has one.
Progress = Union[bool, Callable[[str], Any], Any]

F = TypeVar("F", bound=Callable[..., Any])


def _keywords(function: F) -> F:
    """Makes an unknown keyword argument a TypeError that names the closest
    parameter ("did you mean 'time_limit'?")."""
    parameters = inspect.signature(function).parameters.values()
    names = [p.name for p in parameters
             if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    takes_any = any(p.kind == p.VAR_KEYWORD for p in parameters)

    @functools.wraps(function)
    def checked(*args: Any, **kwargs: Any) -> Any:
        if not takes_any:
            for key in kwargs:
                if key in names:
                    continue
                close = difflib.get_close_matches(key, names, n=1, cutoff=0.6)
                hint = (f"; did you mean '{close[0]}'?" if close else
                        f" (it takes {', '.join(names)})")
                raise TypeError(f"{function.__qualname__}() got an "
                                f"unexpected keyword argument '{key}'{hint}")
        return function(*args, **kwargs)
    return cast(F, checked)


@_keywords
def plan(scenario: Scenario, *, stocks: Stocks = "truth",
         omega: Omega = "uniform", alpha: float = 0.0,
         exploration_weight: Optional[float] = None,
         time_limit: Optional[float] = None, threads: Optional[int] = None,
         gap: Optional[float] = None, travel_penalty: float = 0.0,
         heuristic: Optional[bool] = None, verbose: bool = False,
         travel_risk: Optional[float] = None,
         until_cases: Optional[bool] = None,
         until_search: Optional[bool] = None) -> PlanResult:
    """Plans one round, as ``catlas plan`` does: builds the MILP, solves it
    with CBC (the GIL released), decodes one trajectory per robot and
    re-scores the plan with the independent monitor.

    stocks: what the plan may rely on: "truth" (the oracle), "zero", a
    stocks file, {resource: {state: amount}} or an array (resources,
    states). omega: the uncertainty map, "uniform", a file, {state: weight}
    or an array (states,). alpha: the exploration weight of the round;
    exploration_weight: w in J_sat + w·alpha·J_exp (the scenario's);
    time_limit (s, > 0), threads and gap: the scenario's solver settings
    unless given, as in the CLI; travel_penalty: subtract it times the
    travel time of every move; verbose: CBC's log on stderr; travel_risk: in
    a scenario with travel uncertainty, plan on durations under which the
    plan succeeds with probability >= 1 - travel_risk (catlas plan
    --travel-risk; the scenario's loop.travel_risk, else the nominal
    weights). The search, each the scenario's solver setting unless given
    (docs/settings.md): heuristic, hand CBC the constructive plan as a MIP
    start (catlas plan --heuristic); until_cases, solve a formula with an
    until at time 0 one switch time at a time (--until-cases);
    until_search, with the cases, a search of the whole model before a
    second case (--until-search). No plan is ``result.plan is
    None`` (``bool(result)`` false), not an exception; bad input raises
    catlas.InputError."""
    return _catlas.plan(
        scenario, stocks=stocks, omega=omega, alpha=alpha,
        exploration_weight=exploration_weight, time_limit=time_limit,
        threads=threads, gap=gap, travel_penalty=travel_penalty,
        heuristic=heuristic, verbose=verbose, travel_risk=travel_risk,
        until_cases=until_cases, until_search=until_search)


@_keywords
def check(scenario: Scenario, plan: Union[Plan, Path], *,
          stocks: Stocks = "truth") -> CheckReport:
    """Replays a plan (a Plan or a plan file) with the independent monitor,
    as ``catlas check`` does, against the truth, the stocks the plan
    declares ("plan") or given stocks (as for catlas.plan)."""
    return _catlas.check(scenario, plan, stocks=stocks)


@_keywords
def render(scenario: Scenario, *, plan: Optional[Union[Plan, Path]] = None,
           stocks: Optional[Stocks] = "truth", omega: Optional[Omega] = None,
           title: Optional[str] = None,
           result: Optional[Union[RunResult, Dict[str, Any], Path]] = None,
           html: bool = False, time: Optional[int] = None) -> str:
    """The SVG text ``catlas render`` writes: the map with the stocks
    ("truth", "plan", None for none, or given), an uncertainty map (omega)
    and a plan's trajectories, or with time=K the plan's frame at step K;
    or, with result= (a RunResult, its dict or a result file), the run's
    curves. html=True gives the HTML text of the viewer (catlas render -o
    view.html) of the plan, replayed from the stocks, or of the run
    (result= a RunResult)."""
    return _catlas.render(scenario, plan=plan, stocks=stocks, omega=omega,
                          title=title, result=result, html=html, time=time)


class _SimulatedSatisfaction(float):
    """J_sat of the plan catlas.simulate executed: returned by an executor
    with another executed plan (an edited one), catlas.run recomputes it
    from that plan instead. Pickles as a plain float."""

    __slots__ = ("executed",)
    executed: Plan

    def __new__(cls, value: float, executed: Plan) -> "_SimulatedSatisfaction":
        self = super().__new__(cls, value)
        self.executed = executed
        return self

    def __reduce__(self) -> Any:
        return (float, (float(self),))


def _same_plan(given: Any, executed: Plan) -> bool:
    if given is executed:
        return True
    if isinstance(given, Plan):
        return bool(given == executed)
    if isinstance(given, dict):
        return bool(given == executed.to_dict())
    return False


def _fresh(outcome: Any, planned: Plan, scenario: Scenario) -> Any:
    """The executor's outcome, its satisfaction recomputed when
    catlas.simulate gave it for another executed plan than the one returned
    (an edited one): the J_sat that plan achieves on the stocks it declares,
    each claim paid by what is there (the simulator's replay)."""
    if not isinstance(outcome, dict):
        return outcome
    satisfaction = outcome.get("satisfaction")
    if not isinstance(satisfaction, _SimulatedSatisfaction):
        return outcome
    given = outcome.get("executed")
    executed = planned if given is None else given
    if _same_plan(executed, satisfaction.executed):
        return outcome
    if isinstance(executed, dict):
        executed = Plan.from_dict(executed)
    if not isinstance(executed, Plan):
        return outcome  # the loop says what is wrong with it
    fresh = dict(outcome)
    fresh["satisfaction"] = _catlas._replayed_satisfaction(scenario, executed)
    return fresh


@_keywords
def simulate(scenario: Scenario, plan: Union[Plan, Path],
             rng: Union[Random, int], *,
             pickup: Optional[Union[float,
                                    Callable[[Dict[str, Any]], float]]] = None,
             stops: Optional[Mapping[str, int]] = None) -> Outcome:
    """The built-in simulator (catlas.run's default executor): executes the
    plan against scenario.truth, taking what is really there, and lets the
    robots' sensors observe the states within their radius, with noise from
    rng (a catlas.Random, which keeps its state from call to call, or an int
    seed for a fresh generator). Returns what an executor returns:
    {'executed': Plan, 'satisfaction': float, 'observations': [{'class',
    'state', 'resource', 'value', 'sigma'}], 'states_observed': int}, and
    'left' (an array (resources, states)) when the scenario's truth carries
    over.

    What you model of the world: pickup, the fraction of what a robot plans
    to take from a pile that it really takes (0.8: a fifth is lost), or a
    callable pickup(event) -> amount taken, called once per pickup from a
    pile with {'robot', 't', 'state', 'resource', 'amount' (what it plans to
    take from the pile), 'available' (what the pile holds)}; a robot takes
    its own load on from state to state without another pickup. stops:
    {robot: t}, robots that stop at time t (a breakdown): they stay where
    they are (at the edge's end when on one) and carry nothing further; the
    claims are paid by what the robots really do. The returned satisfaction
    belongs to the returned executed plan: when an executor returns it with
    another (edited) executed plan, catlas.run recomputes it from that plan
    (its J_sat on the stocks it declares, each claim paid by what is
    there)."""
    outcome = cast(Outcome, _catlas.simulate(scenario, plan, rng,
                                             pickup=pickup, stops=stops))
    outcome["satisfaction"] = _SimulatedSatisfaction(
        outcome["satisfaction"], outcome["executed"])
    return outcome


#: What catlas.repair returns: {"plan": Plan, "repairs": [record, ...]}.
Repaired = Dict[str, Any]


@_keywords
def repair(scenario: Scenario, plan: Union[Plan, Path],
           belief: Optional[Belief], rng: Union[Random, int], *,
           iteration: int = 0, alpha: Optional[float] = None,
           exploration_weight: Optional[float] = None,
           risk: Optional[float] = None, max_repairs: int = 5,
           time_limit: Optional[float] = None,
           threads: Optional[int] = None) -> Repaired:
    """Repair during execution, for an executor of your own: the plan
    executed against scenario.truth (what the robots really find: give the
    world you found, e.g. sc.with_truth(found)) and, from the first
    departure from the plan on, replanned from where the robots stand, as
    catlas.run's built-in repairing simulator does (docs/formulation.md
    section 11, "Repair during execution"). Returns {'plan': the plan the
    robots should follow (the plan itself when nothing departs or no repair
    is taken; status 'repaired' otherwise), 'repairs': one record per
    repair round, as the result file's "repairs" (time, trigger, status,
    accepted, expected_before/after, satisfaction_before/after,
    satisfaction_planned_rest, solve_seconds)}.

    A departure is a pickup that finds less than the plan took there, and,
    in a scenario with travel uncertainty, a robot late, stopped at a closed
    edge or broken down, as the scenario's travel model draws them from rng
    (the draw catlas.simulate makes next from the same generator). belief:
    what the round planned on (the executor's belief; None: the scenario's
    prior). rng: a catlas.Random (not advanced: pass the same one to
    catlas.simulate afterwards) or an int seed; the robots' measurements
    of the executed prefix, which the repair learns from, are drawn from a
    copy of it. iteration: the loop's round, for alpha = loop.alpha *
    loop.decay**iteration (alpha= gives it directly); exploration_weight,
    risk, time_limit and threads default to the scenario's settings;
    max_repairs: at most that many repair rounds (0: none). The GIL is
    released while it solves. Return the records as the executor's
    "repairs" with catlas.run(..., repair=True) to have them in the run's
    records."""
    return cast(Repaired, _catlas.repair(
        scenario, plan, belief, rng, iteration=iteration, alpha=alpha,
        exploration_weight=exploration_weight, risk=risk,
        max_repairs=max_repairs, time_limit=time_limit, threads=threads))


@_keywords
def run(scenario: Scenario, *, seed: Optional[int] = None,
        max_iterations: Optional[int] = None,
        executor: Optional[Executor] = None,
        on_iteration: Optional[Callable[[Dict[str, Any]], Any]] = None,
        time_limit: Optional[float] = None, threads: Optional[int] = None,
        exploration_weight: Optional[float] = None, oracle: bool = False,
        risk: Optional[float] = None, repair: Optional[bool] = None,
        journal: Optional[Path] = None, resume: Optional[Path] = None,
        progress: Progress = False,
        travel_risk: Optional[float] = None,
        heuristic: Optional[bool] = None,
        until_cases: Optional[bool] = None,
        until_search: Optional[bool] = None) -> RunResult:
    """The iterative loop, as ``catlas run`` does: plan on the belief,
    execute, observe, update the Kalman filters, decay alpha, until the
    planned satisfaction is stable and executed as planned.

    seed, max_iterations, time_limit (per round), threads and
    exploration_weight default to the scenario's settings; oracle=True ends
    with a round planned on the truth; risk: the risk level of the planning
    stocks (catlas run --risk); repair: repair during execution (default on
    with the built-in simulator, off with an executor; with an executor,
    True records the repairs it reports, its result's 'repairs' from
    catlas.repair). executor(plan, belief) replaces the built-in simulator
    and returns {'executed', 'observations', ...} (docs/python.md,
    "Executors"); on_iteration(record)
    sees every iteration's record and stops the run by returning False.
    progress=True prints the CLI's progress line of every iteration on
    stderr; a callable gets each line; a tqdm bar (anything with update())
    advances by one per iteration with the line as its postfix (its total
    set to max_iterations when None). journal: a path written after every
    iteration (catlas run -o); resume: a journal to go on with (catlas run
    --resume); travel_risk: plan each round on durations under which it
    succeeds with probability >= 1 - travel_risk (catlas run --travel-risk);
    heuristic, until_cases and until_search: the search of every round, as
    in catlas.plan (catlas run --heuristic, --until-cases, --until-search).
    Ctrl-C stops after the current iteration and raises KeyboardInterrupt
    with the partial RunResult in its .result."""
    execute: Any = executor
    if executor is not None and callable(executor):
        user = executor

        def checked(plan: Plan, belief: Belief) -> Outcome:
            return cast(Outcome, _fresh(user(plan, belief), plan, scenario))
        execute = functools.update_wrapper(checked, user)
    return _catlas.run(
        scenario, seed=seed, max_iterations=max_iterations, executor=execute,
        on_iteration=on_iteration, time_limit=time_limit, threads=threads,
        exploration_weight=exploration_weight, oracle=oracle, risk=risk,
        repair=repair, journal=journal, resume=resume,
        progress=None if progress is False else progress,
        travel_risk=travel_risk, heuristic=heuristic, until_cases=until_cases,
        until_search=until_search)


# ---- what the classes have in Python ---------------------------------------

_RECORD_COLUMNS = ["iteration", "alpha", "status", "best_bound", "gap",
                   "satisfaction_planned", "satisfaction_executed",
                   "exploration"]


def _to_dataframe(self: RunResult, *, timings: bool = True) -> Any:
    """The iterations as a pandas.DataFrame, one row per iteration: the
    records of the result file with their dicts flattened into columns
    ('estimation_error.h1', 'truth_total.h1', ...), 'repairs' the number of
    repairs (with repair on) and 'variance.h1', the total variance of the
    belief the round planned on. Needs pandas (pip install pandas, or
    Debian's python3-pandas): ImportError without it."""
    try:
        pandas = importlib.import_module("pandas")
    except ImportError as error:
        raise ImportError(
            "RunResult.to_dataframe() needs pandas, which this Python does "
            "not have (pip install pandas, or apt install python3-pandas); "
            "without it, RunResult.iterations has the same records as "
            "dicts") from error
    resources = self.scenario.resources
    variance = self.variance
    rows: List[Dict[str, Any]] = []
    for i, record in enumerate(self.to_dict(timings=timings)["iterations"]):
        row: Dict[str, Any] = {}
        for key, value in record.items():
            if key == "repairs":
                row["repairs"] = len(value)
            elif isinstance(value, dict):
                for name, item in value.items():
                    row[f"{key}.{name}"] = item
            else:
                row[key] = value
        for h, name in enumerate(resources):
            row[f"variance.{name}"] = float(variance[i, h].sum())
        rows.append(row)
    columns = list(_RECORD_COLUMNS)
    columns += [f"estimation_error.{h}" for h in resources]
    columns += ["uncertainty_total", "states_observed"]
    columns += [f"truth_total.{h}" for h in resources]
    columns += ["variables", "constraints"]
    if timings:
        columns += ["solve_seconds", "build_seconds"]
    columns += [f"variance.{h}" for h in resources]
    for row in rows:
        columns += [key for key in row if key not in columns]
    return pandas.DataFrame(rows, columns=columns)


_PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
            "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"]


def _escape(text: str) -> str:
    return (text.replace("&", "&amp;").replace("<", "&lt;")
            .replace(">", "&gt;").replace('"', "&quot;"))


def _plan_svg(self: Plan) -> str:
    """The plan over time as SVG, for notebooks: one row per robot, one
    column per time step with the state (a bar while on an edge), a dot
    under the steps at which the robot departs with a load; the map with
    the trajectories needs the scenario: catlas.render(scenario,
    plan=plan)."""
    robots = self.robots
    steps = self.horizon + 1
    cell = max(4.0, min(28.0, 900.0 / max(steps, 1)))
    left, top, row = 70.0, 22.0, 24.0
    width = left + cell * steps + 10
    height = top + row * len(robots) + 10
    classes: List[str] = []
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" '
           f'height="{height:.0f}" font-family="sans-serif" font-size="9">']
    out.append(f'<text x="4" y="12">plan, K = {self.horizon}'
               f'{", " + _escape(self.status) if self.status else ""}</text>')
    for k in range(0, steps, max(1, steps // 10)):
        out.append(f'<text x="{left + k * cell:.1f}" y="{top - 2:.0f}">'
                   f'{k}</text>')
    for j, robot in enumerate(robots):
        if robot["class"] not in classes:
            classes.append(robot["class"])
        color = _PALETTE[classes.index(robot["class"]) % len(_PALETTE)]
        y = top + j * row
        out.append(f'<text x="4" y="{y + 14:.0f}">{_escape(robot["id"])}'
                   '</text>')
        departures = {c["t"] for c in robot["carry"] if c["amounts"]}
        for k, step in enumerate(robot["timeline"][:steps]):
            x = left + k * cell
            if isinstance(step, dict):  # on an edge
                out.append(f'<rect x="{x:.1f}" y="{y + 8:.1f}" '
                           f'width="{cell:.1f}" height="4" fill="{color}" '
                           'opacity="0.5"/>')
                continue
            out.append(f'<rect x="{x:.1f}" y="{y + 2:.1f}" '
                       f'width="{cell - 1:.1f}" height="16" fill="{color}" '
                       f'opacity="0.25"><title>{_escape(robot["id"])} at '
                       f'{_escape(step)}, t={k}</title></rect>')
            if cell >= 18:
                out.append(f'<text x="{x + 1:.1f}" y="{y + 13:.1f}">'
                           f'{_escape(step[:4])}</text>')
            if k in departures:
                out.append(f'<circle cx="{x + cell / 2:.1f}" '
                           f'cy="{y + 21:.1f}" r="2" fill="{color}"/>')
    out.append("</svg>")
    return "\n".join(out)


def _install() -> None:
    """Adds the Python methods to the extension's classes."""
    methods: List[Any] = [(RunResult, "to_dataframe", _to_dataframe),
                          (Plan, "_repr_svg_", _plan_svg)]
    for cls, name, function in methods:
        function.__name__ = name
        function.__qualname__ = f"{cls.__name__}.{name}"
        setattr(cls, name, _keywords(cast(Callable[..., Any], function)))


_install()
