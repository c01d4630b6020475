// Errors: user-input errors are exceptions with a stable id and a position;
// programmer errors are checks that abort with a message.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace catlas {

/// Where in the user's input a problem was found. Every field is optional
/// (empty string / 0 means "unknown").
struct SourceLocation {
  std::string file;  ///< file name as the user gave it (or "spec", "<string>")
  int line = 0;      ///< 1-based line, 0 if unknown
  int column = 0;    ///< 1-based column, 0 if unknown
  std::string
      json_path;  ///< JSON pointer such as "/robots/2/start", empty if none

  /// "file:line:col" / "file /json/path" / "file" as available.
  std::string to_string() const {
    std::string out = file;
    if (line > 0) {
      out += ":" + std::to_string(line);
      if (column > 0) out += ":" + std::to_string(column);
    }
    if (!json_path.empty()) out += (out.empty() ? "" : " ") + json_path;
    return out;
  }
};

/// `text` with its control characters written as escapes (\n, \t, \u001b,
/// ...), so that a diagnostic naming a key or a name that holds one stays
/// on one line.
inline std::string printable(const std::string& text) {
  std::string out;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      static const char* kHex = "0123456789abcdef";
      out += "\\u00";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

/// One problem in the user's input.
struct Diagnostic {
  std::string id;  ///< stable identifier, e.g. "scenario.unknown_state"
  SourceLocation location;  ///< where it was found
  std::string message;      ///< what was expected / what is wrong
  std::string context;      ///< optional extra lines (e.g. source line + caret)

  /// "location: message [id]", one line (control characters escaped), then
  /// the context lines if any.
  std::string to_string() const {
    std::string loc = printable(location.to_string());
    std::string out =
        loc.empty() ? printable(message) : loc + ": " + printable(message);
    out += " [" + id + "]";
    if (context.empty()) return out;
    out += "\n";
    for (char c : context)  // its lines as they are, other controls as '?'
      out += static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t'
                 ? '?'
                 : c;
    return out;
  }
};

/// Thrown on bad user input (scenario, YAML, formula, plan file, options).
/// Carries one or more diagnostics; what() joins them, one per line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics)
      : std::runtime_error(join(diagnostics)),
        diagnostics_(std::move(diagnostics)) {}
  InputError(std::string id, SourceLocation location, std::string message,
             std::string context = {})
      : InputError(std::vector<Diagnostic>{
            Diagnostic{std::move(id), std::move(location), std::move(message),
                       std::move(context)}}) {}

  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  /// Id of the first diagnostic.
  const std::string& id() const { return diagnostics_.front().id; }

 private:
  static std::string join(const std::vector<Diagnostic>& diagnostics) {
    std::string out;
    for (const auto& d : diagnostics) {
      if (!out.empty()) out += "\n";
      out += d.to_string();
    }
    return out;
  }
  std::vector<Diagnostic> diagnostics_;
};

/// Internal error: a broken invariant inside catlas (e.g. the monitor
/// disagreeing with the MILP). Never caused by user input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] inline void check_failed(const char* expr, const char* file,
                                      int line, const std::string& msg) {
  std::fprintf(stderr, "catlas: internal check failed: %s at %s:%d %s\n", expr,
               file, line, msg.c_str());
  std::abort();
}
}  // namespace detail

}  // namespace catlas

/// Programmer-error check: aborts with a message when `cond` is false.
#define CATLAS_CHECK(cond, msg)                                         \
  do {                                                                  \
    if (!(cond))                                                        \
      ::catlas::detail::check_failed(#cond, __FILE__, __LINE__, (msg)); \
  } while (0)
