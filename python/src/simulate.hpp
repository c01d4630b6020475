// What an executor returns (docs/python.md, "Executors"): the built-in
// simulator's outcome as a Python dict, and the dict a Python executor
// returns read back as an ExecutionOutcome.
#pragma once

#include <random>

#include "bindings.hpp"
#include "catlas/loop.hpp"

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
// states, an observation's "sigma" to its class's sensor noise). Throws
// InputError "executor.*" with the JSON path of the offending entry.
ExecutionOutcome outcome_from_python(const Scenario& sc, py::handle value,
                                     const Plan& plan);

// catlas.Random and catlas.simulate.
void bind_simulate(py::module_& m);

}  // namespace catlas::python
