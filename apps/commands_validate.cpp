// `catlas validate SCENARIO`: reads and checks a scenario, prints a summary.
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "catlas/formula.hpp"
#include "catlas/scenario.hpp"
#include "cli.hpp"

namespace catlas::cli {
namespace {

// "{a, b}" from names.
std::string braced(const std::vector<std::string>& items) {
  std::string out = "{";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out + "}";
}

// "{h1: 1.5, h2: 2}" from per-resource values.
std::string per_resource(const Scenario& s, const std::vector<double>& values) {
  std::vector<std::string> items;
  for (int h = 0; h < s.num_resources(); ++h)
    items.push_back(
        s.resources[h].name + ": " +
        format_number(h < static_cast<int>(values.size()) ? values[h] : 0.0));
  return braced(items);
}

void print_environment(const Environment& env) {
  int self_loops = 0;
  int isolated = 0;
  int min_weight = 0;
  int max_weight = 0;
  for (const Edge& e : env.edges()) {
    self_loops += e.from == e.to;
    min_weight = min_weight ? std::min(min_weight, e.weight) : e.weight;
    max_weight = std::max(max_weight, e.weight);
  }
  for (int q = 0; q < env.num_states(); ++q)
    isolated += env.out_edges(q).empty() && env.in_edges(q).empty();
  std::cout << "states: " << env.num_states() << " (" << isolated
            << " isolated)\n";
  std::cout << "edges: " << env.num_edges() << " (" << self_loops
            << " self-loops";
  if (env.num_edges() > 0)
    std::cout << ", weights " << min_weight << ".." << max_weight;
  std::cout << ")\n";
  std::unordered_map<std::string, int> per_label;  // states per label
  for (const State& s : env.states())
    for (const std::string& label : s.labels) ++per_label[label];
  std::vector<std::string> labels;
  for (const auto& label : env.labels())
    labels.push_back(label + ": " + std::to_string(per_label[label]));
  std::cout << "labels: " << braced(labels) << " (states per label)\n";
}

void print_resources(const Scenario& s) {
  std::cout << "resources:";
  if (s.resources.empty()) std::cout << " none";
  std::cout << "\n";
  for (int h = 0; h < s.num_resources(); ++h)
    std::cout << "  " << s.resources[h].name << ": "
              << (s.resources[h].divisible ? "divisible" : "indivisible")
              << ", truth total " << format_number(s.truth.row(h).sum())
              << "\n";
}

void print_classes(const Scenario& s) {
  std::cout << "classes:\n";
  for (const RobotClass& g : s.classes) {
    std::cout << "  " << g.name << ": capabilities " << braced(g.capabilities)
              << ", capacity ";
    if (g.capacity.uniform)
      std::cout << format_number(g.capacity.total) << " (uniform)";
    else
      std::cout << per_resource(s, g.capacity.per_resource);
    std::cout << ", sensor sigma " << per_resource(s, g.sensor.sigma)
              << " radius " << g.sensor.radius << "\n";
  }
}

// Robots grouped by class, then by start in order of first appearance.
void print_robots(const Scenario& s) {
  std::cout << "robots: " << s.robots.size() << "\n";
  for (int g = 0; g < s.num_classes(); ++g) {
    std::vector<std::pair<int, int>> starts;  // (state, count)
    for (const Robot& r : s.robots) {
      if (r.cls != g) continue;
      auto it = std::find_if(starts.begin(), starts.end(),
                             [&](const auto& p) { return p.first == r.start; });
      if (it == starts.end())
        starts.emplace_back(r.start, 1);
      else
        ++it->second;
    }
    if (starts.empty()) continue;
    std::cout << "  " << s.classes[g].name << ":";
    for (size_t i = 0; i < starts.size(); ++i)
      std::cout << (i ? "," : "") << " " << starts[i].second << " at "
                << s.env.state(starts[i].first).id;
    std::cout << "\n";
  }
}

// --- dynamics: printed only when given ---
void print_dynamics(const Scenario& s) {
  const DynamicsSettings& d = s.dynamics;
  if (!d.given()) return;
  std::cout << "dynamics: "
            << (d.reset ? "the truth resets before every iteration"
                        : "the truth carries over between iterations")
            << (d.reset ? " (reset true)\n" : " (reset false)\n");
  std::cout << "  production per iteration:";
  bool any = false;
  for (int h = 0; h < d.production.rows(); ++h) {
    std::string at;
    for (int q = 0; q < d.production.cols(); ++q)
      if (d.production(h, q) > 0)
        at += (at.empty() ? "" : ", ") + s.env.state(q).id + " " +
              format_number(d.production(h, q));
    if (at.empty()) continue;
    std::cout << (any ? ";" : "") << " " << s.resources[h].name << " "
              << format_number(d.production.row(h).sum()) << " (" << at << ")";
    any = true;
  }
  std::cout << (any ? "" : " none") << "\n";
  std::cout << "  process variance per iteration: "
            << (d.process_variance.empty()
                    ? std::string("0")
                    : per_resource(s, d.process_variance))
            << "\n";
}
// --- end dynamics ---
// ---- exchange states: only with the key, so that the summary of
// a scenario without it stays as it was.
void print_exchange(const Scenario& s) {
  if (s.exchange_states.empty()) return;
  std::vector<std::string> ids;
  for (int q = 0; q < s.env.num_states(); ++q)
    if (s.exchanges_at(q)) ids.push_back(s.env.state(q).id);
  std::cout << "exchange states: " << ids.size() << " of " << s.env.num_states()
            << " " << braced(ids) << "\n";
}
// ---- end exchange states

// ---- travel uncertainty: only when given.
void print_travel(const Scenario& s) {
  if (!s.has_travel_uncertainty()) return;
  int with_durations = 0, blockable = 0, with_truth = 0;
  for (int e = 0; e < s.env.num_edges(); ++e) {
    const EdgeTravel& t = s.env.travel(e);
    with_durations += !t.durations.empty();
    with_truth += !t.truth.empty();
    blockable += t.blocked > 0;
  }
  std::cout << "travel: " << with_durations
            << " edges with a duration distribution";
  if (with_truth > 0)
    std::cout << " (" << with_truth << " with a true one of their own)";
  std::cout << ", " << blockable << " that may be blocked\n";
  std::vector<std::string> failing;
  for (const RobotClass& g : s.classes)
    if (g.failure > 0)
      failing.push_back(g.name + " " + format_number(g.failure));
  if (!failing.empty())
    std::cout << "  failure per step: " << braced(failing) << "\n";
  if (s.loop.travel_risk >= 0)
    std::cout << "  travel risk: " << format_number(s.loop.travel_risk) << "\n";
}
// ---- end travel uncertainty

int run_validate(const std::string& path) {
  const Scenario s = load_scenario(path);
  std::cout << "scenario: " << s.name << "\n";
  if (!s.description.empty())
    std::cout << "description: " << s.description << "\n";
  print_environment(s.env);
  print_resources(s);
  print_classes(s);
  print_robots(s);
  print_dynamics(s);
  print_exchange(s);
  print_travel(s);
  std::cout << "formula: " << to_string(s.formula) << "\n";
  std::cout << "tasks: " << tasks(s.formula).size() << "\n";
  std::cout << "horizon: K = " << s.horizon << "\n";
  print_robots_without_walk(s, "warning", std::cout);
  std::cout << "valid: yes\n";
  return kExitOk;
}

}  // namespace

Command add_validate_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "validate", "Read and check a scenario file and print a summary");
  auto path = std::make_shared<std::string>();
  app->add_option("SCENARIO", *path, "Scenario JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  auto limits = add_setting_options(*app, "validate");
  return {app, [path, limits] {
            limits->apply_limits();
            return run_validate(*path);
          }};
}

}  // namespace catlas::cli
