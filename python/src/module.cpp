// The extension module catlas._catlas; the package catlas (python/catlas/)
// re-exports it. docs/python.md documents the API.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "catlas/settings.hpp"

namespace catlas::python {

namespace {

// The exception types (catlas._errors) live as long as the interpreter:
// plain references, never released (a py::object in a static would be
// destroyed after Python's finalisation).
PyObject* g_input_error = nullptr;
PyObject* g_input_file_error = nullptr;
PyObject* g_file_not_found_error = nullptr;
PyObject* g_internal_error = nullptr;

// Why the file `path` cannot be read (an errno value).
int read_errno(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) return errno != 0 ? errno : ENOENT;
  if (S_ISDIR(info.st_mode)) return EISDIR;
  if (::access(path.c_str(), R_OK) != 0) return errno != 0 ? errno : EACCES;
  return EIO;
}

// The file an "io.read" diagnostic could not read: its location's, or the
// LOMAP file a scenario names ("... (looked for PATH)").
std::string unreadable_file(const Diagnostic& d) {
  const std::string marker = "(looked for ";
  const size_t at = d.message.rfind(marker);
  if (!d.location.json_path.empty() && at != std::string::npos &&
      d.message.back() == ')')
    return d.message.substr(at + marker.size(),
                            d.message.size() - at - marker.size() - 1);
  return d.location.file;
}

void set_input_error(const InputError& e) {
  const Diagnostic& first = e.diagnostics().front();
  PyObject* type = g_input_error;
  int error_number = 0;
  std::string unreadable;
  if (first.id == "io.read") {
    unreadable = unreadable_file(first);
    error_number = read_errno(unreadable);
    type = error_number == ENOENT ? g_file_not_found_error : g_input_file_error;
  }
  py::object error =
      py::reinterpret_borrow<py::object>(type)(py::str(e.what()));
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
  if (error_number != 0) {
    error.attr("errno") = error_number;
    error.attr("strerror") = std::strerror(error_number);
    error.attr("filename") = unreadable;
  }
  PyErr_SetObject(type, error.ptr());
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

Diagnostic diagnostic_from(const py::tuple& t) {
  if (t.size() != 7) throw std::runtime_error("bad catlas.Diagnostic state");
  return Diagnostic{t[0].cast<std::string>(),
                    SourceLocation{t[1].cast<std::string>(), t[2].cast<int>(),
                                   t[3].cast<int>(), t[4].cast<std::string>()},
                    t[5].cast<std::string>(), t[6].cast<std::string>()};
}

}  // namespace

void bind_errors(py::module_& m) {
  py::class_<Diagnostic> diagnostic(
      m, "Diagnostic",
      "One problem in the user's input: a stable id (the CLI's), where it "
      "was found and what was expected. InputError.diagnostics lists them.");
  public_module(diagnostic);
  diagnostic
      .def_readonly("id", &Diagnostic::id,
                    "The stable id, e.g. 'scenario.unknown_state'")
      .def_property_readonly(
          "location",
          [](const Diagnostic& d) { return d.location.to_string(); },
          "\"file:line:column /json/path\", as far as known")
      .def_property_readonly(
          "file", [](const Diagnostic& d) { return d.location.file; },
          "The file (or pseudo file such as '<stocks>') of the problem")
      .def_property_readonly(
          "line", [](const Diagnostic& d) { return d.location.line; },
          "1-based line, 0 if unknown")
      .def_property_readonly(
          "column", [](const Diagnostic& d) { return d.location.column; },
          "1-based column, 0 if unknown")
      .def_property_readonly(
          "json_path", [](const Diagnostic& d) { return d.location.json_path; },
          "JSON pointer such as /robots/2/start, empty if none")
      .def_readonly("message", &Diagnostic::message, "What was expected")
      .def_readonly("context", &Diagnostic::context,
                    "The offending line with a caret under the problem, if "
                    "known ('' otherwise)")
      .def("__str__", &Diagnostic::to_string)
      .def("__repr__",
           [](const Diagnostic& d) {
             return "<catlas.Diagnostic " + d.to_string() + ">";
           })
      .def(py::pickle(
          [](const Diagnostic& d) {
            return py::make_tuple(d.id, d.location.file, d.location.line,
                                  d.location.column, d.location.json_path,
                                  d.message, d.context);
          },
          [](const py::tuple& t) { return diagnostic_from(t); }));

  py::module_ errors = py::module_::import("catlas._errors");
  g_input_error = py::object(errors.attr("InputError")).release().ptr();
  g_input_file_error =
      py::object(errors.attr("InputFileError")).release().ptr();
  g_file_not_found_error =
      py::object(errors.attr("InputFileNotFoundError")).release().ptr();
  g_internal_error = py::object(errors.attr("InternalError")).release().ptr();
  m.attr("InputError") = errors.attr("InputError");
  m.attr("InputFileError") = errors.attr("InputFileError");
  m.attr("InputFileNotFoundError") = errors.attr("InputFileNotFoundError");
  m.attr("InternalError") = errors.attr("InternalError");
  m.attr("ScenarioWarning") = errors.attr("ScenarioWarning");
  py::register_exception_translator(&translate);
}

}  // namespace catlas::python

PYBIND11_MODULE(_catlas, m) {
  // Docstrings carry their own text signatures ("name(args)\n--\n\n"):
  // inspect.signature reads them; the types are in the stubs (_catlas.pyi).
  pybind11::options options;
  options.disable_function_signatures();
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
