// catlas.repair: repair during execution for a Python executor
// (docs/python.md, "Repair from an executor"), and the repair records as
// Python dicts both ways.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"
#include "catlas/solver.hpp"
#include "simulate.hpp"

namespace catlas::python {

namespace {

const char* kWhere = "<executor>";

[[noreturn]] void record_error(const std::string& id, const std::string& path,
                               const std::string& message) {
  throw InputError(id, SourceLocation{kWhere, 0, 0, path}, message);
}

// The entry `key` of a repair dict as a finite number; `fallback` when the
// dict has none.
double record_number(const py::dict& d, const char* key,
                     const std::string& path, double fallback) {
  if (!d.contains(key) || d[key].is_none()) return fallback;
  const std::optional<double> x = real_number(d[key]);
  if (!x)
    record_error("executor.type", path + "/" + key,
                 "expected a number, found " + type_name(d[key]));
  if (!std::isfinite(*x))
    record_error(
        "executor.value", path + "/" + key,
        "expected a finite number, found " + std::string(py::str(d[key])));
  return *x;
}

// The entry `key` of a repair dict as a whole number in [lo, hi].
int record_integer(const py::dict& d, const char* key, const std::string& path,
                   int lo, int hi) {
  const double x = record_number(d, key, path, lo);
  if (x != std::floor(x) || x < lo || x > hi)
    record_error("executor.value", path + "/" + key,
                 "expected a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], found " +
                     std::string(py::str(d[key])));
  return static_cast<int>(x);
}

std::string record_text(const py::dict& d, const char* key,
                        const std::string& path) {
  if (!d.contains(key) || d[key].is_none()) return "";
  if (!py::isinstance<py::str>(d[key]))
    record_error("executor.type", path + "/" + key,
                 "expected a str, found " + type_name(d[key]));
  return d[key].cast<std::string>();
}

// Refuses keys of `d` other than `known`.
void known_keys(const py::dict& d, const std::vector<std::string>& known,
                const std::string& path) {
  for (auto item : d) {
    const std::string key = py::str(item.first);
    bool ok = false;
    for (const std::string& k : known) ok = ok || k == key;
    if (ok) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    record_error("executor.unknown_key", path + json_pointer_key(key),
                 "unknown key \"" + key + "\" (expected " + list + ")");
  }
}

RepairRecord record_from_python(const Scenario& sc, py::handle value,
                                const std::string& path) {
  if (!py::isinstance<py::dict>(value))
    record_error("executor.type", path,
                 "expected a repair record (a dict as catlas.repair returns "
                 "them), found " +
                     type_name(value));
  const py::dict d = value.cast<py::dict>();
  known_keys(d,
             {"time", "trigger", "status", "accepted", "expected_before",
              "expected_after", "satisfaction_before", "satisfaction_after",
              "satisfaction_planned_rest", "stopped_by", "solve_seconds"},
             path);
  for (const char* key : {"time", "accepted"})
    if (!d.contains(key))
      record_error("executor.missing_key", path,
                   std::string("the repair record has no \"") + key + "\"");
  RepairRecord r;
  r.time = record_integer(d, "time", path, 0, sc.horizon);
  if (!PyBool_Check(d["accepted"].ptr()))
    record_error("executor.type", path + "/accepted",
                 "expected True or False, found " + type_name(d["accepted"]));
  r.accepted = d["accepted"].ptr() == Py_True;
  r.status = record_text(d, "status", path);
  r.stopped_by = record_text(d, "stopped_by", path);
  if (!r.stopped_by.empty() && r.stopped_by != "work" &&
      r.stopped_by != "time_limit" && r.stopped_by != "memory_limit")
    record_error("executor.value", path + "/stopped_by",
                 "expected \"work\", \"time_limit\", \"memory_limit\" or "
                 "nothing, found \"" +
                     r.stopped_by + "\"");
  r.expected_before = record_number(d, "expected_before", path, 0);
  r.expected_after = record_number(d, "expected_after", path, 0);
  r.satisfaction_before = record_number(d, "satisfaction_before", path, 0);
  r.satisfaction_after = record_number(d, "satisfaction_after", path, 0);
  r.satisfaction_planned =
      record_number(d, "satisfaction_planned_rest", path, 0);
  r.solve_seconds = record_number(d, "solve_seconds", path, 0);
  r.trigger_time = r.time;
  if (d.contains("trigger") && !d["trigger"].is_none()) {
    const std::string tp = path + "/trigger";
    if (!py::isinstance<py::dict>(d["trigger"]))
      record_error("executor.type", tp,
                   "expected the trigger {\"time\", \"robot\", \"state\", "
                   "\"resource\", \"expected\", \"found\", \"cause\"}, "
                   "found " +
                       type_name(d["trigger"]));
    const py::dict t = d["trigger"].cast<py::dict>();
    known_keys(
        t, {"time", "robot", "state", "resource", "expected", "found", "cause"},
        tp);
    r.trigger_time = record_integer(t, "time", tp, 0, sc.horizon);
    if (!t.contains("time")) r.trigger_time = r.time;
    r.robot = record_text(t, "robot", tp);
    bool known_robot = r.robot.empty();
    for (const Robot& robot : sc.robots)
      known_robot = known_robot || robot.id == r.robot;
    if (!known_robot)
      record_error("executor.unknown_robot", tp + "/robot",
                   "unknown robot \"" + r.robot + "\"");
    r.state = record_text(t, "state", tp);
    if (!r.state.empty() && sc.env.find_state(r.state) < 0)
      record_error("executor.unknown_state", tp + "/state",
                   "unknown state \"" + r.state + "\"");
    r.resource = record_text(t, "resource", tp);
    if (!r.resource.empty() && sc.find_resource(r.resource) < 0)
      record_error("executor.unknown_resource", tp + "/resource",
                   "unknown resource \"" + r.resource + "\"");
    r.expected = record_number(t, "expected", tp, 0);
    r.found = record_number(t, "found", tp, 0);
    const std::string cause = record_text(t, "cause", tp);
    if (!cause.empty()) r.cause = cause;
    if (r.cause != "shortfall" && r.cause != "late" && r.cause != "closed" &&
        r.cause != "breakdown")
      record_error("executor.value", tp + "/cause",
                   "expected \"shortfall\", \"late\", \"closed\" or "
                   "\"breakdown\", found \"" +
                       r.cause + "\"");
  }
  return r;
}

// The belief argument of catlas.repair: a catlas.Belief of this scenario's
// shape, or None for the scenario's prior.
Belief belief_argument(const Scenario& sc, py::handle value) {
  Belief prior = make_prior(sc);
  if (value.is_none()) return prior;
  if (!py::isinstance<BeliefView>(value))
    bad_argument("belief",
                 "expected a catlas.Belief (as the executor is "
                 "given) or None (the scenario's prior), found " +
                     type_name(value));
  Belief b = value.cast<const BeliefView&>().belief;
  const auto shape = [](const Eigen::MatrixXd& m) {
    return "(" + std::to_string(m.rows()) + ", " + std::to_string(m.cols()) +
           ")";
  };
  if (b.mean.rows() != prior.mean.rows() ||
      b.mean.cols() != prior.mean.cols() ||
      b.variance.rows() != prior.mean.rows() ||
      b.variance.cols() != prior.mean.cols())
    bad_argument("belief", "expected a belief of shape " + shape(prior.mean) +
                               " (resources, states), found " + shape(b.mean));
  // A belief without the travel counts (one read back from a pickle): the
  // prior's.
  if (b.travel.size() != prior.travel.size()) b.travel = prior.travel;
  return b;
}

// `plan`'s robots in the scenario's order (repair_plan takes robot j of the
// plan as robot j of the scenario); the monitor has checked that each is
// there once.
Plan in_scenario_order(const Scenario& sc, const Plan& plan) {
  Plan out = plan;
  out.robots.clear();
  for (const Robot& robot : sc.robots)
    for (const RobotPlan& r : plan.robots)
      if (r.id == robot.id) out.robots.push_back(r);
  return out;
}

py::dict repair_call(const Scenario& sc, py::handle plan_arg,
                     py::handle belief_arg, py::handle rng,
                     py::handle iteration, py::handle alpha,
                     py::handle exploration_weight, py::handle risk,
                     py::handle max_repairs, py::handle time_limit,
                     py::handle threads) {
  const Plan given = plan_argument(plan_arg);
  require_executable(monitor_plan(sc, given, declared_stocks(sc, given)),
                     "<plan>", "");
  const Plan plan = in_scenario_order(sc, given);
  const Belief belief = belief_argument(sc, belief_arg);
  std::mt19937_64 engine;
  if (py::isinstance<Random>(rng))
    engine = rng.cast<Random&>().engine;
  else
    engine.seed(static_cast<unsigned long long>(integer_argument(
        rng, "rng", 0, std::numeric_limits<long long>::max())));
  // The options of the loop's round `iteration`, as catlas.run gives them
  // to its repairing simulator.
  LoopOptions lo = loop_options(sc);
  if (!time_limit.is_none())
    lo.planner.solver.time_limit_s =
        number_argument(time_limit, "time_limit", 0, kMaxMagnitude, true);
  if (!threads.is_none())
    lo.planner.solver.threads =
        static_cast<int>(integer_argument(threads, "threads", 1, kMaxThreads));
  if (!exploration_weight.is_none())
    lo.settings.exploration_weight =
        non_negative(exploration_weight, "exploration_weight");
  if (!risk.is_none()) {
    const std::optional<double> eps = real_number(risk);
    if (!eps || !valid_risk(*eps))
      bad_argument("risk", "expected a number in [0, 0.5), found " +
                               std::string(py::str(risk)));
    lo.settings.risk = *eps;
  }
  RepairOptions ro;
  ro.planner = round_planner_options(
      lo,
      static_cast<int>(integer_argument(iteration, "iteration", 0, 1000000)));
  if (!alpha.is_none()) ro.planner.encoder.alpha = non_negative(alpha, "alpha");
  ro.risk = lo.settings.risk;
  ro.max_repairs =
      static_cast<int>(integer_argument(max_repairs, "max_repairs", 0, 1000));
  RepairedPlan repaired;
  {
    py::gil_scoped_release release;
    // One solver for every repair round of the call, as the repairing
    // simulator has one for its run.
    const std::unique_ptr<MilpSolver> solver = make_solver(ro.planner.solver);
    ro.solver = solver.get();
    repaired = repair_plan(sc, plan, belief, ro, engine);
  }
  py::dict out;
  out["plan"] = py::cast(repaired.plan);
  out["repairs"] = repair_dicts(sc, repaired.repairs);
  return out;
}

}  // namespace

py::list repair_dicts(const Scenario& sc,
                      const std::vector<RepairRecord>& records) {
  // As the result file writes them (to_json of a loop that repairs).
  LoopResult one;
  one.repair = true;
  one.iterations.emplace_back();
  one.iterations.back().repairs = records;
  return from_json_value(to_json(sc, 0, one)["iterations"][0]["repairs"]);
}

std::vector<RepairRecord> repairs_from_python(const Scenario& sc,
                                              py::handle value,
                                              const std::string& path) {
  if (!py::isinstance<py::list>(value) && !py::isinstance<py::tuple>(value))
    record_error(
        "executor.type", path,
        "expected a list of repair records, found " + type_name(value));
  std::vector<RepairRecord> out;
  size_t i = 0;
  for (auto item : value)
    out.push_back(
        record_from_python(sc, item, path + "/" + std::to_string(i++)));
  return out;
}

void bind_repair(py::module_& m) {
  m.def("repair", &repair_call, py::arg("scenario"), py::arg("plan"),
        py::arg("belief"), py::arg("rng"), py::kw_only(),
        py::arg("iteration") = 0, py::arg("alpha") = py::none(),
        py::arg("exploration_weight") = py::none(),
        py::arg("risk") = py::none(), py::arg("max_repairs") = 5,
        py::arg("time_limit") = py::none(), py::arg("threads") = py::none(),
        "repair(scenario, plan, belief, rng, *, iteration=0, alpha=None, "
        "exploration_weight=None, risk=None, max_repairs=5, time_limit=None, "
        "threads=None)\n--\n\n"
        "catlas.repair (the package's wrapper documents it).");
}

}  // namespace catlas::python
