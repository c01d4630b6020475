// Conversions between Python values and the library's types.
#include <pybind11/numpy.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"

namespace catlas::python {

namespace {

// 0, 1e+09, 0.5: the shortest text that reads back as x.
std::string number_text(double x) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string shape_text(const py::array& a) {
  std::string out = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(a.shape(i));
  }
  return out + (a.ndim() == 1 ? ",)" : ")");
}

// `value` as a float64 array; nullopt when it is no array-like of numbers
// (numpy reads a plain number as a 0-d array: not one either).
std::optional<py::array_t<double>> as_array(py::handle value) {
  if (value.is_none() || py::isinstance<py::str>(value) ||
      py::isinstance<py::dict>(value))
    return std::nullopt;
  auto a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
          value);
  if (!a || a.ndim() == 0) return std::nullopt;
  return a;
}

}  // namespace

namespace {

// One conversion of a Python value to JSON: containers nested at most
// input_limits().max_json_depth deep (the JSON reader's limit), and none
// that holds itself, so that the recursion stays on the C stack.
class JsonConversion {
 public:
  explicit JsonConversion(const std::string& where)
      : where_(where), max_depth_(input_limits().max_json_depth) {}

  nlohmann::json convert(py::handle value, const std::string& path) {
    if (value.is_none()) return nullptr;
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
    if (py::isinstance<py::int_>(value)) {
      try {
        return value.cast<long long>();
      } catch (const py::cast_error&) {
        fail("python.json", path,
             "the integer " + std::string(py::str(value)) + " is out of range");
      }
    }
    if (py::isinstance<py::float_>(value)) return value.cast<double>();
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    const bool dict = py::isinstance<py::dict>(value);
    if (dict || py::isinstance<py::list>(value) ||
        py::isinstance<py::tuple>(value)) {
      const Enter enter(*this, value, path);
      if (dict) {
        nlohmann::json out = nlohmann::json::object();
        for (auto item : value.cast<py::dict>()) {
          if (!py::isinstance<py::str>(item.first))
            fail("python.json", path,
                 "expected str keys, found a key of type " +
                     type_name(item.first));
          const std::string key = item.first.cast<std::string>();
          out[key] = convert(item.second, path + json_pointer_key(key));
        }
        return out;
      }
      nlohmann::json out = nlohmann::json::array();
      size_t i = 0;
      for (auto item : value)
        out.push_back(convert(item, path + "/" + std::to_string(i++)));
      return out;
    }
    // numpy arrays and scalars: through their Python equivalents.
    if (py::hasattr(value, "tolist") && py::hasattr(value, "dtype"))
      return convert(value.attr("tolist")(), path);
    fail("python.json", path,
         "expected a JSON value (dict, list, str, number, bool or None), "
         "found " +
             type_name(value));
  }

 private:
  // A container being converted, for as long as it is.
  class Enter {
   public:
    Enter(JsonConversion& c, py::handle value, const std::string& path)
        : c_(c) {
      for (const auto& [open, open_path] : c_.open_)
        if (open == value.ptr())
          c_.fail("python.json", path,
                  "a cycle: this " + type_name(value) +
                      " contains itself (it is the one at " +
                      (open_path.empty() ? "the top" : open_path) + ")");
      if (static_cast<int>(c_.open_.size()) >= c_.max_depth_)
        c_.fail("limit.json_depth", path,
                "arrays and objects nest deeper than the limit of " +
                    std::to_string(c_.max_depth_) + " levels");
      c_.open_.emplace_back(value.ptr(), path);
    }
    ~Enter() { c_.open_.pop_back(); }
    Enter(const Enter&) = delete;
    Enter& operator=(const Enter&) = delete;

   private:
    JsonConversion& c_;
  };

  [[noreturn]] void fail(const std::string& id, const std::string& path,
                         const std::string& message) const {
    throw InputError(id, SourceLocation{where_, 0, 0, path}, message);
  }

  const std::string& where_;
  const int max_depth_;
  std::vector<std::pair<PyObject*, std::string>> open_;
};

}  // namespace

nlohmann::json to_json_value(py::handle value, const std::string& where,
                             const std::string& path) {
  return JsonConversion(where).convert(value, path);
}

namespace {

template <class Json>
py::object json_to_python(const Json& j) {
  using Type = nlohmann::json::value_t;
  switch (j.type()) {
    case Type::boolean:
      return py::bool_(j.template get<bool>());
    case Type::number_integer:
      return py::int_(j.template get<long long>());
    case Type::number_unsigned:
      return py::int_(j.template get<unsigned long long>());
    case Type::number_float:
      return py::float_(j.template get<double>());
    case Type::string:
      return py::str(j.template get_ref<const std::string&>());
    case Type::array: {
      py::list out;
      for (const auto& item : j) out.append(json_to_python(item));
      return std::move(out);
    }
    case Type::object: {
      py::dict out;
      for (const auto& [key, item] : j.items())
        out[py::str(key)] = json_to_python(item);
      return std::move(out);
    }
    default:
      return py::none();
  }
}

}  // namespace

py::object from_json_value(const nlohmann::json& j) {
  return json_to_python(j);
}

py::object from_json_value(const nlohmann::ordered_json& j) {
  return json_to_python(j);
}

bool is_path(py::handle value) {
  if (py::isinstance<py::str>(value)) return true;
  static const py::handle path_like =
      py::object(py::module_::import("os").attr("PathLike")).release();
  return py::isinstance(value, path_like);
}

std::string path_text(py::handle value, const std::string& name) {
  py::object path = py::module_::import("os").attr("fspath")(value);
  if (!py::isinstance<py::str>(path))
    bad_argument(name, "expected a file name as str, found " + type_name(path));
  std::string text = path.cast<std::string>();
  if (text.empty()) bad_argument(name, "expected a file name, found ''");
  return text;
}

void bad_argument(const std::string& name, const std::string& message) {
  throw InputError("python.argument",
                   SourceLocation{"<" + name + ">", 0, 0, {}}, message);
}

std::optional<double> real_number(py::handle value) {
  PyObject* o = value.ptr();
  if (PyBool_Check(o) || PyComplex_Check(o) || !PyNumber_Check(o))
    return std::nullopt;
  const double x = PyFloat_AsDouble(o);  // int, float, numpy scalars
  if (x == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();  // e.g. an array of several numbers
    return std::nullopt;
  }
  return x;
}

long long integer_argument(py::handle value, const std::string& name,
                           long long lo, long long hi) {
  const std::string expected = "expected an integer in [" + std::to_string(lo) +
                               ", " + std::to_string(hi) + "], found ";
  if (PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr()))
    bad_argument(name, expected + type_name(value));
  int overflow = 0;
  py::object index =
      py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  const long long x = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0 || x < lo || x > hi)
    bad_argument(name, expected + std::string(py::str(value)));
  return x;
}

double number_argument(py::handle value, const std::string& name, double lo,
                       double hi, bool lo_open) {
  const std::string expected =
      "expected a number " + std::string(lo_open ? "> " : ">= ") +
      number_text(lo) + " and <= " + number_text(hi) + ", found ";
  const std::optional<double> x = real_number(value);
  if (!x) bad_argument(name, expected + type_name(value));
  if (!std::isfinite(*x) || (lo_open ? !(*x > lo) : !(*x >= lo)) || *x > hi)
    bad_argument(name, expected + std::string(py::str(value)));
  return *x;
}

double non_negative(py::handle value, const std::string& name) {
  return number_argument(value, name, 0, kMaxMagnitude);
}

bool switch_argument(py::handle value, const std::string& name, bool fallback) {
  if (value.is_none()) return fallback;
  if (!PyBool_Check(value.ptr()))
    bad_argument(name, "expected True or False, found " + type_name(value));
  return value.ptr() == Py_True;
}

Eigen::MatrixXd stocks_argument(const Scenario& sc, py::handle value,
                                const Plan* plan, bool validate) {
  const std::string where = "<stocks>";
  const int H = sc.num_resources(), Q = sc.env.num_states();
  if (py::isinstance<py::str>(value)) {
    const std::string s = value.cast<std::string>();
    if (s == "truth") return sc.truth;
    if (s == "zero") return Eigen::MatrixXd::Zero(H, Q);
    if (s == "plan") {
      if (!plan)
        throw InputError("stocks.type", SourceLocation{where, 0, 0, {}},
                         "\"plan\" (the stocks a plan declares) needs a plan");
      if (!plan->file.empty()) return declared_stocks(sc, *plan);
      Plan named = *plan;  // a plan made in Python: located at <plan>
      named.file = "<plan>";
      return declared_stocks(sc, named);
    }
  }
  if (is_path(value)) return load_stocks(sc, path_text(value, "stocks"));
  if (py::isinstance<py::dict>(value))
    return stocks_from_json(sc, to_json_value(value, where), where);
  const std::string expected =
      "expected \"truth\", \"zero\"" + std::string(plan ? ", \"plan\"" : "") +
      ", a stocks file, a dict {resource: {state: amount}} or an array of "
      "shape (resources, states) = (" +
      std::to_string(H) + ", " + std::to_string(Q) + ")";
  const auto array = as_array(value);
  if (!array)
    throw InputError("stocks.type", SourceLocation{where, 0, 0, {}},
                     expected + ", found " + type_name(value));
  const py::array_t<double>& a = *array;
  if (a.ndim() != 2 || a.shape(0) != H || a.shape(1) != Q)
    throw InputError("stocks.shape", SourceLocation{where, 0, 0, {}},
                     expected + ", found an array of shape " + shape_text(a));
  Eigen::MatrixXd m(H, Q);
  auto view = a.unchecked<2>();
  for (int h = 0; h < H; ++h)
    for (int q = 0; q < Q; ++q) m(h, q) = view(h, q);
  if (validate) return stocks_from_json(sc, stocks_to_json(sc, m), where);
  if (!m.allFinite())
    throw InputError("stocks.type", SourceLocation{where, 0, 0, {}},
                     "expected finite amounts, found NaN or infinity");
  return m;
}

Eigen::VectorXd omega_argument(const Scenario& sc, py::handle value) {
  const std::string where = "<omega>";
  const int Q = sc.env.num_states();
  if (py::isinstance<py::str>(value) && value.cast<std::string>() == "uniform")
    return uniform_omega(sc);
  if (is_path(value)) return load_omega(sc, path_text(value, "omega"));
  if (py::isinstance<py::dict>(value))
    return omega_from_json(sc, to_json_value(value, where), where);
  const std::string expected =
      "expected \"uniform\", an uncertainty-map file, a dict {state: "
      "weight} or an array of shape (states,) = (" +
      std::to_string(Q) + ",)";
  const auto array = as_array(value);
  if (!array)
    throw InputError("omega.type", SourceLocation{where, 0, 0, {}},
                     expected + ", found " + type_name(value));
  const py::array_t<double>& a = *array;
  if (a.ndim() != 1 || a.shape(0) != Q)
    throw InputError("omega.shape", SourceLocation{where, 0, 0, {}},
                     expected + ", found an array of shape " + shape_text(a));
  Eigen::VectorXd omega(Q);
  auto view = a.unchecked<1>();
  for (int q = 0; q < Q; ++q) omega(q) = view(q);
  return omega_from_json(sc, omega_to_json(sc, omega), where);
}

Plan plan_argument(py::handle value, std::string* file) {
  if (py::isinstance<Plan>(value)) return value.cast<Plan>();
  if (is_path(value)) {
    const std::string path = path_text(value, "plan");
    if (file) *file = path;
    return load_plan(path);
  }
  bad_argument("plan", "expected a catlas.Plan or a plan file name, found " +
                           type_name(value));
}

BeliefView belief_view(const Scenario& sc, const Belief& belief) {
  return BeliefView{belief, uncertainty_map(sc, belief)};
}

std::string type_name(py::handle value) {
  // tp_name, not type.__name__: looking an attribute up by a C string
  // leaves the key in CPython's type cache (noise for leak tests).
  return Py_TYPE(value.ptr())->tp_name;
}

void public_module(py::handle cls) { cls.attr("__module__") = "catlas"; }

std::vector<std::string> scenario_warnings(const Scenario& sc) {
  // The text of apps/cli.cpp's print_robots_without_walk.
  std::vector<std::string> out;
  for (int j : robots_without_walk(sc))
    out.push_back("robot '" + sc.robots[j].id + "' starts at '" +
                  sc.env.state(sc.robots[j].start).id +
                  "', from which no walk is at a state at step K = " +
                  std::to_string(sc.horizon) +
                  " (a robot waits only on a self-loop; docs/formulation.md "
                  "section 3), so no round has a plan");
  return out;
}

py::tuple scenario_state(const Scenario& sc) {
  return py::make_tuple(scenario_to_json(sc).dump(), sc.file, sc.lomap_file);
}

Scenario scenario_from_state(const py::tuple& state) {
  if (state.size() != 3) throw std::runtime_error("bad catlas.Scenario state");
  Scenario sc = parse_scenario(state[0].cast<std::string>(), "<pickle>");
  sc.file = state[1].cast<std::string>();
  sc.lomap_file = state[2].cast<std::string>();
  return sc;
}

py::object stack_matrices(const std::vector<Eigen::MatrixXd>& matrices,
                          py::ssize_t rows, py::ssize_t cols) {
  const py::ssize_t n = static_cast<py::ssize_t>(matrices.size());
  py::array_t<double> out({n, rows, cols});
  auto view = out.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t r = 0; r < rows; ++r)
      for (py::ssize_t c = 0; c < cols; ++c) view(i, r, c) = matrices[i](r, c);
  return std::move(out);
}

std::vector<Eigen::MatrixXd> unstack_matrices(py::handle array) {
  auto a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
          array);
  if (!a || a.ndim() != 3) throw std::runtime_error("expected a 3-d array");
  auto view = a.unchecked<3>();
  std::vector<Eigen::MatrixXd> out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    Eigen::MatrixXd m(a.shape(1), a.shape(2));
    for (py::ssize_t r = 0; r < a.shape(1); ++r)
      for (py::ssize_t c = 0; c < a.shape(2); ++c) m(r, c) = view(i, r, c);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace catlas::python
