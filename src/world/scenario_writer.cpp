// A scenario written back as a scenario file's JSON (scenario_to_json).
#include <string>
#include <vector>

#include "catlas/scenario.hpp"

namespace catlas {

namespace {

using Json = nlohmann::ordered_json;

Json point(const Point& p) { return Json::array({p.x, p.y}); }

// {resource: value} for every resource.
Json by_resource(const Scenario& sc, const std::vector<double>& values) {
  Json out = Json::object();
  for (int h = 0; h < sc.num_resources(); ++h)
    out[sc.resources[h].name] = h < static_cast<int>(values.size())
                                    ? values[static_cast<size_t>(h)]
                                    : 0.0;
  return out;
}

// {resource: {state: amount}} for the amounts that are not 0.
Json amounts(const Scenario& sc, const Eigen::MatrixXd& m) {
  Json out = Json::object();
  for (int h = 0; h < m.rows(); ++h)
    for (int q = 0; q < m.cols(); ++q)
      if (m(h, q) != 0) out[sc.resources[h].name][sc.env.state(q).id] = m(h, q);
  return out;
}

Json environment(const Environment& env) {
  Json states = Json::array();
  for (const State& s : env.states()) {
    Json state = {{"id", s.id}};
    if (!s.labels.empty()) state["labels"] = s.labels;
    if (s.xy) state["xy"] = point(*s.xy);
    if (!s.shape.empty()) {
      Json shape = Json::array();
      for (const Point& p : s.shape) shape.push_back(point(p));
      state["shape"] = std::move(shape);
    }
    states.push_back(std::move(state));
  }
  Json edges = Json::array();
  for (const Edge& e : env.edges())
    edges.push_back({{"from", env.state(e.from).id},
                     {"to", env.state(e.to).id},
                     {"weight", e.weight}});
  return {{"states", std::move(states)}, {"edges", std::move(edges)}};
}

Json robot_class(const Scenario& sc, const RobotClass& g) {
  Json out = {{"name", g.name}, {"capabilities", g.capabilities}};
  out["capacity"] = g.capacity.uniform
                        ? Json(g.capacity.total)
                        : by_resource(sc, g.capacity.per_resource);
  Json sensor = Json::object();
  if (sc.num_resources() > 0) sensor["sigma"] = by_resource(sc, g.sensor.sigma);
  sensor["radius"] = g.sensor.radius;
  out["sensor"] = std::move(sensor);
  return out;
}

// The robots, those of one class at one start in a row as one entry: the
// reader names them <class>.<n> in this order again.
Json robots(const Scenario& sc) {
  Json out = Json::array();
  for (size_t j = 0; j < sc.robots.size();) {
    const Robot& first = sc.robots[j];
    size_t n = 1;
    while (j + n < sc.robots.size() && sc.robots[j + n].cls == first.cls &&
           sc.robots[j + n].start == first.start)
      ++n;
    Json entry = {{"class", sc.classes[first.cls].name},
                  {"start", sc.env.state(first.start).id}};
    if (n > 1) entry["count"] = n;
    out.push_back(std::move(entry));
    j += n;
  }
  return out;
}

Json dynamics(const Scenario& sc) {
  const DynamicsSettings& d = sc.dynamics;
  Json out = {{"reset", d.reset}};
  if (d.production.size() > 0 && (d.production.array() != 0).any())
    out["production"] = amounts(sc, d.production);
  bool variance = false;
  for (double q : d.process_variance) variance = variance || q != 0;
  if (variance) out["process_variance"] = by_resource(sc, d.process_variance);
  return out;
}

}  // namespace

nlohmann::ordered_json scenario_to_json(const Scenario& sc) {
  Json doc = {{"name", sc.name}};
  if (!sc.description.empty()) doc["description"] = sc.description;
  doc["environment"] = environment(sc.env);
  Json resources = Json::array();
  for (const Resource& h : sc.resources)
    resources.push_back({{"name", h.name}, {"divisible", h.divisible}});
  doc["resources"] = std::move(resources);
  Json classes = Json::array();
  for (const RobotClass& g : sc.classes) classes.push_back(robot_class(sc, g));
  doc["classes"] = std::move(classes);
  doc["robots"] = robots(sc);
  doc["truth"] = amounts(sc, sc.truth);
  doc["specification"] = sc.specification;
  Json belief = {{"prior_mean", sc.belief.prior_mean},
                 {"prior_variance", sc.belief.prior_variance}};
  if (sc.num_resources() > 0)
    belief["weights"] = by_resource(sc, sc.belief.weights);
  doc["belief"] = std::move(belief);
  const LoopSettings& loop = sc.loop;
  doc["loop"] = {{"alpha", loop.alpha},
                 {"decay", loop.decay},
                 {"max_iterations", loop.max_iterations},
                 {"patience", loop.patience},
                 {"tolerance", loop.tolerance},
                 {"seed", loop.seed},
                 {"exploration_weight", loop.exploration_weight},
                 {"risk", loop.risk}};
  doc["solver"] = {{"time_limit_s", sc.solver.time_limit_s},
                   {"mip_gap", sc.solver.mip_gap},
                   {"threads", sc.solver.threads},
                   {"isolate", sc.solver.isolate},
                   {"heuristic", sc.solver.heuristic},
                   {"until_cases", sc.solver.until_cases},
                   {"until_search", sc.solver.until_search},
                   {"backend", sc.solver.backend}};
  if (sc.dynamics.given()) doc["dynamics"] = dynamics(sc);
  if (!sc.exchange_states.empty()) {
    Json states = Json::array();
    for (int q = 0; q < sc.env.num_states(); ++q)
      if (sc.exchanges_at(q)) states.push_back(sc.env.state(q).id);
    doc["exchange"] = {{"states", std::move(states)}};
  }
  return doc;
}

}  // namespace catlas
