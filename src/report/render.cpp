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
#include "io/result_file.hpp"

namespace catlas {
namespace {

using nlohmann::json;

using detail::ResultIteration;

// What the pictures and the report use of a result file: the file as read,
// every estimation_error key (sorted) and whether some truth_total differs
// between iterations.
struct RunData : detail::ResultFile {
  std::vector<std::string> resources;
  bool truth_changes = false;
};

RunData run_data(const json& result, const std::string& file) {
  RunData out;
  static_cast<detail::ResultFile&>(out) =
      detail::read_result_file(result, file, "render.result");
  std::map<std::string, bool> seen;
  for (const ResultIteration& r : out.iterations)
    for (const auto& e : r.errors) seen[e.first] = true;
  for (const auto& s : seen) out.resources.push_back(s.first);
  for (const ResultIteration& r : out.iterations)
    if (r.truth_total != out.iterations.front().truth_total)
      out.truth_changes = true;
  return out;
}

}  // namespace

std::vector<int> result_iterations(const nlohmann::json& result,
                                   const std::string& file) {
  std::vector<int> out;
  for (const ResultIteration& it :
       detail::read_result_file(result, file, "render.result").iterations)
    out.push_back(static_cast<int>(it.iteration));
  return out;
}

namespace {

std::vector<ChartPanel> run_panels(const RunData& run) {
  ChartPanel sat{
      "Satisfaction per iteration", "iteration", "satisfaction J_sat", {}};
  sat.y_min = 0;
  sat.y_max = 1;
  // Planned wide under executed: both show where they coincide.
  ChartSeries planned{"planned", {}, {}};
  planned.width = 4;
  ChartSeries executed{"executed", {}, {}};
  for (const ResultIteration& r : run.iterations) {
    planned.x.push_back(r.iteration);
    planned.y.push_back(r.planned);
    executed.x.push_back(r.iteration);
    executed.y.push_back(r.executed);
  }
  sat.series = {planned, executed};
  if (run.oracle) {
    ChartSeries oracle{"oracle", {}, {}, true, "#555555", false};
    const double x0 =
        run.iterations.empty() ? 0 : run.iterations.front().iteration;
    const double x1 =
        run.iterations.empty() ? 0 : run.iterations.back().iteration;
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
    for (const ResultIteration& r : run.iterations) {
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
  for (const ResultIteration& r : run.iterations)
    for (const auto& e : r.truth_total) names[e.first] = true;
  for (const auto& [h, unused] : names) {
    ChartSeries s{h, {}, {}};
    for (const ResultIteration& r : run.iterations) {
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
  for (const ResultIteration& r : run.iterations)
    cut += r.stopped_by == "time_limit";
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
    for (const ResultIteration& r : run.iterations)
      for (const auto& e : r.truth_total) names[e.first] = true;
    for (const auto& [h, unused] : names) {
      truth_names.push_back(h);
      out += "<th>truth " + xml_escape(h) + "</th>";
    }
  }
  out += "<th>solve s</th></tr>\n";
  for (const ResultIteration& r : run.iterations) {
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
  return render_charts_svg(run_panels(run_data(result, file)));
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
  const RunData run = run_data(result, "");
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

  std::string summary = std::to_string(run.iterations.size()) + " iterations";
  if (run.converged)
    summary += *run.converged ? ", converged" : ", not converged";
  if (run.seed) summary += ", seed " + std::to_string(*run.seed);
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
