// The run curves of a result file and the HTML report of a run.
#include "catlas/render.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "catlas/io.hpp"
#include "catlas/monitor.hpp"
#include "catlas/settings.hpp"

namespace catlas {
namespace {

using nlohmann::json;

// One iteration of a result file.
struct RunRow {
  double iteration = 0;
  std::optional<double> alpha, exploration, solve_seconds;
  std::string status;
  std::string stopped_by;  // "time_limit" when the round was cut by time
  double planned = 0, executed = 0;
  std::map<std::string, double> errors;
  std::map<std::string, double> truth_total;  // optional (dynamics)
};

// What the pictures and the report use of a result file.
struct RunData {
  std::string scenario;
  std::string seed;  // as written, empty if absent
  std::optional<bool> converged;
  std::vector<RunRow> rows;
  std::vector<std::string> resources;  // every estimation_error key, sorted
  std::optional<double> oracle;
  bool truth_changes = false;  // some truth_total differs between iterations
  std::string stop_reason;     // empty if absent
  json provenance;             // null if absent (an older result file)
};

std::string type_name(const json& j) {
  if (j.is_number_integer()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_null()) return "null";
  const std::string name = j.type_name();
  return (name[0] == 'a' || name[0] == 'o' ? "an " : "a ") + name;
}

// Reads a result file, collecting every problem before throwing.
class ResultReader {
 public:
  explicit ResultReader(std::string file) : file_(std::move(file)) {}

  RunData read(const json& root) {
    RunData out;
    if (!root.is_object()) {
      error("",
            "expected a result object (as written by catlas run -o), found " +
                type_name(root));
      finish();
    }
    if (const json* s = member(root, "scenario", "", false);
        s && s->is_string())
      out.scenario = s->get<std::string>();
    if (const json* s = member(root, "seed", "", false)) {
      if (s->is_number_integer())
        out.seed = s->dump();
      else
        error("/seed", "expected an integer, found " + type_name(*s));
    }
    if (const json* c = member(root, "converged", "", false)) {
      if (c->is_boolean())
        out.converged = c->get<bool>();
      else
        error("/converged", "expected a boolean, found " + type_name(*c));
    }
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
        out.rows.push_back(row((*its)[i], "/iterations/" + std::to_string(i)));
    }
    finish();
    std::map<std::string, bool> seen;
    for (const RunRow& r : out.rows)
      for (const auto& e : r.errors) seen[e.first] = true;
    for (const auto& s : seen) out.resources.push_back(s.first);
    for (const RunRow& r : out.rows)
      if (r.truth_total != out.rows.front().truth_total)
        out.truth_changes = true;
    return out;
  }

 private:
  RunRow row(const json& it, const std::string& path) {
    RunRow r;
    if (!it.is_object()) {
      error(path, "expected an iteration object, found " + type_name(it));
      return r;
    }
    r.iteration = number(it, "iteration", path, true).value_or(0);
    r.alpha = number(it, "alpha", path, false);
    r.exploration = number(it, "exploration", path, false);
    r.solve_seconds = number(it, "solve_seconds", path, false);
    r.planned = number(it, "satisfaction_planned", path, true).value_or(0);
    r.executed = number(it, "satisfaction_executed", path, true).value_or(0);
    if (const json* s = member(it, "stopped_by", path, false);
        s && s->is_string())
      r.stopped_by = s->get<std::string>();
    if (const json* s = member(it, "status", path, false)) {
      if (s->is_string())
        r.status = s->get<std::string>();
      else
        error(path + "/status", "expected a string, found " + type_name(*s));
    }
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

  void error(const std::string& path, const std::string& message) {
    problems_.push_back(
        {"render.result", SourceLocation{file_, 0, 0, path}, message, {}});
  }
  void finish() {
    if (!problems_.empty()) throw InputError(std::move(problems_));
  }

  std::string file_;
  std::vector<Diagnostic> problems_;
};

std::vector<ChartPanel> run_panels(const RunData& run) {
  ChartPanel sat{
      "Satisfaction per iteration", "iteration", "satisfaction J_sat", {}};
  sat.y_min = 0;
  sat.y_max = 1;
  // Planned wide under executed: both show where they coincide.
  ChartSeries planned{"planned", {}, {}};
  planned.width = 4;
  ChartSeries executed{"executed", {}, {}};
  for (const RunRow& r : run.rows) {
    planned.x.push_back(r.iteration);
    planned.y.push_back(r.planned);
    executed.x.push_back(r.iteration);
    executed.y.push_back(r.executed);
  }
  sat.series = {planned, executed};
  if (run.oracle) {
    ChartSeries oracle{"oracle", {}, {}, true, "#555555", false};
    const double x0 = run.rows.empty() ? 0 : run.rows.front().iteration;
    const double x1 = run.rows.empty() ? 0 : run.rows.back().iteration;
    oracle.x = {x0, x1};
    oracle.y = {*run.oracle, *run.oracle};
    sat.series.push_back(oracle);
  }
  ChartPanel err{"Estimation error per iteration",
                 "iteration",
                 "mean |truth - estimate|",
                 {}};
  err.y_min = 0;
  for (const std::string& h : run.resources) {
    ChartSeries s{h, {}, {}};
    for (const RunRow& r : run.rows) {
      auto it = r.errors.find(h);
      s.x.push_back(r.iteration);
      s.y.push_back(it == r.errors.end() ? NAN : it->second);
    }
    err.series.push_back(s);
  }
  if (!run.truth_changes) return {sat, err};
  // --- dynamics: only when the truth changes between iterations ---
  ChartPanel truth{"True amount before each iteration",
                   "iteration",
                   "total of each resource",
                   {}};
  truth.y_min = 0;
  std::map<std::string, bool> names;
  for (const RunRow& r : run.rows)
    for (const auto& e : r.truth_total) names[e.first] = true;
  for (const auto& [h, unused] : names) {
    ChartSeries s{h, {}, {}};
    for (const RunRow& r : run.rows) {
      auto it = r.truth_total.find(h);
      s.x.push_back(r.iteration);
      s.y.push_back(it == r.truth_total.end() ? NAN : it->second);
    }
    truth.series.push_back(s);
  }
  return {sat, err, truth};
}

std::string fixed(std::optional<double> v, int digits) {
  if (!v) return "&#8211;";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, *v + 0.0);
  return buf;
}

// What made the run (its result file's provenance): the catlas version, the
// scenario file and its hash, why the loop stopped, the rounds cut by time,
// and every setting in force with where it came from, in the table's order.
std::string provenance_html(const RunData& run) {
  int cut = 0;
  for (const RunRow& r : run.rows) cut += r.stopped_by == "time_limit";
  std::string out = "<p>";
  const json& p = run.provenance;
  if (p.is_object()) {
    if (p.contains("catlas") && p["catlas"].is_string())
      out += "catlas " + xml_escape(p["catlas"].get<std::string>());
    if (p.contains("command") && p["command"].is_string())
      out += " " + xml_escape(p["command"].get<std::string>());
    if (p.contains("scenario") && p["scenario"].is_object()) {
      const json& sc = p["scenario"];
      out += " on " + xml_escape(sc.value("file", std::string()));
      if (sc.contains("hash") && sc["hash"].is_string())
        out += " (" + xml_escape(sc["hash"].get<std::string>()) + ")";
    }
    out += "; ";
  }
  if (!run.stop_reason.empty())
    out += "stopped: " + xml_escape(run.stop_reason) + "; ";
  out += "rounds cut by time: " + std::to_string(cut) + "</p>\n";
  if (!p.is_object() || !p.contains("settings") || !p["settings"].is_object())
    return out;
  const json& settings = p["settings"];
  out += "<table>\n<tr><th>setting</th><th>value</th><th>from</th></tr>\n";
  for (const SettingRecord& s : user_settings()) {
    if (!settings.contains(s.name) || !settings[s.name].is_object()) continue;
    const json& v = settings[s.name];
    const std::string source = v.value("source", std::string());
    out += "<tr><td style=\"text-align: left\">" + xml_escape(s.name) +
           "</td><td>" +
           xml_escape(v.contains("value") ? s.value_text(v["value"]) : "") +
           "</td><td style=\"text-align: left\">" + xml_escape(source) +
           "</td></tr>\n";
  }
  return out + "</table>\n";
}

std::string iteration_table(const RunData& run) {
  std::string out =
      "<table>\n<tr><th>iteration</th><th>alpha</th>"
      "<th>status</th><th>planned</th><th>executed</th>"
      "<th>exploration</th>";
  for (const auto& h : run.resources)
    out += "<th>error " + xml_escape(h) + "</th>";
  // --- dynamics: the true amounts, when they change ---
  std::vector<std::string> truth_names;
  if (run.truth_changes) {
    std::map<std::string, bool> names;
    for (const RunRow& r : run.rows)
      for (const auto& e : r.truth_total) names[e.first] = true;
    for (const auto& [h, unused] : names) {
      truth_names.push_back(h);
      out += "<th>truth " + xml_escape(h) + "</th>";
    }
  }
  out += "<th>solve s</th></tr>\n";
  for (const RunRow& r : run.rows) {
    out += "<tr><td>" + fixed(r.iteration, 0) + "</td><td>" +
           fixed(r.alpha, 3) + "</td><td>" + xml_escape(r.status) +
           (r.stopped_by == "time_limit" ? " (cut by time)" : "") +
           "</td><td>" + fixed(r.planned, 3) + "</td><td>" +
           fixed(r.executed, 3) + "</td><td>" + fixed(r.exploration, 3) +
           "</td>";
    for (const auto& h : run.resources) {
      auto it = r.errors.find(h);
      out += "<td>" +
             fixed(it == r.errors.end() ? std::nullopt
                                        : std::optional<double>(it->second),
                   2) +
             "</td>";
    }
    for (const auto& h : truth_names) {
      auto it = r.truth_total.find(h);
      out +=
          "<td>" +
          fixed(it == r.truth_total.end() ? std::nullopt
                                          : std::optional<double>(it->second),
                2) +
          "</td>";
    }
    out += "<td>" + fixed(r.solve_seconds, 2) + "</td></tr>\n";
  }
  return out + "</table>\n";
}

std::string figure(const std::string& file, const std::string& caption) {
  return "<figure><img src=\"" + xml_escape(file) + "\" alt=\"" +
         xml_escape(caption) + "\"/><figcaption>" + xml_escape(caption) +
         "</figcaption></figure>\n";
}

}  // namespace

std::string render_run_svg(const nlohmann::json& result,
                           const std::string& file) {
  return render_charts_svg(run_panels(ResultReader(file).read(result)));
}

bool is_run_report_file(const std::string& name, int iterations) {
  if (name == "index.html" || name == "run.svg" || name == "map-truth.svg" ||
      name == "map-belief.svg")
    return true;
  const std::string prefix = "plan-", suffix = ".svg";
  if (name.size() <= prefix.size() + suffix.size() ||
      name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 || (digits.size() > 1 && digits[0] == '0') ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  return std::stoi(digits) < iterations;
}

void write_run_report(const std::string& dir, const Scenario& sc,
                      const nlohmann::json& result,
                      const std::vector<Plan>& plans,
                      const Belief* final_belief, const ViewerInput* viewer) {
  namespace fs = std::filesystem;
  const RunData run = ResultReader("").read(result);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError("render.report_dir", SourceLocation{dir, 0, 0, {}},
                     "cannot create the report folder" +
                         (ec ? ": " + ec.message() : std::string()));
  auto write = [&](const std::string& name, const std::string& text) {
    write_text_file((fs::path(dir) / name).string(), text);
  };

  std::string maps;
  write("run.svg", render_charts_svg(run_panels(run)));
  MapLayers truth;
  truth.title = sc.name + ": the truth";
  truth.stocks = sc.truth;
  truth.stocks_caption = "truth";
  write("map-truth.svg", render_map_svg(sc, truth));
  maps += figure("map-truth.svg", "The environment and the true resources");
  if (final_belief) {
    MapLayers belief;
    belief.title = sc.name + ": final belief";
    belief.stocks = final_belief->mean;
    belief.stocks_caption = "belief mean";
    belief.omega = uncertainty_map(sc, *final_belief);
    write("map-belief.svg", render_map_svg(sc, belief));
    maps += figure("map-belief.svg",
                   "The final belief: estimated resources (bars) and the "
                   "uncertainty map (shading)");
  }
  std::string trajectories;
  for (size_t i = plans.size(); i-- > 0;) {  // the last plan first
    if (plans[i].robots.empty()) continue;
    const std::string name = "plan-" + std::to_string(i) + ".svg";
    MapLayers layers;
    layers.title = sc.name + ": plan of iteration " + std::to_string(i);
    layers.plan = plans[i];
    layers.stocks = declared_stocks(sc, plans[i]);
    layers.stocks_caption = "stocks relied on";
    write(name, render_map_svg(sc, layers));
    trajectories +=
        figure(name, "Trajectories planned in iteration " + std::to_string(i));
  }

  std::string viewer_link;
  if (viewer) {
    write("viewer.html", render_viewer_html(sc, *viewer));
    viewer_link =
        "<p><a href=\"viewer.html\">Open the viewer</a>: every "
        "iteration's plan and executed plan over time (robots, loads, "
        "stocks, claims), one page with its script inline.</p>\n";
  }

  std::string summary = std::to_string(run.rows.size()) + " iterations";
  if (run.converged)
    summary += *run.converged ? ", converged" : ", not converged";
  if (!run.seed.empty()) summary += ", seed " + run.seed;
  if (!run.stop_reason.empty())
    summary += ", stopped: " + xml_escape(run.stop_reason);
  if (run.oracle) summary += ", oracle satisfaction " + fixed(run.oracle, 3);
  const std::string name = run.scenario.empty() ? sc.name : run.scenario;
  write(
      "index.html",
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
      "<title>catlas run: " +
          xml_escape(name) +
          "</title>\n<style>\n"
          "body { font-family: sans-serif; margin: 2em; color: #222; }\n"
          "table { border-collapse: collapse; }\n"
          "th, td { border: 1px solid #ccc; padding: 3px 8px; "
          "text-align: right; }\n"
          "th { background: #f2f2f2; }\n"
          "img { max-width: 100%; border: 1px solid #ddd; }\n"
          "figure { margin: 1em 0; }\n"
          "</style>\n</head>\n<body>\n<h1>catlas run: " +
          xml_escape(name) + "</h1>\n<p>" + summary + "</p>\n" + viewer_link +
          "<h2>Settings</h2>\n" + provenance_html(run) + "<h2>Curves</h2>\n" +
          figure("run.svg", "Satisfaction and estimation error per iteration") +
          "<h2>Iterations</h2>\n" + iteration_table(run) + "<h2>Maps</h2>\n" +
          maps + (trajectories.empty() ? "" : "<h2>Trajectories</h2>\n") +
          trajectories + "</body>\n</html>\n");
}

}  // namespace catlas
