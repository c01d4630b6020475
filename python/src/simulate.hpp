// What an executor returns (docs/python.md, "Executors"): the built-in
// simulator's outcome as a Python dict, and the dict a Python executor
// returns read back as an ExecutionOutcome.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"

namespace catlas::python {

// catlas.Random: the seeded generator the simulator draws its noise from.
struct Random {
  std::mt19937_64 engine;
};

// {"executed": Plan, "satisfaction": float, "observations": [{"class",
// "state", "resource", "value", "sigma"}], "states_observed": int}
py::dict outcome_dict(const Scenario& sc, const ExecutionOutcome& outcome);

// Reads an executor's return value (the same shape; "executed" defaults to
// `plan`, "satisfaction" to the monitor's J_sat of the executed plan on the
// stocks it declares, "states_observed" to the number of distinct observed
// states, an observation's "sigma" to its class's sensor noise, "repairs"
// to none). Throws
// InputError "executor.*" with the JSON path of the offending entry.
ExecutionOutcome outcome_from_python(const Scenario& sc, py::handle value,
                                     const Plan& plan);

// InputError listing the violations of the monitor's `report` that make a
// plan impossible to execute (bad trajectories, carries, claims, names; not
// the overdraws and claims that depend on the stocks), located at `where`
// and `path`.
void require_executable(const MonitorReport& report, const std::string& where,
                        const std::string& path);

// Repair records as the result file writes them (docs/result-format.md),
// one dict each.
py::list repair_dicts(const Scenario& sc,
                      const std::vector<RepairRecord>& records);
// The "repairs" of an executor's result read back (keys as repair_dicts
// writes them; "time" and "accepted" required); InputError "executor.*" at
// <executor> and `path`.
std::vector<RepairRecord> repairs_from_python(const Scenario& sc,
                                              py::handle value,
                                              const std::string& path);

// catlas.Random and catlas.simulate.
void bind_simulate(py::module_& m);
// catlas.repair.
void bind_repair(py::module_& m);

}  // namespace catlas::python
