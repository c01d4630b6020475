// catlas.run and catlas.RunResult: the iterative loop (catlas run).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/loop.hpp"
#include "catlas/render.hpp"
#include "catlas/travel.hpp"
#include "simulate.hpp"

namespace catlas::python {

namespace {

// What catlas.run returns.
struct RunOutcome {
  std::shared_ptr<const Scenario> scenario;
  unsigned long long seed = 0;
  LoopResult result;
  std::string stop_reason;
  // By iteration: the variance of the belief the round planned on (NaN for
  // the iterations of a journal resumed, which does not keep them).
  std::vector<Eigen::MatrixXd> variance;

  nlohmann::json json(bool timings = true) const {
    return to_json(*scenario, seed, result, timings);
  }
};

py::object record_dict(const Scenario& sc, unsigned long long seed, bool repair,
                       const IterationRecord& record) {
  LoopResult one;
  one.repair = repair;
  one.iterations.push_back(record);
  return from_json_value(to_json(sc, seed, one)["iterations"][0]);
}

py::object plan_or_none(const Plan& plan) {
  return plan.robots.empty() ? py::object(py::none()) : py::cast(plan);
}

// The state of one catlas.run call, shared by the loop's hooks (each runs
// with the GIL taken back).
struct RunHooks {
  py::object executor;       // None: the built-in simulator
  py::object on_iteration;   // None: no callback
  py::object progress;       // None or False: no progress lines
  bool stop = false;         // on_iteration returned False
  bool interrupted = false;  // a KeyboardInterrupt arrived

  // Runs the Python signal handlers of signals that arrived meanwhile (e.g.
  // Ctrl-C during a solve): a KeyboardInterrupt becomes a stop request;
  // any other exception a handler raises ends the run.
  void poll_signals() {
    if (PyErr_CheckSignals() == 0) return;
    if (!PyErr_ExceptionMatches(PyExc_KeyboardInterrupt))
      throw py::error_already_set();
    PyErr_Clear();
    interrupted = true;
  }
};

RunOutcome run_call(const Scenario& sc, py::handle seed_arg,
                    py::handle max_iterations, py::object executor,
                    py::object on_iteration, py::handle time_limit,
                    py::handle threads, py::handle exploration_weight,
                    bool oracle, py::handle risk, py::handle repair,
                    py::handle journal, py::handle resume, py::object progress,
                    py::handle travel_risk, py::handle heuristic,
                    py::handle until_cases, py::handle until_search) {
  if (!executor.is_none() && !PyCallable_Check(executor.ptr()))
    bad_argument("executor", "expected a callable executor(plan, belief)");
  if (!on_iteration.is_none() && !PyCallable_Check(on_iteration.ptr()))
    bad_argument("on_iteration", "expected a callable on_iteration(record)");
  LoopOptions lo = loop_options(sc);
  if (!max_iterations.is_none())
    lo.settings.max_iterations = static_cast<int>(
        integer_argument(max_iterations, "max_iterations", 0, 1000000));
  if (!time_limit.is_none())
    lo.planner.solver.time_limit_s =
        number_argument(time_limit, "time_limit", 0, kMaxMagnitude, true);
  if (!threads.is_none())
    lo.planner.solver.threads =
        static_cast<int>(integer_argument(threads, "threads", 1, kMaxThreads));
  if (!exploration_weight.is_none())
    lo.settings.exploration_weight =
        non_negative(exploration_weight, "exploration_weight");
  lo.oracle = oracle;
  // The search switches: the scenario's unless given, as catlas run.
  lo.planner.heuristic_start =
      switch_argument(heuristic, "heuristic", lo.planner.heuristic_start);
  lo.planner.until_cases =
      switch_argument(until_cases, "until_cases", lo.planner.until_cases);
  lo.planner.until_whole_search = switch_argument(
      until_search, "until_search", lo.planner.until_whole_search);
  if (!risk.is_none()) {
    const std::optional<double> eps = real_number(risk);
    if (!eps || !valid_risk(*eps))
      bad_argument("risk", "expected a number in [0, 0.5), found " +
                               std::string(py::str(risk)));
    lo.settings.risk = *eps;
  }
  if (!travel_risk.is_none()) {
    const std::optional<double> eps = real_number(travel_risk);
    if (!eps || !valid_travel_risk(*eps))
      bad_argument("travel_risk", "expected a number in [0, 1), found " +
                                      std::string(py::str(travel_risk)));
    lo.settings.travel_risk = *eps;
  }
  // Repair during execution (catlas run --repair): on by default with the
  // built-in simulator, which then repairs; with a Python executor, off by
  // default, and on it records the repairs the executor reports (its
  // result's "repairs", e.g. from catlas.repair).
  if (!repair.is_none() && !PyBool_Check(repair.ptr()))
    bad_argument("repair",
                 "expected True or False, found " + type_name(repair));
  lo.repair = repair.is_none() ? executor.is_none() : repair.ptr() == Py_True;
  if (lo.repair)
    if (const auto why = repair_unsupported(sc)) {
      const std::string msg =
          "catlas.run: no repair during execution: " + *why +
          " (plans run as made; repair=False silences "
          "this)";
      if (PyErr_WarnEx(PyExc_UserWarning, msg.c_str(), 1) != 0)
        throw py::error_already_set();
    }
  unsigned long long seed = lo.settings.seed;
  if (!seed_arg.is_none())
    seed = static_cast<unsigned long long>(integer_argument(
        seed_arg, "seed", 0, std::numeric_limits<long long>::max()));

  // A journal (catlas run -o) and a resume from one (catlas run --resume):
  // the resumed run takes the journal's settings, and needs the built-in
  // simulator, whose random source the journal keeps.
  const std::string journal_path =
      journal.is_none() ? "" : path_text(journal, "journal");
  std::optional<LoopState> state;
  if (!resume.is_none()) {
    if (!seed_arg.is_none() || !max_iterations.is_none() ||
        !time_limit.is_none() || !threads.is_none() ||
        !exploration_weight.is_none() || oracle || !risk.is_none() ||
        !repair.is_none() || !travel_risk.is_none() || !heuristic.is_none() ||
        !until_cases.is_none() || !until_search.is_none())
      bad_argument("resume",
                   "a resumed run goes on with the settings of its journal: "
                   "leave out seed, max_iterations, time_limit, threads, "
                   "exploration_weight, oracle, risk, travel_risk, repair, "
                   "heuristic, until_cases and until_search");
    if (!executor.is_none())
      bad_argument("resume",
                   "a resumed run needs the built-in simulator (the journal "
                   "keeps its random source); pass no executor");
    const std::string path = path_text(resume, "resume");
    const nlohmann::json file =
        parse_json_text(read_text_file(path), path, "resume");
    if (!file.is_object() || !file.contains("resume") ||
        !file["resume"].is_object() || !file["resume"].contains("settings"))
      throw InputError("resume.finished", SourceLocation{path, 0, 0, {}},
                       "nothing to resume: the file has no \"resume\" "
                       "object (the run ended, or it is no journal)");
    apply_loop_settings(file["resume"]["settings"], path, lo);
    seed = lo.settings.seed;
    state = read_loop_state(sc, file, path);
    lo.resume = &state->result;
  }
  if (!progress.is_none() && !PyBool_Check(progress.ptr()) &&
      !py::hasattr(progress, "update") && !PyCallable_Check(progress.ptr()))
    bad_argument("progress",
                 "expected True, False, a callable progress(line) or a "
                 "tqdm-like bar (with update()), found " +
                     type_name(progress));
  if (progress.ptr() == Py_False) progress = py::none();
  RunHooks hooks{executor, on_iteration, progress};
  lo.stop_requested = [&hooks] {
    py::gil_scoped_acquire gil;
    hooks.poll_signals();
    return hooks.stop || hooks.interrupted;
  };
  std::mt19937_64 rng(seed);
  if (state) rng = state->rng;
  if (!journal_path.empty()) {
    nlohmann::json settings = loop_settings_to_json(lo);
    settings["scenario"] = sc.name;
    lo.on_progress = [&sc, &rng, seed, journal_path,
                      settings](const LoopResult& so_far) {
      nlohmann::json j = to_json(sc, seed, so_far);
      j["resume"] = loop_state_to_json(sc, so_far, rng, settings);
      write_text_file(journal_path, j.dump(2) + "\n");
    };
  }
  const WorldExecutor simulator = lo.repair && executor.is_none()
                                      ? repairing_simulator(rng, lo)
                                      : world_simulator(rng);
  std::vector<Eigen::MatrixXd> variance;
  if (state)
    variance.assign(
        state->result.iterations.size(),
        Eigen::MatrixXd::Constant(sc.num_resources(), sc.env.num_states(),
                                  std::numeric_limits<double>::quiet_NaN()));
  const WorldExecutor execute = [&](const Plan& plan, int iteration,
                                    const Belief& belief,
                                    const Scenario& world) {
    variance.push_back(belief.variance);
    if (hooks.executor.is_none())
      return simulator(plan, iteration, belief, world);
    py::gil_scoped_acquire gil;
    // A Ctrl-C during the solve stops the run after this iteration, not
    // inside the user's executor.
    hooks.poll_signals();
    py::object returned =
        hooks.executor(py::cast(plan), py::cast(belief_view(sc, belief)));
    ExecutionOutcome outcome = outcome_from_python(sc, returned, plan);
    if (!lo.repair && !outcome.repairs.empty())
      throw InputError("executor.repairs",
                       SourceLocation{"<executor>", 0, 0, "/repairs"},
                       "the executor reports repairs, but the run does not "
                       "record them: pass repair=True to catlas.run");
    return outcome;
  };
  if (!hooks.progress.is_none() && py::hasattr(hooks.progress, "update") &&
      py::hasattr(hooks.progress, "total") &&
      hooks.progress.attr("total").is_none())
    hooks.progress.attr("total") = lo.settings.max_iterations;
  const auto observer = [&](const IterationRecord& record) {
    py::gil_scoped_acquire gil;
    hooks.poll_signals();
    if (!hooks.progress.is_none()) {
      // The progress line of catlas run: on stderr, to a callable, or as
      // the postfix of a tqdm bar.
      const std::string line = progress_line(record);
      if (hooks.progress.ptr() == Py_True) {
        py::object err = py::module_::import("sys").attr("stderr");
        err.attr("write")(line + "\n");
        err.attr("flush")();
      } else if (py::hasattr(hooks.progress, "update")) {
        if (py::hasattr(hooks.progress, "set_postfix_str"))
          hooks.progress.attr("set_postfix_str")(line, false);
        hooks.progress.attr("update")(1);
      } else {
        hooks.progress(line);
      }
    }
    if (hooks.on_iteration.is_none()) return;
    try {
      py::object returned =
          hooks.on_iteration(record_dict(sc, seed, lo.repair, record));
      if (!returned.is_none()) {
        const int truth = PyObject_IsTrue(returned.ptr());
        if (truth < 0) throw py::error_already_set();
        if (truth == 0) hooks.stop = true;
      }
    } catch (py::error_already_set& e) {
      // Ctrl-C while the callback runs: the iteration is complete.
      if (!e.matches(PyExc_KeyboardInterrupt)) throw;
      hooks.interrupted = true;
    }
  };

  RunOutcome out;
  out.scenario = std::make_shared<const Scenario>(sc);
  out.seed = seed;
  {
    py::gil_scoped_release release;
    out.result = run_loop(sc, lo, execute, observer);
  }
  hooks.poll_signals();
  const auto& its = out.result.iterations;
  // A round without a plan executes nothing: it planned on the final belief.
  while (variance.size() < its.size())
    variance.push_back(out.result.belief.variance);
  variance.resize(its.size());
  out.variance = std::move(variance);
  if (hooks.interrupted)
    out.stop_reason = "interrupted";
  else if (out.result.interrupted)
    out.stop_reason = "stopped";
  else if (out.result.converged)
    out.stop_reason = "converged";
  else if (!its.empty() && its.back().plan.robots.empty())
    out.stop_reason = "no_plan";
  else
    out.stop_reason = "max_iterations";
  if (hooks.interrupted) {
    // KeyboardInterrupt, with the iterations done so far in .result.
    out.result.interrupted = true;
    const size_t done = its.size();
    py::object error =
        py::module_::import("builtins")
            .attr("KeyboardInterrupt")(
                "catlas.run stopped after " + std::to_string(done) +
                (done == 1 ? " iteration" : " iterations"));
    error.attr("result") = py::cast(std::move(out));
    PyErr_SetObject(PyExc_KeyboardInterrupt, error.ptr());
    throw py::error_already_set();
  }
  return out;
}

// A RunResult as pickle keeps it: the result file with the journal's
// resume object (every round's plans, stocks and omega, the belief, the
// truth), read back by read_loop_state, and what the journal does not hold.
py::tuple run_state(const RunOutcome& r) {
  nlohmann::json j = r.json();
  j["resume"] =
      loop_state_to_json(*r.scenario, r.result, std::mt19937_64(), {});
  const auto& res = r.result;
  const Eigen::Index H = r.scenario->num_resources();
  const Eigen::Index Q = r.scenario->env.num_states();
  return py::make_tuple(
      scenario_state(*r.scenario), r.seed, r.stop_reason, j.dump(),
      py::make_tuple(res.interrupted, res.repair, res.oracle_satisfaction,
                     res.oracle_plan
                         ? py::object(py::str(to_json(*res.oracle_plan).dump()))
                         : py::none()),
      stack_matrices(r.variance, H, Q));
}

RunOutcome run_from_state(const py::tuple& t) {
  if (t.size() != 6) throw std::runtime_error("bad catlas.RunResult state");
  RunOutcome r;
  r.scenario = std::make_shared<const Scenario>(
      scenario_from_state(t[0].cast<py::tuple>()));
  r.seed = t[1].cast<unsigned long long>();
  r.stop_reason = t[2].cast<std::string>();
  const nlohmann::json j = nlohmann::json::parse(t[3].cast<std::string>());
  r.result = read_loop_state(*r.scenario, j, "<pickle>").result;
  const py::tuple rest = t[4].cast<py::tuple>();
  r.result.interrupted = rest[0].cast<bool>();
  r.result.repair = rest[1].cast<bool>();
  r.result.oracle_satisfaction = rest[2].cast<std::optional<double>>();
  if (!rest[3].is_none())
    r.result.oracle_plan = plan_from_json(
        nlohmann::json::parse(rest[3].cast<std::string>()), "<pickle>");
  r.variance = unstack_matrices(t[5]);
  return r;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<RunOutcome> result(
      m, "RunResult",
      "What catlas.run did: one record per iteration (as in catlas run's "
      "result file), the plans, the final belief and the oracle round.");
  public_module(result);
  result
      .def_property_readonly(
          "iterations",
          [](const RunOutcome& r) {
            return from_json_value(r.json()["iterations"]);
          },
          "One dict per iteration, as in the result file: iteration, alpha, "
          "status, satisfaction_planned, satisfaction_executed, exploration, "
          "estimation_error {resource: error}, uncertainty_total, "
          "states_observed, truth_total {resource: amount}, variables, "
          "constraints, solve_seconds, build_seconds")
      .def_property_readonly(
          "converged", [](const RunOutcome& r) { return r.result.converged; },
          "The planned satisfaction was stable for `patience` iterations "
          "and executed as planned")
      .def_property_readonly(
          "interrupted",
          [](const RunOutcome& r) { return r.result.interrupted; },
          "Stopped before convergence or the last iteration (Ctrl-C, or "
          "on_iteration returned False)")
      .def_readonly("stop_reason", &RunOutcome::stop_reason,
                    "'converged', 'max_iterations', 'no_plan' (a round found "
                    "no plan), 'stopped' (on_iteration returned False) or "
                    "'interrupted' (KeyboardInterrupt)")
      .def_property_readonly(
          "scenario", [](const RunOutcome& r) { return Scenario(*r.scenario); },
          "The scenario the loop ran on (a copy)")
      .def_readonly("seed", &RunOutcome::seed,
                    "The seed of the built-in simulator's noise (the "
                    "scenario's unless given)")
      .def_property_readonly(
          "oracle_satisfaction",
          [](const RunOutcome& r) { return r.result.oracle_satisfaction; },
          "J_sat of the round planned on the truth (oracle=True), else None")
      .def_property_readonly(
          "oracle_plan",
          [](const RunOutcome& r) { return r.result.oracle_plan; },
          "The plan of the round planned on the truth (oracle=True), else "
          "None")
      .def_property_readonly(
          "belief",
          [](const RunOutcome& r) {
            return belief_view(*r.scenario, r.result.belief);
          },
          "The final belief")
      .def_property_readonly(
          "plans",
          [](const RunOutcome& r) {
            py::list out;
            for (const IterationRecord& it : r.result.iterations)
              out.append(plan_or_none(it.plan));
            return out;
          },
          "The plan of every iteration (None where a round found none)")
      .def_property_readonly(
          "executed",
          [](const RunOutcome& r) {
            py::list out;
            for (const IterationRecord& it : r.result.iterations)
              out.append(plan_or_none(it.executed));
            return out;
          },
          "What the executor reported for every iteration")
      .def_property_readonly(
          "stocks",
          [](const RunOutcome& r) {
            const auto& its = r.result.iterations;
            const py::ssize_t n = static_cast<py::ssize_t>(its.size());
            const py::ssize_t H = r.scenario->num_resources();
            const py::ssize_t Q = r.scenario->env.num_states();
            py::array_t<double> out({n, H, Q});
            auto view = out.mutable_unchecked<3>();
            for (py::ssize_t i = 0; i < n; ++i)
              for (py::ssize_t h = 0; h < H; ++h)
                for (py::ssize_t q = 0; q < Q; ++q)
                  view(i, h, q) = its[i].stocks(h, q);
            return out;
          },
          "The stocks each round planned on, shape (iterations, resources, "
          "states)")
      .def_property_readonly(
          "omega",
          [](const RunOutcome& r) {
            const auto& its = r.result.iterations;
            const py::ssize_t n = static_cast<py::ssize_t>(its.size());
            const py::ssize_t Q = r.scenario->env.num_states();
            py::array_t<double> out({n, Q});
            auto view = out.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < n; ++i)
              for (py::ssize_t q = 0; q < Q; ++q) view(i, q) = its[i].omega(q);
            return out;
          },
          "The uncertainty map each round planned with, shape (iterations, "
          "states)")
      .def_property_readonly(
          "variance",
          [](const RunOutcome& r) {
            return stack_matrices(r.variance, r.scenario->num_resources(),
                                  r.scenario->env.num_states());
          },
          "The variance of the belief each round planned on (before its "
          "observations; the mean is `stocks` without a risk level), shape "
          "(iterations, resources, states); NaN for the iterations of a "
          "resumed journal, which does not keep them")
      .def(
          "_repr_svg_",
          [](const RunOutcome& r) { return render_run_svg(r.json()); },
          "_repr_svg_(self)\n--\n\n"
          "The run's curves (catlas.render(sc, result=...)), for notebooks")
      .def(py::pickle(&run_state, &run_from_state))
      .def(
          "to_dict",
          [](const RunOutcome& r, bool timings) {
            return from_json_value(r.json(timings));
          },
          py::kw_only(), py::arg("timings") = true,
          "to_dict(self, *, timings=True)\n--\n\n"
          "The result file's JSON (catlas run -o) as a dict; without the "
          "solve and build times when timings is False")
      .def(
          "to_json",
          [](const RunOutcome& r, bool timings) {
            return r.json(timings).dump(2) + "\n";
          },
          py::kw_only(), py::arg("timings") = true,
          "to_json(self, *, timings=True)\n--\n\n"
          "The text of the result file (catlas run -o)")
      .def(
          "save",
          [](const RunOutcome& r, py::handle path) {
            write_text_file(path_text(path, "path"), r.json().dump(2) + "\n");
          },
          py::arg("path"),
          "save(self, path)\n--\n\n"
          "Writes the result file (catlas run -o)")
      .def(
          "report",
          [](const RunOutcome& r, py::handle directory) {
            std::vector<Plan> plans;
            for (const IterationRecord& it : r.result.iterations)
              plans.push_back(it.plan);
            const nlohmann::json record = r.json();
            const ViewerInput viewer =
                run_viewer_input(*r.scenario, record, r.result.iterations);
            write_run_report(path_text(directory, "directory"), *r.scenario,
                             record, plans, &r.result.belief, &viewer);
          },
          py::arg("directory"),
          "report(self, directory)\n--\n\n"
          "Writes the HTML report (catlas run --report DIR), with its "
          "viewer")
      .def(
          "_viewer_html",
          [](const RunOutcome& r, const std::optional<std::string>& title) {
            return render_viewer_html(
                *r.scenario,
                run_viewer_input(*r.scenario, r.json(), r.result.iterations,
                                 title.value_or("")));
          },
          py::arg("title") = py::none(),
          "_viewer_html(self, title=None)\n--\n\n"
          "The viewer's page (catlas.render(sc, result=self, html=True))")
      .def(
          "_repr_html_",
          [](const RunOutcome& r) {
            // The viewer in an iframe: its script runs apart from the
            // notebook's page.
            const std::string page = render_viewer_html(
                *r.scenario,
                run_viewer_input(*r.scenario, r.json(), r.result.iterations));
            return "<iframe srcdoc=\"" + xml_escape(page) +
                   "\" style=\"width:100%;height:760px;border:0\" "
                   "sandbox=\"allow-scripts\"></iframe>";
          },
          "_repr_html_(self)\n--\n\n"
          "The viewer, for notebooks")
      .def("__len__",
           [](const RunOutcome& r) { return r.result.iterations.size(); })
      .def("__repr__", [](const RunOutcome& r) {
        return "<catlas.RunResult " +
               std::to_string(r.result.iterations.size()) + " iterations, " +
               r.stop_reason + ">";
      });

  m.def("run", &run_call, py::arg("scenario"), py::kw_only(),
        py::arg("seed") = py::none(), py::arg("max_iterations") = py::none(),
        py::arg("executor") = py::none(), py::arg("on_iteration") = py::none(),
        py::arg("time_limit") = py::none(), py::arg("threads") = py::none(),
        py::arg("exploration_weight") = py::none(), py::arg("oracle") = false,
        py::arg("risk") = py::none(), py::arg("repair") = py::none(),
        py::arg("journal") = py::none(), py::arg("resume") = py::none(),
        py::arg("progress") = py::none(), py::arg("travel_risk") = py::none(),
        py::arg("heuristic") = py::none(), py::arg("until_cases") = py::none(),
        py::arg("until_search") = py::none(),
        "run(scenario, *, seed=None, max_iterations=None, executor=None, "
        "on_iteration=None, time_limit=None, threads=None, "
        "exploration_weight=None, oracle=False, risk=None, repair=None, "
        "journal=None, resume=None, progress=None, travel_risk=None, "
        "heuristic=None, until_cases=None, until_search=None)\n--\n\n"
        "catlas.run (the package's wrapper documents it).");
}

}  // namespace catlas::python
