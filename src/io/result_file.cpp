#include "io/result_file.hpp"

#include <utility>

#include "catlas/io.hpp"
#include "io/json_reader.hpp"

namespace catlas::detail {
namespace {

using nlohmann::json;

std::string type_name(const json& j) {
  if (j.is_number_integer()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_null()) return "null";
  const std::string name = j.type_name();
  return (name[0] == 'a' || name[0] == 'o' ? "an " : "a ") + name;
}

class ResultReader {
 public:
  ResultReader(const std::string& file, std::string id)
      : reader_(file, "result", json_reader::Dialect::kRecord),
        id_(std::move(id)) {}

  ResultFile read(const json& root) {
    ResultFile out;
    if (!root.is_object()) {
      error("",
            "expected a result object (as written by catlas run -o), found " +
                type_name(root));
      reader_.throw_if_any();
    }
    if (const json* s = member(root, "scenario", "", false);
        s && s->is_string())
      out.scenario = s->get<std::string>();
    if (const json* s = member(root, "seed", "", false)) {
      if (s->is_number_unsigned() ||
          (s->is_number_integer() && s->get<long long>() >= 0))
        out.seed = s->get<unsigned long long>();
      else
        error("/seed",
              "expected a non-negative integer, found " + type_name(*s));
    }
    out.converged = boolean(root, "converged");
    out.interrupted = boolean(root, "interrupted").value_or(false);
    if (const json* o = member(root, "oracle", "", false)) {
      if (o->is_object())
        out.oracle = number(*o, "satisfaction", "/oracle", true);
      else
        error("/oracle", "expected an object, found " + type_name(*o));
    }
    if (const json* s = member(root, "stop_reason", "", false);
        s && s->is_string())
      out.stop_reason = s->get<std::string>();
    if (const json* p = member(root, "provenance", "", false);
        p && p->is_object())
      out.provenance = *p;
    const json* its = member(root, "iterations", "", true);
    if (its && !its->is_array())
      error("/iterations", "expected an array, found " + type_name(*its));
    if (its && its->is_array()) {
      for (size_t i = 0; i < its->size(); ++i)
        out.iterations.push_back(
            iteration((*its)[i], "/iterations/" + std::to_string(i)));
    }
    reader_.throw_if_any();
    return out;
  }

 private:
  ResultIteration iteration(const json& it, const std::string& path) {
    ResultIteration r;
    if (!it.is_object()) {
      error(path, "expected an iteration object, found " + type_name(it));
      return r;
    }
    r.iteration = number(it, "iteration", path, true).value_or(0);
    r.alpha = number(it, "alpha", path, false);
    r.exploration = number(it, "exploration", path, false);
    r.solve_seconds = number(it, "solve_seconds", path, false);
    r.build_seconds = number(it, "build_seconds", path, false);
    r.planned = number(it, "satisfaction_planned", path, true).value_or(0);
    r.executed = number(it, "satisfaction_executed", path, true).value_or(0);
    if (const json* g = member(it, "gap", path, false); g && !g->is_null())
      if (std::optional<double> v = number(it, "gap", path, false)) r.gap = *v;
    r.stopped_by = string(it, "stopped_by", path);
    r.status = string(it, "status", path);
    per_resource(it, "estimation_error", path, true, "error", r.errors);
    // The true amounts before the iteration (optional; dynamics).
    per_resource(it, "truth_total", path, false, "amount", r.truth_total);
    return r;
  }

  /// An object {resource: number} under `key` of `it`, into `out`.
  void per_resource(const json& it, const char* key, const std::string& path,
                    bool required, const char* what,
                    std::map<std::string, double>& out) {
    const json* m = member(it, key, path, required);
    if (!m) return;
    const std::string at = path + "/" + key;
    if (!m->is_object()) {
      error(at, std::string("expected an object {resource: ") + what +
                    "}, found " + type_name(*m));
      return;
    }
    for (const auto& [h, v] : m->items()) {
      if (v.is_number())
        out[h] = v.get<double>();
      else
        error(at + json_pointer_key(h),
              "expected a number, found " + type_name(v));
    }
  }

  const json* member(const json& obj, const std::string& key,
                     const std::string& path, bool required) {
    auto it = obj.find(key);
    if (it != obj.end()) return &*it;
    if (required)
      error(path.empty() ? "/" : path,
            "the required key \"" + key + "\" is missing");
    return nullptr;
  }

  std::optional<double> number(const json& obj, const std::string& key,
                               const std::string& path, bool required) {
    const json* v = member(obj, key, path, required);
    if (!v) return std::nullopt;
    if (!v->is_number()) {
      error(path + json_pointer_key(key),
            "expected a number, found " + type_name(*v));
      return std::nullopt;
    }
    return v->get<double>();
  }

  std::optional<bool> boolean(const json& obj, const std::string& key) {
    const json* v = member(obj, key, "", false);
    if (!v) return std::nullopt;
    if (!v->is_boolean()) {
      error(json_pointer_key(key),
            "expected a boolean, found " + type_name(*v));
      return std::nullopt;
    }
    return v->get<bool>();
  }

  /// A string member, empty when absent.
  std::string string(const json& obj, const std::string& key,
                     const std::string& path) {
    const json* v = member(obj, key, path, false);
    if (!v) return {};
    if (!v->is_string()) {
      error(path + json_pointer_key(key),
            "expected a string, found " + type_name(*v));
      return {};
    }
    return v->get<std::string>();
  }

  void error(const std::string& path, const std::string& message) {
    reader_.error(id_, path, message);
  }

  json_reader::Reader reader_;
  std::string id_;
};

}  // namespace

ResultFile read_result_file(const nlohmann::json& root, const std::string& file,
                            const std::string& id) {
  return ResultReader(file, id).read(root);
}

}  // namespace catlas::detail
