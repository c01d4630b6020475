// catlas.Plan, catlas.plan, catlas.check, catlas.render, catlas.simulate.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "catlas/execution.hpp"
#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/render.hpp"
#include "catlas/travel.hpp"
#include "simulate.hpp"

namespace catlas::python {

namespace {

// What catlas.plan returns.
struct PlanOutcome {
  std::string status;
  std::string reason;
  std::optional<double> satisfaction, exploration, objective, best_bound, gap;
  long long nodes = 0;
  double solve_seconds = 0, build_seconds = 0;
  int variables = 0, constraints = 0, integer_variables = 0;
  std::optional<Plan> plan;
  std::optional<MonitorReport> check;
  // travel uncertainty: set in scenarios with it
  std::optional<double> success_probability;
  std::optional<bool> travel_risk_met;
  // For pictures: the scenario and the stocks the round planned on.
  std::shared_ptr<const Scenario> scenario;
  Eigen::MatrixXd stocks;
  nlohmann::json options;  // the settings the round was planned with
};

std::string plan_text(const Plan& plan) { return to_json(plan).dump(2) + "\n"; }

// Text given in Python without a file name is located at "<string>".
std::string text_name(const std::string& file) {
  return file.empty() ? "<string>" : file;
}

Plan plan_from_text(const std::string& text, const std::string& file) {
  const std::string name = text_name(file);
  return plan_from_json(parse_json_text(text, name, "plan"), name);
}

std::string number_text(double x) {
  std::string s = py::str(py::float_(x));
  return s;
}

PlanOutcome plan_call(const Scenario& sc, py::handle stocks_arg,
                      py::handle omega_arg, py::handle alpha,
                      py::handle exploration_weight, py::handle time_limit,
                      py::handle threads, py::handle gap,
                      py::handle travel_penalty, py::handle heuristic,
                      bool verbose, py::handle travel_risk,
                      py::handle until_cases, py::handle until_search) {
  const Eigen::MatrixXd stocks = stocks_argument(sc, stocks_arg, nullptr);
  const Eigen::VectorXd omega = omega_argument(sc, omega_arg);
  // The scenario's settings (exploration weight, solver, search switches),
  // as catlas plan, where not given; the ranges of catlas plan's options
  // (docs/limits.md).
  PlannerOptions po = planner_options(sc);
  po.encoder.alpha = non_negative(alpha, "alpha");
  if (!exploration_weight.is_none())
    po.encoder.exploration_weight =
        non_negative(exploration_weight, "exploration_weight");
  po.encoder.travel_penalty = non_negative(travel_penalty, "travel_penalty");
  if (!time_limit.is_none())
    po.solver.time_limit_s =
        number_argument(time_limit, "time_limit", 0, kMaxMagnitude, true);
  if (!gap.is_none()) po.solver.mip_gap = non_negative(gap, "gap");
  if (!threads.is_none())
    po.solver.threads =
        static_cast<int>(integer_argument(threads, "threads", 1, kMaxThreads));
  po.solver.log = verbose;
  po.heuristic_start =
      switch_argument(heuristic, "heuristic", po.heuristic_start);
  po.until_cases = switch_argument(until_cases, "until_cases", po.until_cases);
  po.until_whole_search =
      switch_argument(until_search, "until_search", po.until_whole_search);
  double eps = sc.loop.travel_risk;
  if (!travel_risk.is_none()) {
    const std::optional<double> given = real_number(travel_risk);
    if (!given || !valid_travel_risk(*given))
      bad_argument("travel_risk", "expected a number in [0, 1), found " +
                                      std::string(py::str(travel_risk)));
    eps = *given;
  }
  PlanningResult r;
  std::optional<TravelPlanning> travel;
  {
    py::gil_scoped_release release;
    r = plan_one_round(sc, stocks, omega, po, eps, travel);
  }
  PlanOutcome out;
  if (travel && has_solution(r.solve.status)) {
    out.success_probability = travel->success_probability;
    if (eps >= 0) out.travel_risk_met = travel->met;
  }
  out.status = r.plan.status;
  out.reason = r.reason;
  if (r.solve.status == SolveStatus::kInfeasible)  // catlas plan's reason:
    for (const std::string& why : scenario_warnings(sc))
      out.reason += (out.reason.empty() ? "" : "\n") + why;
  out.scenario = std::make_shared<const Scenario>(sc);
  out.stocks = stocks;
  out.options = {{"alpha", po.encoder.alpha},
                 {"exploration_weight", po.encoder.exploration_weight},
                 {"travel_penalty", po.encoder.travel_penalty},
                 {"time_limit", po.solver.time_limit_s},
                 {"gap", po.solver.mip_gap},
                 {"threads", po.solver.threads},
                 {"isolate", po.solver.isolate},
                 {"heuristic", po.heuristic_start},
                 {"until_cases", po.until_cases},
                 {"until_search", po.until_whole_search}};
  out.nodes = r.solve.nodes;
  out.solve_seconds = r.solve_seconds;
  out.build_seconds = r.build_seconds;
  out.variables = r.variables;
  out.constraints = r.rows;
  out.integer_variables = r.integers;
  if (has_solution(r.solve.status)) {
    out.satisfaction = r.satisfaction;
    out.exploration = r.exploration;
    out.objective = r.solve.objective;
    out.best_bound = r.solve.best_bound;
    out.gap = r.solve.gap;
    out.plan = std::move(r.plan);
    out.check = std::move(r.check);
  }
  return out;
}

MonitorReport check_call(const Scenario& sc, py::handle plan_arg,
                         py::handle stocks_arg) {
  const Plan plan = plan_argument(plan_arg);
  const Eigen::MatrixXd initial = stocks_argument(sc, stocks_arg, &plan);
  py::gil_scoped_release release;
  return monitor_plan(sc, plan, initial);
}

// The result-file JSON of a catlas.RunResult, a dict or a result file.
nlohmann::json result_json(py::handle result, std::string& file) {
  file = "<result>";
  if (py::hasattr(result, "to_dict") && py::hasattr(result, "iterations"))
    return to_json_value(result.attr("to_dict")(), file);
  if (py::isinstance<py::dict>(result)) return to_json_value(result, file);
  if (is_path(result)) {
    file = path_text(result, "result");
    return parse_json_text(read_text_file(file), file, "render");
  }
  bad_argument("result",
               "expected a catlas.RunResult, a dict or a result file name");
}

std::string render_call(const Scenario& sc, py::handle plan_arg,
                        py::handle stocks_arg, py::handle omega_arg,
                        const std::optional<std::string>& title,
                        py::handle result, bool html,
                        const std::optional<int>& time) {
  if (html && time)
    bad_argument("time", "draws an SVG frame; the viewer has its slider");
  if (html && !result.is_none()) {
    // The viewer of a run: the RunResult has its plans.
    if (!plan_arg.is_none() || !omega_arg.is_none())
      bad_argument("result", "plan and omega do not apply to a run's viewer");
    if (!py::hasattr(result, "_viewer_html"))
      bad_argument("result",
                   "the viewer of a run needs the catlas.RunResult itself "
                   "(it holds the plans)");
    return result.attr("_viewer_html")(title).cast<std::string>();
  }
  if (!result.is_none()) {
    if (time) bad_argument("time", "applies to a plan, not to a run's curves");
    if (!plan_arg.is_none() || !omega_arg.is_none() ||
        !(py::isinstance<py::str>(stocks_arg) &&
          stocks_arg.cast<std::string>() == "truth"))
      bad_argument("result",
                   "plan, stocks and omega apply to maps, not to a run's "
                   "curves");
    std::string file;
    const nlohmann::json j = result_json(result, file);
    return render_run_svg(j, file);
  }
  MapLayers layers;
  if (title) layers.title = *title;
  if (!plan_arg.is_none()) {
    layers.plan_file = "<plan>";  // a file's name replaces it
    layers.plan = plan_argument(plan_arg, &layers.plan_file);
  }
  if (stocks_arg.is_none() || (py::isinstance<py::str>(stocks_arg) &&
                               stocks_arg.cast<std::string>() == "none")) {
    // no stocks drawn
  } else {
    layers.stocks =
        stocks_argument(sc, stocks_arg, layers.plan ? &*layers.plan : nullptr,
                        /*validate=*/false);
    if (py::isinstance<py::str>(stocks_arg)) {
      const std::string s = stocks_arg.cast<std::string>();
      if (s == "truth") layers.stocks_caption = "truth";
      if (s == "plan") layers.stocks_caption = "the plan's stocks";
    }
  }
  if (!omega_arg.is_none()) layers.omega = omega_argument(sc, omega_arg);
  if ((html || time) && !layers.plan)
    bad_argument("plan", html ? "the viewer needs a plan (or result=)"
                              : "a frame at a time step needs a plan");
  if ((html || time) && !layers.stocks)
    bad_argument("stocks",
                 "a plan over time is replayed from stocks: 'truth', 'plan' "
                 "or given ones");
  if (html) {
    ViewerInput input;
    if (title) input.title = *title;
    ViewerIteration it;
    it.label = "plan";
    it.planned = ViewerPlan{*layers.plan, *layers.stocks, layers.plan_file};
    it.omega = layers.omega;
    input.iterations.push_back(std::move(it));
    return render_viewer_html(sc, input);
  }
  layers.time = time;
  return render_map_svg(sc, layers);
}

// The robots' states over time (Plan.positions).
py::array_t<long long> plan_positions(const Plan& p, const Scenario& sc) {
  const py::ssize_t n = static_cast<py::ssize_t>(p.robots.size());
  const py::ssize_t steps = static_cast<py::ssize_t>(p.horizon) + 1;
  if (p.horizon < 0)
    throw InputError(
        "plan.horizon", SourceLocation{"<plan>", 0, 0, "/horizon"},
        "expected a horizon >= 0, found " + std::to_string(p.horizon));
  for (py::ssize_t j = 0; j < n; ++j)
    if (static_cast<py::ssize_t>(p.robots[j].timeline.size()) != steps)
      throw InputError(
          "plan.timeline_length",
          SourceLocation{"<plan>", 0, 0,
                         "/robots/" + std::to_string(j) + "/timeline"},
          "robot '" + p.robots[j].id + "' has " +
              std::to_string(p.robots[j].timeline.size()) +
              " timeline entries, expected horizon + 1 = " +
              std::to_string(steps));
  py::array_t<long long> out({n, steps});
  auto view = out.mutable_unchecked<2>();
  for (py::ssize_t j = 0; j < n; ++j) {
    const RobotPlan& robot = p.robots[j];
    const std::string where = "/robots/" + std::to_string(j) + "/timeline";
    for (py::ssize_t k = 0; k < steps; ++k) {
      const PlanStep& step = robot.timeline[k];
      if (step.on_edge()) {
        view(j, k) = -1;
        continue;
      }
      const int q = sc.env.find_state(step.state);
      if (q < 0)
        throw InputError(
            "plan.unknown_state",
            SourceLocation{"<plan>", 0, 0, where + "/" + std::to_string(k)},
            "the scenario '" + sc.name + "' has no state '" + step.state + "'");
      view(j, k) = q;
    }
  }
  return out;
}

py::list plan_carries(const Plan& p) {
  py::list out;
  for (const RobotPlan& robot : p.robots)
    for (const Carry& c : robot.carry)
      for (const auto& [resource, amount] : c.amounts) {
        py::dict d;
        d["robot"] = robot.id;
        d["t"] = c.t;
        d["from"] = c.from;
        d["to"] = c.to;
        d["resource"] = resource;
        d["amount"] = amount;
        out.append(d);
      }
  return out;
}

py::tuple report_state(const MonitorReport& r) {
  const py::ssize_t H = r.stocks.empty() ? 0 : r.stocks[0].rows();
  const py::ssize_t Q = r.stocks.empty() ? 0 : r.stocks[0].cols();
  return py::make_tuple(r.feasible, r.violations, r.satisfaction, r.satisfied,
                        r.claim_credit, stack_matrices(r.stocks, H, Q));
}

MonitorReport report_from_state(const py::tuple& t) {
  if (t.size() != 6) throw std::runtime_error("bad catlas.CheckReport state");
  MonitorReport r;
  r.feasible = t[0].cast<bool>();
  r.violations = t[1].cast<std::vector<Violation>>();
  r.satisfaction = t[2].cast<double>();
  r.satisfied = t[3].cast<bool>();
  r.claim_credit = t[4].cast<std::vector<double>>();
  r.stocks = unstack_matrices(t[5]);
  return r;
}

py::tuple outcome_state(const PlanOutcome& o) {
  return py::make_tuple(
      py::make_tuple(o.status, o.reason, o.satisfaction, o.exploration,
                     o.objective, o.best_bound, o.gap),
      py::make_tuple(o.nodes, o.solve_seconds, o.build_seconds, o.variables,
                     o.constraints, o.integer_variables),
      o.plan ? py::object(py::str(plan_text(*o.plan))) : py::none(),
      o.check ? py::object(report_state(*o.check)) : py::none(),
      o.scenario ? py::object(scenario_state(*o.scenario)) : py::none(),
      Eigen::MatrixXd(o.stocks), o.options.dump());
}

PlanOutcome outcome_from_state(const py::tuple& t) {
  if (t.size() != 7) throw std::runtime_error("bad catlas.PlanResult state");
  PlanOutcome o;
  const py::tuple a = t[0].cast<py::tuple>(), b = t[1].cast<py::tuple>();
  o.status = a[0].cast<std::string>();
  o.reason = a[1].cast<std::string>();
  o.satisfaction = a[2].cast<std::optional<double>>();
  o.exploration = a[3].cast<std::optional<double>>();
  o.objective = a[4].cast<std::optional<double>>();
  o.best_bound = a[5].cast<std::optional<double>>();
  o.gap = a[6].cast<std::optional<double>>();
  o.nodes = b[0].cast<long long>();
  o.solve_seconds = b[1].cast<double>();
  o.build_seconds = b[2].cast<double>();
  o.variables = b[3].cast<int>();
  o.constraints = b[4].cast<int>();
  o.integer_variables = b[5].cast<int>();
  if (!t[2].is_none())
    o.plan = plan_from_text(t[2].cast<std::string>(), "<pickle>");
  if (!t[3].is_none()) o.check = report_from_state(t[3].cast<py::tuple>());
  if (!t[4].is_none())
    o.scenario = std::make_shared<const Scenario>(
        scenario_from_state(t[4].cast<py::tuple>()));
  o.stocks = t[5].cast<Eigen::MatrixXd>();
  o.options = nlohmann::json::parse(t[6].cast<std::string>());
  return o;
}

std::string outcome_svg(const PlanOutcome& o) {
  if (!o.scenario) return "";
  MapLayers layers;
  layers.title = o.scenario->name + ": " + o.status;
  layers.plan = o.plan;
  if (o.stocks.size() > 0 || o.scenario->num_resources() == 0)
    layers.stocks = o.stocks;
  layers.stocks_caption = "stocks planned on";
  return render_map_svg(*o.scenario, layers);
}

}  // namespace

void bind_plan(py::module_& m) {
  py::class_<Plan> plan(
      m, "Plan",
      "A plan for one round (docs/plan-format.md): one timeline per robot, "
      "what each robot carries, the task claims and the stocks it relies "
      "on. Immutable: edit .to_dict() and make a new one with from_dict.");
  public_module(plan);
  plan.def_static("from_json", &plan_from_text, py::arg("text"),
                  py::arg("file") = "<string>",
                  "from_json(text, file='<string>')\n--\n\n"
                  "A plan from the text of a plan file. Raises InputError "
                  "('plan.*', with line/column or JSON path).")
      .def_static(
          "from_dict",
          [](py::handle d) {
            return plan_from_json(to_json_value(d, "<plan>"), "<plan>");
          },
          py::arg("plan"),
          "from_dict(plan)\n--\n\n"
          "A plan from a dict in the plan-file format (to_dict's)")
      .def_static(
          "load",
          [](py::handle path) { return load_plan(path_text(path, "path")); },
          py::arg("path"),
          "load(path)\n--\n\n"
          "Reads a plan file (str or os.PathLike)")
      .def(
          "save",
          [](const Plan& p, py::handle path) {
            save_plan(p, path_text(path, "path"));
          },
          py::arg("path"),
          "save(self, path)\n--\n\n"
          "Writes the plan file (through a temporary file and a rename)")
      .def("to_json", &plan_text,
           "to_json(self)\n--\n\n"
           "The text of the plan file (as catlas plan -o writes it)")
      .def(
          "to_dict", [](const Plan& p) { return from_json_value(to_json(p)); },
          "to_dict(self)\n--\n\n"
          "The plan-file JSON as a dict")
      .def("positions", &plan_positions, py::arg("scenario"),
           "positions(self, scenario)\n--\n\n"
           "Where the robots are: an int64 array of shape (robots, K + 1), "
           "one row per robot of the plan (in the plan's order, the "
           "scenario's for catlas's plans), the index of the state in "
           "scenario.states at every step, -1 while on an edge (the "
           "timeline's {'edge': [from, to]}). Raises InputError for a state "
           "the scenario does not have.")
      .def_readonly("horizon", &Plan::horizon,
                    "K: the timelines have K + 1 steps, 0 to K")
      .def_readonly("status", &Plan::status,
                    "The solver's status the plan was made with ('optimal', "
                    "...; 'executed' for what an execution reports; '' if "
                    "none)")
      .def_readonly("satisfaction", &Plan::satisfaction,
                    "J_sat the planner reported (None if not given)")
      .def_readonly("exploration", &Plan::exploration,
                    "J_exp the planner reported (None if not given)")
      .def_readonly("objective", &Plan::objective,
                    "The MILP's objective the planner reported (None if not "
                    "given)")
      .def_property_readonly(
          "robots",
          [](const Plan& p) { return from_json_value(to_json(p)["robots"]); },
          "Per robot: {'id', 'class', 'start', 'timeline', 'carry'}; a "
          "timeline entry is a state id or {'edge': [from, to]}")
      .def_property_readonly(
          "carries", &plan_carries,
          "What the robots carry, as records (one dict per carry and "
          "resource, e.g. for pandas.DataFrame): {'robot', 't' (the "
          "departure), 'from', 'to', 'resource', 'amount'}, by robot, then "
          "time")
      .def_property_readonly(
          "claims",
          [](const Plan& p) { return from_json_value(to_json(p)["claims"]); },
          "The task claims, as records: [{'task' (its index in the "
          "formula's tasks), 't' (the instance's start), 'credit'}]")
      .def_property_readonly(
          "stocks",
          [](const Plan& p) { return from_json_value(to_json(p)["stocks"]); },
          "{resource: {state: amount}}: the initial stocks it relies on")
      .def_property_readonly(
          "statistics",
          [](const Plan& p) { return from_json_value(p.statistics); },
          "The solver's figures (free-form)")
      .def("__eq__",
           [](const Plan& a, py::handle b) {
             return py::isinstance<Plan>(b) &&
                    to_json(a) == to_json(b.cast<Plan>());
           })
      .def("__repr__",
           [](const Plan& p) {
             std::string s = "<catlas.Plan horizon " +
                             std::to_string(p.horizon) + ", " +
                             std::to_string(p.robots.size()) + " robots";
             if (!p.status.empty()) s += ", " + p.status;
             if (p.satisfaction)
               s += ", satisfaction " + number_text(*p.satisfaction);
             return s + ">";
           })
      .def(py::pickle([](const Plan& p) { return plan_text(p); },
                      [](const std::string& text) {
                        return plan_from_text(text, "<pickle>");
                      }));
  plan.attr("__hash__") = py::none();

  py::class_<Violation> violation(m, "Violation",
                                  "One reason a plan is infeasible");
  public_module(violation);
  violation
      .def_readonly("id", &Violation::id,
                    "The stable id, e.g. 'monitor.no_edge'")
      .def_readonly("robot", &Violation::robot, "Robot id, '' if none")
      .def_readonly("t", &Violation::t, "Time step, -1 if none")
      .def_readonly("message", &Violation::message, "What is wrong")
      .def("__str__", &Violation::to_string)
      .def("__repr__",
           [](const Violation& v) {
             return "<catlas.Violation " + v.to_string() + ">";
           })
      .def(py::pickle(
          [](const Violation& v) {
            return py::make_tuple(v.id, v.robot, v.t, v.message);
          },
          [](const py::tuple& t) {
            if (t.size() != 4)
              throw std::runtime_error("bad catlas.Violation state");
            return Violation{t[0].cast<std::string>(), t[1].cast<std::string>(),
                             t[2].cast<int>(), t[3].cast<std::string>()};
          }));

  py::class_<MonitorReport> report(
      m, "CheckReport", "The independent monitor's verdict on a plan");
  public_module(report);
  report
      .def_readonly("feasible", &MonitorReport::feasible,
                    "No violation: the plan can be executed as written")
      .def_readonly("violations", &MonitorReport::violations,
                    "Every catlas.Violation found (empty when feasible)")
      .def_readonly("satisfaction", &MonitorReport::satisfaction,
                    "J_sat in [0, 1]")
      .def_readonly("satisfied", &MonitorReport::satisfied,
                    "The Boolean semantics hold (J_sat = 1)")
      .def_readonly("claim_credit", &MonitorReport::claim_credit,
                    "Credit counted per claim, in the plan's order")
      .def_property_readonly(
          "stocks",
          [](const MonitorReport& r) {
            const py::ssize_t H = r.stocks.empty() ? 0 : r.stocks[0].rows();
            const py::ssize_t Q = r.stocks.empty() ? 0 : r.stocks[0].cols();
            return stack_matrices(r.stocks, H, Q);
          },
          "Stocks after the replay, shape (horizon + 1, resources, states)")
      .def("__repr__",
           [](const MonitorReport& r) {
             return std::string("<catlas.CheckReport ") +
                    (r.feasible ? "feasible" : "infeasible") +
                    ", satisfaction " + number_text(r.satisfaction) + ", " +
                    std::to_string(r.violations.size()) + " violations>";
           })
      .def(py::pickle(&report_state, &report_from_state));

  py::class_<PlanOutcome> outcome(
      m, "PlanResult",
      "What catlas.plan found for one round (catlas plan's figures). "
      "bool(result) says whether there is a plan; in a notebook it shows "
      "as the map with the plan's trajectories.");
  public_module(outcome);
  outcome
      .def_readonly("status", &PlanOutcome::status,
                    "'optimal', 'feasible' (a plan, at the time limit), "
                    "'infeasible', 'no_solution', 'unbounded' or "
                    "'solver_failed' (the solver failed; the plan, if any, "
                    "is the round's start or the waiting plan)")
      .def_readonly("reason", &PlanOutcome::reason,
                    "What catlas plan prints as reason: why the status is "
                    "'solver_failed' (the solver's reason), or, when "
                    "'infeasible', the robots from whose start no walk is "
                    "at a state at step K (one line each); else ''")
      .def_readonly("plan", &PlanOutcome::plan, "The plan, None if none")
      .def_readonly("satisfaction", &PlanOutcome::satisfaction,
                    "J_sat of the plan (the monitor's), None without a plan")
      .def_readonly("exploration", &PlanOutcome::exploration,
                    "J_exp of the plan, None without a plan")
      .def_readonly("objective", &PlanOutcome::objective,
                    "The MILP's objective J_sat + w·α·J_exp (less the travel "
                    "penalty), None without a plan")
      .def_readonly("best_bound", &PlanOutcome::best_bound,
                    "The solver's bound on the objective, None without a "
                    "plan")
      .def_readonly("gap", &PlanOutcome::gap,
                    "The relative gap between objective and bound (inf "
                    "when unbounded below), None without a plan")
      .def_readonly("check", &PlanOutcome::check,
                    "The monitor's report on the plan (against the stocks "
                    "planned on), None without a plan")
      .def_readonly("nodes", &PlanOutcome::nodes,
                    "Branch-and-bound nodes CBC explored")
      .def_readonly("solve_seconds", &PlanOutcome::solve_seconds,
                    "Wall time of the solve, s")
      .def_readonly("build_seconds", &PlanOutcome::build_seconds,
                    "Wall time of building the MILP, s")
      .def_readonly("variables", &PlanOutcome::variables, "Columns of the MILP")
      .def_readonly("constraints", &PlanOutcome::constraints,
                    "Rows of the MILP")
      .def_readonly("integer_variables", &PlanOutcome::integer_variables,
                    "Integer columns of the MILP")
      .def_property_readonly(
          "options",
          [](const PlanOutcome& o) { return from_json_value(o.options); },
          "The settings the round was planned with: {'alpha', "
          "'exploration_weight', 'travel_penalty', 'time_limit', 'gap', "
          "'threads', 'isolate', 'heuristic', 'until_cases', "
          "'until_search'} (the "
          "scenario's where "
          "catlas.plan was not given them, as catlas plan)")
      .def_readonly("success_probability", &PlanOutcome::success_probability,
                    "The probability that the plan is executed as planned "
                    "(travel durations, blocked edges, breakdowns); None in "
                    "a scenario without travel uncertainty")
      .def_readonly("travel_risk_met", &PlanOutcome::travel_risk_met,
                    "With travel_risk: whether success_probability >= 1 - "
                    "travel_risk; None otherwise")
      .def("__bool__", [](const PlanOutcome& o) { return o.plan.has_value(); })
      .def("_repr_svg_", &outcome_svg,
           "_repr_svg_(self)\n--\n\n"
           "The map with the stocks planned on and the plan's trajectories "
           "(catlas.render), for notebooks")
      .def(
          "_repr_html_",
          [](const PlanOutcome& o) {
            std::string head =
                "<p><b>catlas.PlanResult</b> " + xml_escape(o.status);
            if (o.satisfaction)
              head += ", satisfaction " + number_text(*o.satisfaction);
            if (o.exploration)
              head += ", exploration " + number_text(*o.exploration);
            head += ", solve " + number_text(o.solve_seconds) + " s";
            if (!o.reason.empty()) head += "<br>" + xml_escape(o.reason);
            return head + "</p>\n" + outcome_svg(o);
          },
          "_repr_html_(self)\n--\n\n"
          "The status line and the map, for notebooks")
      .def(py::pickle(&outcome_state, &outcome_from_state))
      .def("__repr__", [](const PlanOutcome& o) {
        std::string s = "<catlas.PlanResult " + o.status;
        if (o.satisfaction)
          s += ", satisfaction " + number_text(*o.satisfaction);
        return s + ">";
      });

  m.def("plan", &plan_call, py::arg("scenario"), py::kw_only(),
        py::arg("stocks") = "truth", py::arg("omega") = "uniform",
        py::arg("alpha") = 0.0, py::arg("exploration_weight") = py::none(),
        py::arg("time_limit") = py::none(), py::arg("threads") = py::none(),
        py::arg("gap") = py::none(), py::arg("travel_penalty") = 0.0,
        py::arg("heuristic") = py::none(), py::arg("verbose") = false,
        py::arg("travel_risk") = py::none(),
        py::arg("until_cases") = py::none(),
        py::arg("until_search") = py::none(),
        "plan(scenario, *, stocks='truth', omega='uniform', alpha=0.0, "
        "exploration_weight=None, time_limit=None, threads=None, gap=None, "
        "travel_penalty=0.0, heuristic=None, verbose=False, "
        "travel_risk=None, until_cases=None, until_search=None)\n--\n\n"
        "catlas.plan (the package's wrapper documents it).");
  m.def("check", &check_call, py::arg("scenario"), py::arg("plan"),
        py::kw_only(), py::arg("stocks") = "truth",
        "check(scenario, plan, *, stocks='truth')\n--\n\n"
        "catlas.check (the package's wrapper documents it).");
  m.def("render", &render_call, py::arg("scenario"), py::kw_only(),
        py::arg("plan") = py::none(), py::arg("stocks") = "truth",
        py::arg("omega") = py::none(), py::arg("title") = py::none(),
        py::arg("result") = py::none(), py::arg("html") = false,
        py::arg("time") = py::none(),
        "render(scenario, *, plan=None, stocks='truth', omega=None, "
        "title=None, result=None, html=False, time=None)\n--\n\n"
        "catlas.render (the package's wrapper documents it).");
  bind_simulate(m);
  bind_repair(m);
}

}  // namespace catlas::python
