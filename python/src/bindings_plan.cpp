// catlas.Plan, catlas.plan, catlas.check, catlas.render, catlas.simulate.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "catlas/execution.hpp"
#include "catlas/io.hpp"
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
  // travel uncertainty (issue 35): set in scenarios with it
  std::optional<double> success_probability;
  std::optional<bool> travel_risk_met;
};

std::string plan_text(const Plan& plan) { return to_json(plan).dump(2) + "\n"; }

Plan plan_from_text(const std::string& text, const std::string& file) {
  return plan_from_json(parse_json_text(text, file, "plan"), file);
}

std::string number_text(double x) {
  std::string s = py::str(py::float_(x));
  return s;
}

PlanOutcome plan_call(const Scenario& sc, py::handle stocks_arg,
                      py::handle omega_arg, double alpha,
                      py::handle exploration_weight, py::handle time_limit,
                      int threads, py::handle gap, double travel_penalty,
                      bool heuristic, bool verbose, py::handle travel_risk) {
  const Eigen::MatrixXd stocks = stocks_argument(sc, stocks_arg, nullptr);
  const Eigen::VectorXd omega = omega_argument(sc, omega_arg);
  if (!(alpha >= 0) || !std::isfinite(alpha))
    bad_argument("alpha", "expected a number >= 0");
  if (!(travel_penalty >= 0) || !std::isfinite(travel_penalty))
    bad_argument("travel_penalty", "expected a number >= 0");
  if (threads < 1) bad_argument("threads", "expected a number >= 1");
  PlannerOptions po;
  po.encoder.alpha = alpha;
  po.encoder.exploration_weight =
      exploration_weight.is_none()
          ? sc.loop.exploration_weight
          : non_negative(exploration_weight, "exploration_weight");
  po.encoder.travel_penalty = travel_penalty;
  po.solver.time_limit_s = time_limit.is_none()
                               ? sc.solver.time_limit_s
                               : non_negative(time_limit, "time_limit");
  po.solver.mip_gap =
      gap.is_none() ? sc.solver.mip_gap : non_negative(gap, "gap");
  po.solver.threads = threads;
  po.solver.log = verbose;
  po.heuristic_start = heuristic;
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
    if (sc.has_travel_uncertainty()) {
      // With travel uncertainty (issue 35): catlas plan --travel-risk.
      TravelRiskOptions tro;
      tro.eps = eps;
      const std::unique_ptr<MilpSolver> solver = make_solver(po.solver);
      travel = plan_with_travel_risk(sc, stocks, omega, po, *solver,
                                     model_law(sc), tro);
      r = travel->round;
    } else {
      r = plan_round(sc, stocks, omega, po);
    }
  }
  PlanOutcome out;
  if (travel && has_solution(r.solve.status)) {
    out.success_probability = travel->success_probability;
    if (eps >= 0) out.travel_risk_met = travel->met;
  }
  out.status = r.plan.status;
  out.reason = r.reason;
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
  if (py::hasattr(result, "to_dict") && py::hasattr(result, "iterations"))
    return to_json_value(result.attr("to_dict")(), "<result>");
  if (py::isinstance<py::dict>(result))
    return to_json_value(result, "<result>");
  if (is_path(result)) {
    file = path_text(result);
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
  if (!plan_arg.is_none())
    layers.plan = plan_argument(plan_arg, &layers.plan_file);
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
                  "A plan from the text of a plan file. Raises InputError "
                  "('plan.*', with line/column or JSON path).")
      .def_static(
          "from_dict",
          [](py::handle d) {
            return plan_from_json(to_json_value(d, "<plan>"), "<plan>");
          },
          py::arg("plan"), "A plan from a dict in the plan-file format")
      .def_static(
          "load", [](py::handle path) { return load_plan(path_text(path)); },
          py::arg("path"), "Reads a plan file")
      .def(
          "save",
          [](const Plan& p, py::handle path) { save_plan(p, path_text(path)); },
          py::arg("path"),
          "Writes the plan file (through a temporary file and a rename)")
      .def("to_json", &plan_text,
           "The text of the plan file (as catlas plan -o writes it)")
      .def(
          "to_dict", [](const Plan& p) { return from_json_value(to_json(p)); },
          "The plan-file JSON as a dict")
      .def_readonly("horizon", &Plan::horizon)
      .def_readonly("status", &Plan::status)
      .def_readonly("satisfaction", &Plan::satisfaction,
                    "J_sat the planner reported (None if not given)")
      .def_readonly("exploration", &Plan::exploration)
      .def_readonly("objective", &Plan::objective)
      .def_property_readonly(
          "robots",
          [](const Plan& p) { return from_json_value(to_json(p)["robots"]); },
          "Per robot: {'id', 'class', 'start', 'timeline', 'carry'}; a "
          "timeline entry is a state id or {'edge': [from, to]}")
      .def_property_readonly(
          "claims",
          [](const Plan& p) { return from_json_value(to_json(p)["claims"]); },
          "[{'task', 't', 'credit'}]")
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
  violation.def_readonly("id", &Violation::id)
      .def_readonly("robot", &Violation::robot, "Robot id, '' if none")
      .def_readonly("t", &Violation::t, "Time step, -1 if none")
      .def_readonly("message", &Violation::message)
      .def("__str__", &Violation::to_string)
      .def("__repr__", [](const Violation& v) {
        return "<catlas.Violation " + v.to_string() + ">";
      });

  py::class_<MonitorReport> report(
      m, "CheckReport", "The independent monitor's verdict on a plan");
  public_module(report);
  report.def_readonly("feasible", &MonitorReport::feasible)
      .def_readonly("violations", &MonitorReport::violations)
      .def_readonly("satisfaction", &MonitorReport::satisfaction,
                    "J_sat in [0, 1]")
      .def_readonly("satisfied", &MonitorReport::satisfied,
                    "The Boolean semantics hold (J_sat = 1)")
      .def_readonly("claim_credit", &MonitorReport::claim_credit,
                    "Credit counted per claim, in the plan's order")
      .def_property_readonly(
          "stocks",
          [](const MonitorReport& r) {
            const py::ssize_t K = static_cast<py::ssize_t>(r.stocks.size());
            const py::ssize_t H = K ? r.stocks[0].rows() : 0;
            const py::ssize_t Q = K ? r.stocks[0].cols() : 0;
            py::array_t<double> out({K, H, Q});
            auto view = out.mutable_unchecked<3>();
            for (py::ssize_t k = 0; k < K; ++k)
              for (py::ssize_t h = 0; h < H; ++h)
                for (py::ssize_t q = 0; q < Q; ++q)
                  view(k, h, q) = r.stocks[k](h, q);
            return out;
          },
          "Stocks after the replay, shape (horizon + 1, resources, states)")
      .def("__repr__", [](const MonitorReport& r) {
        return std::string("<catlas.CheckReport ") +
               (r.feasible ? "feasible" : "infeasible") + ", satisfaction " +
               number_text(r.satisfaction) + ", " +
               std::to_string(r.violations.size()) + " violations>";
      });

  py::class_<PlanOutcome> outcome(m, "PlanResult",
                                  "What catlas.plan found for one round");
  public_module(outcome);
  outcome
      .def_readonly("status", &PlanOutcome::status,
                    "'optimal', 'feasible' (a plan, at the time limit), "
                    "'infeasible', 'no_solution', 'unbounded' or "
                    "'solver_failed' (the solver failed; the plan, if any, "
                    "is the round's start or the waiting plan)")
      .def_readonly("reason", &PlanOutcome::reason,
                    "Why the status is 'solver_failed' (the solver's "
                    "reason), else ''")
      .def_readonly("plan", &PlanOutcome::plan, "The plan, None if none")
      .def_readonly("satisfaction", &PlanOutcome::satisfaction,
                    "J_sat of the plan (the monitor's), None without a plan")
      .def_readonly("exploration", &PlanOutcome::exploration,
                    "J_exp of the plan, None without a plan")
      .def_readonly("objective", &PlanOutcome::objective)
      .def_readonly("best_bound", &PlanOutcome::best_bound,
                    "The solver's bound on the objective")
      .def_readonly("gap", &PlanOutcome::gap)
      .def_readonly("check", &PlanOutcome::check,
                    "The monitor's report on the plan (against the stocks "
                    "planned on)")
      .def_readonly("nodes", &PlanOutcome::nodes)
      .def_readonly("solve_seconds", &PlanOutcome::solve_seconds)
      .def_readonly("build_seconds", &PlanOutcome::build_seconds)
      .def_readonly("variables", &PlanOutcome::variables)
      .def_readonly("constraints", &PlanOutcome::constraints)
      .def_readonly("integer_variables", &PlanOutcome::integer_variables)
      .def_readonly("success_probability", &PlanOutcome::success_probability,
                    "The probability that the plan is executed as planned "
                    "(travel durations, blocked edges, breakdowns); None in "
                    "a scenario without travel uncertainty")
      .def_readonly("travel_risk_met", &PlanOutcome::travel_risk_met,
                    "With travel_risk: whether success_probability >= 1 - "
                    "travel_risk; None otherwise")
      .def("__bool__", [](const PlanOutcome& o) { return o.plan.has_value(); })
      .def("__repr__", [](const PlanOutcome& o) {
        std::string s = "<catlas.PlanResult " + o.status;
        if (o.satisfaction)
          s += ", satisfaction " + number_text(*o.satisfaction);
        return s + ">";
      });

  m.def("plan", &plan_call, py::arg("scenario"), py::kw_only(),
        py::arg("stocks") = "truth", py::arg("omega") = "uniform",
        py::arg("alpha") = 0.0, py::arg("exploration_weight") = py::none(),
        py::arg("time_limit") = 10.0, py::arg("threads") = 1,
        py::arg("gap") = py::none(), py::arg("travel_penalty") = 0.0,
        py::arg("heuristic") = true, py::arg("verbose") = false,
        py::arg("travel_risk") = py::none(),
        "Plans one round (catlas plan): builds the MILP, solves it with CBC "
        "(the GIL released), decodes one trajectory per robot and re-scores "
        "the plan with the monitor. stocks: 'truth', 'zero', a file, a dict "
        "or an array (resources, states); omega: 'uniform', a file, a dict "
        "or an array (states,). exploration_weight and gap default to the "
        "scenario's. travel_risk: plan on durations under which the plan "
        "succeeds with probability >= 1 - travel_risk (catlas plan "
        "--travel-risk; default: the scenario's loop.travel_risk).");
  m.def("check", &check_call, py::arg("scenario"), py::arg("plan"),
        py::kw_only(), py::arg("stocks") = "truth",
        "Replays a plan (a Plan or a plan file) with the independent monitor "
        "(catlas check) against the truth, the stocks it declares ('plan') "
        "or given stocks.");
  m.def("render", &render_call, py::arg("scenario"), py::kw_only(),
        py::arg("plan") = py::none(), py::arg("stocks") = "truth",
        py::arg("omega") = py::none(), py::arg("title") = py::none(),
        py::arg("result") = py::none(), py::arg("html") = false,
        py::arg("time") = py::none(),
        "The SVG text of the map (catlas render): the stocks ('truth', "
        "'plan', None, or given), an uncertainty map (omega) and a plan's "
        "trajectories, or with time=K the plan's frame at step K; or, with "
        "result= (a RunResult, its dict or a result file), the run's curves. "
        "html=True: the HTML text of the viewer (catlas render -o "
        "view.html) of the plan, replayed from the stocks, or of the run "
        "(result= a RunResult).");
  bind_simulate(m);
}

}  // namespace catlas::python
