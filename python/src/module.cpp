// The extension module catlas._catlas; the package catlas (python/catlas/)
// re-exports it. docs/python.md documents the API.
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "catlas/settings.hpp"

namespace catlas::python {

namespace {

// The exception types live as long as the interpreter: plain references,
// never released (a py::object in a static would be destroyed after
// Python's finalisation).
PyObject* g_input_error = nullptr;
PyObject* g_internal_error = nullptr;

void set_input_error(const InputError& e) {
  py::object type = py::reinterpret_borrow<py::object>(g_input_error);
  py::object error = type(py::str(e.what()));
  const Diagnostic& first = e.diagnostics().front();
  error.attr("id") = first.id;
  error.attr("location") = first.location.to_string();
  error.attr("message") = first.message;
  error.attr("file") = first.location.file;
  error.attr("line") = first.location.line;
  error.attr("column") = first.location.column;
  error.attr("json_path") = first.location.json_path;
  py::list diagnostics;
  for (const Diagnostic& d : e.diagnostics()) diagnostics.append(py::cast(d));
  error.attr("diagnostics") = diagnostics;
  PyErr_SetObject(g_input_error, error.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    set_input_error(e);
  } catch (const py::error_already_set&) {
    throw;  // a Python exception: pybind11 restores it
  } catch (const py::builtin_exception&) {
    throw;  // TypeError, ValueError, ... raised by the bindings themselves
  } catch (const std::bad_alloc&) {
    throw;  // MemoryError
  } catch (const std::exception& e) {
    // catlas::InternalError and anything else the library lets escape.
    PyErr_SetString(
        g_internal_error,
        (std::string("catlas internal error: ") + e.what()).c_str());
  }
}

}  // namespace

void bind_errors(py::module_& m) {
  py::class_<Diagnostic> diagnostic(
      m, "Diagnostic",
      "One problem in the user's input: a stable id (the CLI's), where it "
      "was found and what was expected.");
  public_module(diagnostic);
  diagnostic.def_readonly("id", &Diagnostic::id)
      .def_property_readonly(
          "location",
          [](const Diagnostic& d) { return d.location.to_string(); },
          "\"file:line:column /json/path\", as far as known")
      .def_property_readonly(
          "file", [](const Diagnostic& d) { return d.location.file; })
      .def_property_readonly(
          "line", [](const Diagnostic& d) { return d.location.line; },
          "1-based line, 0 if unknown")
      .def_property_readonly(
          "column", [](const Diagnostic& d) { return d.location.column; },
          "1-based column, 0 if unknown")
      .def_property_readonly(
          "json_path", [](const Diagnostic& d) { return d.location.json_path; },
          "JSON pointer such as /robots/2/start, empty if none")
      .def_readonly("message", &Diagnostic::message)
      .def_readonly("context", &Diagnostic::context)
      .def("__str__", &Diagnostic::to_string)
      .def("__repr__", [](const Diagnostic& d) {
        return "<catlas.Diagnostic " + d.to_string() + ">";
      });

  g_input_error = PyErr_NewExceptionWithDoc(
      "catlas.InputError",
      "Bad input (a scenario, plan, stocks or uncertainty-map file or value, "
      "an argument): .id (the CLI's ids, e.g. 'scenario.unknown_state'), "
      ".location ('file:line:column /json/path'), .message, .file, .line, "
      ".column, .json_path of the first problem and .diagnostics, all of "
      "them. str() lists every problem as the CLI prints it.",
      PyExc_ValueError, nullptr);
  g_internal_error = PyErr_NewExceptionWithDoc(
      "catlas.InternalError",
      "A broken invariant inside catlas (a bug: please report it); never "
      "caused by input.",
      PyExc_RuntimeError, nullptr);
  if (!g_input_error || !g_internal_error) throw py::error_already_set();
  m.add_object("InputError", g_input_error);
  m.add_object("InternalError", g_internal_error);
  py::register_exception_translator(&translate);
}

}  // namespace catlas::python

PYBIND11_MODULE(_catlas, m) {
  m.doc() =
      "catlas: CaTL route planning for heterogeneous robot teams under "
      "resource uncertainty (docs/python.md)";
  m.attr("__version__") = CATLAS_VERSION;
  catlas::python::bind_errors(m);
  catlas::python::bind_scenario(m);
  catlas::python::bind_plan(m);
  catlas::python::bind_run(m);
  // The table of user settings (docs/settings.md), as catlas settings --json
  // prints it: for tests and for wiring the keywords to it.
  m.def(
      "_settings",
      [] {
        nlohmann::json out = nlohmann::json::array();
        for (const catlas::SettingRecord& r : catlas::user_settings())
          out.push_back(catlas::setting_to_json(r));
        return catlas::python::from_json_value(out);
      },
      "The table of user settings: one dict per setting (name, scenario key, "
      "flag, python keyword, type, range, default, help, ...), as `catlas "
      "settings --json` prints it (docs/settings.md)");
}
