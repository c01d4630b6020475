// Pieces shared by the files of the Python extension catlas._catlas
// (docs/python.md): conversions between Python values and the library's
// types, and one bind_* function per group of bindings.
#pragma once

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "catlas/belief.hpp"
#include "catlas/error.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"

namespace catlas::python {

namespace py = pybind11;

// A Python value (None, bool, int, float, str, list/tuple, dict with str
// keys, numpy arrays and scalars) as JSON; anything else throws InputError
// "python.json" at `where` (a pseudo file such as "<plan>") and `path`, and
// so does a dict or list that contains itself; dicts and lists nested deeper
// than input_limits().max_json_depth throw "limit.json_depth".
nlohmann::json to_json_value(py::handle value, const std::string& where,
                             const std::string& path = "");
// JSON as Python values (dict, list, str, int, float, bool, None).
py::object from_json_value(const nlohmann::json& j);
// The same, the objects' keys in their order.
py::object from_json_value(const nlohmann::ordered_json& j);

// Whether `value` names a file: a str or an os.PathLike.
bool is_path(py::handle value);
// The file name of a str or os.PathLike; InputError "python.argument" at
// <name> for bytes or an empty name.
std::string path_text(py::handle value, const std::string& name);

// InputError "python.argument" for argument `name`: "<name>: message".
[[noreturn]] void bad_argument(const std::string& name,
                               const std::string& message);
// The value of a real number (int, float, numpy scalar; not bool), or
// nullopt for anything else.
std::optional<double> real_number(py::handle value);
// The value of an integer argument (int, numpy integer; not bool) in
// [lo, hi].
long long integer_argument(py::handle value, const std::string& name,
                           long long lo, long long hi);
// The value of a real-number argument that must be finite and within
// [lo, hi] ((lo, hi] when lo_open), the ranges of the CLI's options.
double number_argument(py::handle value, const std::string& name, double lo,
                       double hi, bool lo_open = false);
// number_argument in [0, kMaxMagnitude] (the CLI's weights and gaps).
double non_negative(py::handle value, const std::string& name);
// A switch: True or False, or `fallback` for None (the scenario's value);
// anything else is a located error naming `name`.
bool switch_argument(py::handle value, const std::string& name, bool fallback);

// Stocks H x Q from a Python argument: "truth", "zero", "plan" (the stocks
// `plan` declares; only when `plan` is given), a file name, a dict
// {resource: {state: amount}} or an array of shape (H, Q). With `validate`
// the amounts are checked like a stocks file (>= 0, integer for
// indivisible resources), else only for being finite.
Eigen::MatrixXd stocks_argument(const Scenario& sc, py::handle value,
                                const Plan* plan, bool validate = true);
// Ω from a Python argument: "uniform", a file name, a dict {state: weight}
// or an array of Q weights; normalised to sum 1.
Eigen::VectorXd omega_argument(const Scenario& sc, py::handle value);

// A plan from a Python argument: a catlas.Plan or a plan file name.
Plan plan_argument(py::handle value, std::string* file = nullptr);

// The belief handed to executors and kept by catlas.RunResult: the Kalman
// filters' means and variances and the uncertainty map they give.
struct BeliefView {
  Belief belief;
  Eigen::VectorXd omega;
};
BeliefView belief_view(const Scenario& sc, const Belief& belief);

// The name of value's type ("int", "numpy.ndarray"), for messages.
std::string type_name(py::handle value);

// Sets __module__ of a bound class to "catlas" (its public home).
void public_module(py::handle cls);

// What `catlas validate` prints as "warning:" for the scenario (robots from
// whose start no walk is at a state at step K), one text per problem.
std::vector<std::string> scenario_warnings(const Scenario& sc);

// A scenario as pickle keeps it (its file's text, file and LOMAP file
// names), and back.
py::tuple scenario_state(const Scenario& sc);
Scenario scenario_from_state(const py::tuple& state);

// An (n, rows, cols) float64 array of n matrices of one shape, and back
// (an array of another shape: std::runtime_error).
py::object stack_matrices(const std::vector<Eigen::MatrixXd>& matrices,
                          py::ssize_t rows, py::ssize_t cols);
std::vector<Eigen::MatrixXd> unstack_matrices(py::handle array);

void bind_errors(py::module_& m);
void bind_scenario(py::module_& m);
void bind_plan(py::module_& m);
void bind_run(py::module_& m);

}  // namespace catlas::python
