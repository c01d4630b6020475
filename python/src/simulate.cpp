// catlas.simulate, catlas.Random, and what executors return.
#include "simulate.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/io.hpp"
#include "catlas/monitor.hpp"

namespace catlas::python {

namespace {

const char* kWhere = "<executor>";

[[noreturn]] void executor_error(const std::string& id, const std::string& path,
                                 const std::string& message) {
  throw InputError(id, SourceLocation{kWhere, 0, 0, path}, message);
}

// Violations that depend only on the stocks: a plan executed against other
// stocks than it declares may have them.
bool stock_dependent(const Violation& v) {
  return v.id == "monitor.overdraw" || v.id == "monitor.claim";
}

double number(py::handle value, const std::string& path, double lo, double hi,
              const std::string& expected) {
  const std::optional<double> x = real_number(value);
  if (!x)
    executor_error("executor.type", path,
                   "expected " + expected + ", found " + type_name(value));
  if (!std::isfinite(*x) || *x < lo || *x > hi)
    executor_error(
        "executor.value", path,
        "expected " + expected + ", found " + std::string(py::str(value)));
  return *x;
}

std::string name(py::handle value, const std::string& path) {
  if (!py::isinstance<py::str>(value))
    executor_error("executor.type", path,
                   "expected a name (str), found " + type_name(value));
  return value.cast<std::string>();
}

Observation observation(const Scenario& sc, py::handle value,
                        const std::string& path) {
  if (!py::isinstance<py::dict>(value))
    executor_error("executor.type", path,
                   "expected an observation {\"class\", \"state\", "
                   "\"resource\", \"value\", \"sigma\" (optional)}, found " +
                       type_name(value));
  py::dict d = value.cast<py::dict>();
  for (auto item : d) {
    const std::string key = py::str(item.first);
    if (key != "class" && key != "state" && key != "resource" &&
        key != "value" && key != "sigma")
      executor_error("executor.unknown_key", path + json_pointer_key(key),
                     "unknown key \"" + key +
                         "\" (expected class, state, resource, value, sigma)");
  }
  for (const char* key : {"class", "state", "resource", "value"})
    if (!d.contains(key))
      executor_error("executor.missing_key", path,
                     std::string("the observation has no \"") + key + "\"");
  Observation o;
  const std::string cls = name(d["class"], path + "/class");
  o.cls = sc.find_class(cls);
  if (o.cls < 0)
    executor_error("executor.unknown_class", path + "/class",
                   "unknown robot class \"" + cls + "\"");
  const std::string state = name(d["state"], path + "/state");
  o.state = sc.env.find_state(state);
  if (o.state < 0)
    executor_error("executor.unknown_state", path + "/state",
                   "unknown state \"" + state + "\"");
  const std::string resource = name(d["resource"], path + "/resource");
  o.resource = sc.find_resource(resource);
  if (o.resource < 0)
    executor_error("executor.unknown_resource", path + "/resource",
                   "unknown resource \"" + resource + "\"");
  o.value = number(d["value"], path + "/value", -INFINITY, INFINITY,
                   "a finite number");
  const std::vector<double>& sigma = sc.classes[o.cls].sensor.sigma;
  o.sigma = d.contains("sigma") ? number(d["sigma"], path + "/sigma", 0,
                                         INFINITY, "a noise sigma >= 0")
            : o.resource < static_cast<int>(sigma.size()) ? sigma[o.resource]
                                                          : 0.0;
  return o;
}

// The hooks of catlas.simulate(pickup=, stops=): what the user models.
ExecutionHooks simulate_hooks(const Scenario& sc, py::handle pickup,
                              py::handle stops) {
  ExecutionHooks hooks;
  if (!pickup.is_none()) {
    if (const std::optional<double> fraction = real_number(pickup)) {
      if (!(*fraction >= 0 && *fraction <= 1))
        bad_argument("pickup",
                     "expected a fraction in [0, 1] or a callable "
                     "pickup(event), found " +
                         std::string(py::str(pickup)));
      const double f = *fraction;
      hooks.pickup = [f](const Pickup& p) { return f * p.amount; };
    } else if (PyCallable_Check(pickup.ptr())) {
      py::object callback = py::reinterpret_borrow<py::object>(pickup);
      hooks.pickup = [callback](const Pickup& p) {
        py::dict event;
        event["robot"] = p.robot;
        event["t"] = p.t;
        event["state"] = p.state;
        event["resource"] = p.resource;
        event["amount"] = p.amount;
        event["available"] = p.available;
        py::object got = callback(event);
        const std::optional<double> x = real_number(got);
        if (!x || !std::isfinite(*x))
          bad_argument("pickup",
                       "pickup(event) must return the amount taken (a finite "
                       "number), found " +
                           std::string(py::repr(got)));
        return *x;
      };
    } else {
      bad_argument("pickup",
                   "expected a fraction in [0, 1] or a callable "
                   "pickup(event), found " +
                       type_name(pickup));
    }
  }
  if (!stops.is_none()) {
    if (!py::isinstance<py::dict>(stops))
      bad_argument("stops",
                   "expected a dict {robot: time}, found " + type_name(stops));
    for (auto item : stops.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        bad_argument("stops", "expected robot ids (str) as keys, found " +
                                  type_name(item.first));
      const std::string robot = item.first.cast<std::string>();
      hooks.stops[robot] = static_cast<int>(
          integer_argument(item.second, "stops", 0, sc.horizon));
    }
  }
  return hooks;
}

}  // namespace

// A claim's indivisible units that are fractional only because the claim
// is paid less than its credit (the same claim has a monitor.claim: the
// stocks or the robots' loads pay less), which the stocks decide as well.
bool units_of_a_short_claim(const MonitorReport& report, const Violation& v) {
  if (v.id != "monitor.claim_units") return false;
  const std::string claim = v.message.substr(0, v.message.find(':'));
  for (const Violation& w : report.violations)
    if (w.id == "monitor.claim" && w.t == v.t &&
        w.message.rfind(claim + " but ", 0) == 0)
      return true;
  return false;
}

void require_executable(const MonitorReport& report, const std::string& where,
                        const std::string& path) {
  std::vector<Diagnostic> problems;
  for (const Violation& v : report.violations)
    if (!stock_dependent(v) && !units_of_a_short_claim(report, v))
      problems.push_back(
          Diagnostic{v.id,
                     SourceLocation{where, 0, 0, path},
                     "the plan cannot be executed: " + v.to_string(),
                     {}});
  if (!problems.empty()) throw InputError(std::move(problems));
}

py::dict outcome_dict(const Scenario& sc, const ExecutionOutcome& outcome) {
  py::list observations;
  for (const Observation& o : outcome.observations) {
    py::dict d;
    d["class"] = sc.classes[o.cls].name;
    d["state"] = sc.env.state(o.state).id;
    d["resource"] = sc.resources[o.resource].name;
    d["value"] = o.value;
    d["sigma"] = o.sigma;
    observations.append(d);
  }
  py::dict out;
  out["executed"] = py::cast(outcome.executed);
  out["satisfaction"] = outcome.satisfaction;
  out["observations"] = observations;
  out["states_observed"] = outcome.states_observed;
  // Dynamics: what the plan left, for a scenario whose truth carries over.
  if (!sc.dynamics.reset && outcome.left.size() > 0)
    out["left"] = Eigen::MatrixXd(outcome.left);
  return out;
}

ExecutionOutcome outcome_from_python(const Scenario& sc, py::handle value,
                                     const Plan& plan) {
  if (!py::isinstance<py::dict>(value))
    executor_error("executor.type", "",
                   "expected the executor to return a dict {\"executed\": "
                   "Plan, \"observations\": [...]}, found " +
                       type_name(value));
  py::dict d = value.cast<py::dict>();
  for (auto item : d) {
    const std::string key = py::str(item.first);
    if (key != "executed" && key != "observations" && key != "satisfaction" &&
        key != "states_observed" && key != "left" && key != "repairs")
      executor_error("executor.unknown_key", json_pointer_key(key),
                     "unknown key \"" + key +
                         "\" (expected executed, observations, satisfaction, "
                         "states_observed, left, repairs)");
  }
  ExecutionOutcome out;
  if (d.contains("executed") && !d["executed"].is_none()) {
    py::object executed = d["executed"];
    if (py::isinstance<Plan>(executed))
      out.executed = executed.cast<Plan>();
    else if (py::isinstance<py::dict>(executed))
      out.executed = plan_from_json(
          to_json_value(executed, kWhere, "/executed"), "<executor>/executed");
    else
      executor_error("executor.type", "/executed",
                     "expected a catlas.Plan or a plan dict, found " +
                         type_name(executed));
  } else {
    out.executed = plan;
  }
  if (!d.contains("observations"))
    executor_error("executor.missing_key", "",
                   "the executor's result has no \"observations\" (a list, "
                   "maybe empty)");
  py::object observations = d["observations"];
  if (!py::isinstance<py::list>(observations) &&
      !py::isinstance<py::tuple>(observations))
    executor_error(
        "executor.type", "/observations",
        "expected a list of observations, found " + type_name(observations));
  size_t i = 0;
  std::set<int> states;
  for (auto item : observations) {
    out.observations.push_back(
        observation(sc, item, "/observations/" + std::to_string(i++)));
    states.insert(out.observations.back().state);
  }
  const MonitorReport report =
      monitor_plan(sc, out.executed, declared_stocks(sc, out.executed));
  require_executable(report, kWhere, "/executed");
  if (d.contains("satisfaction") && !d["satisfaction"].is_none()) {
    out.satisfaction = number(d["satisfaction"], "/satisfaction", 0, 1,
                              "a satisfaction in [0, 1]");
  } else if (!report.feasible) {
    executor_error("executor.satisfaction", "/executed",
                   "the executed plan is infeasible on the stocks it declares "
                   "(" +
                       report.violations.front().to_string() +
                       "): give \"satisfaction\" or declare the stocks "
                       "really found");
  } else {
    out.satisfaction = report.satisfaction;
  }
  // Dynamics: what the plan left (the loop carries it over without reset).
  if (d.contains("left") && !d["left"].is_none()) {
    if (py::isinstance<py::str>(d["left"]))
      executor_error("executor.type", "/left",
                     "expected what the plan left, an array (resources, "
                     "states) or a dict {resource: {state: amount}}, found a "
                     "str");
    out.left = stocks_argument(sc, d["left"], nullptr);
  }
  // The repairs the executor made (catlas.repair's records).
  if (d.contains("repairs") && !d["repairs"].is_none())
    out.repairs = repairs_from_python(sc, d["repairs"], "/repairs");
  if (d.contains("states_observed") && !d["states_observed"].is_none()) {
    const double count =
        number(d["states_observed"], "/states_observed", 0, sc.env.num_states(),
               "a whole number of states");
    if (count != std::floor(count))  // 2.7 was taken as 2
      executor_error("executor.value", "/states_observed",
                     "expected a whole number of states, found " +
                         std::string(py::str(d["states_observed"])));
    out.states_observed = static_cast<int>(count);
  } else {
    out.states_observed = static_cast<int>(states.size());
  }
  return out;
}

void bind_simulate(py::module_& m) {
  py::class_<Random> random(
      m, "Random",
      "The seeded generator (std::mt19937_64) the simulator draws its "
      "measurement noise from; the same seed gives the same noise.");
  public_module(random);
  random
      .def(py::init([](long long seed) {
             if (seed < 0) bad_argument("seed", "expected a seed >= 0");
             return Random{
                 std::mt19937_64(static_cast<unsigned long long>(seed))};
           }),
           py::arg("seed"),
           "__init__(self, seed)\n--\n\n"
           "A generator seeded with `seed` (an integer >= 0)")
      .def(py::pickle(
          [](const Random& r) {
            std::ostringstream out;
            out << r.engine;
            return out.str();
          },
          [](const std::string& text) {
            Random r;
            std::istringstream in(text);
            in >> r.engine;
            if (in.fail()) throw std::runtime_error("bad catlas.Random state");
            return r;
          }))
      .def("__repr__", [](const Random&) { return "<catlas.Random>"; });

  m.def(
      "_replayed_satisfaction",
      [](const Scenario& sc, const Plan& plan) {
        require_executable(monitor_plan(sc, plan, declared_stocks(sc, plan)),
                           kWhere, "/executed");
        Scenario world = sc;
        world.truth = declared_stocks(sc, plan);
        return execute_plan(world, plan).report.satisfaction;
      },
      py::arg("scenario"), py::arg("plan"),
      "_replayed_satisfaction(scenario, plan)\n--\n\n"
      "J_sat of an executed plan on the stocks it declares, every claim paid "
      "by what is there (the simulator's replay): catlas.run's satisfaction "
      "of an executed plan an executor edited after catlas.simulate");
  m.def(
      "simulate",
      [](const Scenario& sc, py::handle plan_arg, py::handle rng,
         py::handle pickup, py::handle stops) {
        const Plan plan = plan_argument(plan_arg);
        std::mt19937_64 local;
        std::mt19937_64* engine = &local;
        if (py::isinstance<Random>(rng))
          engine = &rng.cast<Random&>().engine;
        else
          local.seed(static_cast<unsigned long long>(integer_argument(
              rng, "rng", 0, std::numeric_limits<long long>::max())));
        require_executable(monitor_plan(sc, plan, declared_stocks(sc, plan)),
                           "<plan>", "");
        const ExecutionHooks hooks = simulate_hooks(sc, pickup, stops);
        // The loop's simulator (with reset, simulator_executor's results).
        return outcome_dict(
            sc, world_simulator(*engine, hooks)(plan, 0, make_prior(sc), sc));
      },
      py::arg("scenario"), py::arg("plan"), py::arg("rng"), py::kw_only(),
      py::arg("pickup") = py::none(), py::arg("stops") = py::none(),
      "simulate(scenario, plan, rng, *, pickup=None, stops=None)\n--\n\n"
      "The built-in simulator (what catlas.run uses by default): executes "
      "the plan against scenario.truth and lets the robots' sensors observe "
      "what they pass, with noise from rng (a catlas.Random, or a seed for a "
      "fresh one). Returns what an executor returns: {'executed': Plan, "
      "'satisfaction': float, 'observations': [{'class', 'state', "
      "'resource', 'value', 'sigma'}], 'states_observed': int}; for a "
      "scenario whose truth carries over (dynamics reset false) also "
      "'left', what the plan left (an array (resources, states)), and the "
      "robots observe that, a reading of 0 as exact.");
}

}  // namespace catlas::python
