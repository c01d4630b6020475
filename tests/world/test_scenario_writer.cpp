#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "catlas/scenario.hpp"

using namespace catlas;
using Json = nlohmann::ordered_json;

namespace {

std::string example(const std::string& name) {
  return std::string(CATLAS_SOURCE_DIR) + "/examples/" + name;
}

Scenario read_back(const Scenario& sc) {
  return parse_scenario(scenario_to_json(sc).dump(2), "<written>");
}

// Every field the reader sets, compared.
void require_equal(const Scenario& a, const Scenario& b) {
  REQUIRE(a.name == b.name);
  REQUIRE(a.description == b.description);
  REQUIRE(a.env.num_states() == b.env.num_states());
  for (int q = 0; q < a.env.num_states(); ++q) {
    const State &s = a.env.state(q), &t = b.env.state(q);
    REQUIRE(s.id == t.id);
    REQUIRE(s.labels == t.labels);
    REQUIRE(s.xy.has_value() == t.xy.has_value());
    if (s.xy) REQUIRE((s.xy->x == t.xy->x && s.xy->y == t.xy->y));
    REQUIRE(s.shape.size() == t.shape.size());
    for (size_t i = 0; i < s.shape.size(); ++i)
      REQUIRE((s.shape[i].x == t.shape[i].x && s.shape[i].y == t.shape[i].y));
  }
  REQUIRE(a.env.num_edges() == b.env.num_edges());
  for (int e = 0; e < a.env.num_edges(); ++e) {
    REQUIRE(a.env.edge(e).from == b.env.edge(e).from);
    REQUIRE(a.env.edge(e).to == b.env.edge(e).to);
    REQUIRE(a.env.edge(e).weight == b.env.edge(e).weight);
  }
  REQUIRE(a.resources.size() == b.resources.size());
  for (size_t h = 0; h < a.resources.size(); ++h) {
    REQUIRE(a.resources[h].name == b.resources[h].name);
    REQUIRE(a.resources[h].divisible == b.resources[h].divisible);
  }
  REQUIRE(a.classes.size() == b.classes.size());
  for (size_t g = 0; g < a.classes.size(); ++g) {
    const RobotClass &c = a.classes[g], &d = b.classes[g];
    REQUIRE(c.name == d.name);
    REQUIRE(c.capabilities == d.capabilities);
    REQUIRE(c.capacity.uniform == d.capacity.uniform);
    REQUIRE(c.capacity.total == d.capacity.total);
    REQUIRE(c.capacity.per_resource == d.capacity.per_resource);
    REQUIRE(c.sensor.sigma == d.sensor.sigma);
    REQUIRE(c.sensor.radius == d.sensor.radius);
  }
  REQUIRE(a.robots.size() == b.robots.size());
  for (size_t j = 0; j < a.robots.size(); ++j) {
    REQUIRE(a.robots[j].id == b.robots[j].id);
    REQUIRE(a.robots[j].cls == b.robots[j].cls);
    REQUIRE(a.robots[j].start == b.robots[j].start);
  }
  REQUIRE(a.truth == b.truth);
  REQUIRE(a.specification == b.specification);
  REQUIRE(a.horizon == b.horizon);
  REQUIRE(a.belief.prior_mean == b.belief.prior_mean);
  REQUIRE(a.belief.prior_variance == b.belief.prior_variance);
  REQUIRE(a.belief.weights == b.belief.weights);
  REQUIRE(a.loop.alpha == b.loop.alpha);
  REQUIRE(a.loop.decay == b.loop.decay);
  REQUIRE(a.loop.max_iterations == b.loop.max_iterations);
  REQUIRE(a.loop.patience == b.loop.patience);
  REQUIRE(a.loop.tolerance == b.loop.tolerance);
  REQUIRE(a.loop.seed == b.loop.seed);
  REQUIRE(a.loop.exploration_weight == b.loop.exploration_weight);
  REQUIRE(a.loop.risk == b.loop.risk);
  REQUIRE(a.solver.time_limit_s == b.solver.time_limit_s);
  REQUIRE(a.solver.mip_gap == b.solver.mip_gap);
  REQUIRE(a.solver.threads == b.solver.threads);
  REQUIRE(a.solver.isolate == b.solver.isolate);
  REQUIRE(a.solver.heuristic == b.solver.heuristic);
  REQUIRE(a.solver.until_cases == b.solver.until_cases);
  REQUIRE(a.solver.until_search == b.solver.until_search);
  REQUIRE(a.solver.backend == b.solver.backend);
  REQUIRE(a.dynamics.reset == b.dynamics.reset);
  REQUIRE(a.dynamics.given() == b.dynamics.given());
  if (a.dynamics.given()) {
    const auto production = [&](const Scenario& s) {
      return s.dynamics.production.size() > 0
                 ? Eigen::MatrixXd(s.dynamics.production)
                 : Eigen::MatrixXd(Eigen::MatrixXd::Zero(s.num_resources(),
                                                         s.env.num_states()));
    };
    REQUIRE(production(a) == production(b));
    auto variance = [&](const Scenario& s) {
      std::vector<double> v = s.dynamics.process_variance;
      v.resize(s.resources.size(), 0.0);
      return v;
    };
    REQUIRE(variance(a) == variance(b));
  }
  REQUIRE(a.exchange_limited == b.exchange_limited);
  for (int q = 0; q < a.env.num_states(); ++q)
    REQUIRE(a.exchanges_at(q) == b.exchanges_at(q));
}

}  // namespace

TEST_CASE("scenario_to_json reads back to the same scenario", "[scenario]") {
  for (const char* name :
       {"planetary.json", "planetary-dynamics.json", "scalability-5x5-m1.json",
        "scalability-8x8-m5.json", "tiny-carry.json", "tiny-line.json"}) {
    INFO(name);
    const Scenario sc = load_scenario(example(name));
    const Scenario again = read_back(sc);
    require_equal(sc, again);
    // Written again, the same text: a fixed point.
    REQUIRE(scenario_to_json(again).dump() == scenario_to_json(sc).dump());
  }
}

TEST_CASE("scenario_to_json writes a LOMAP map out and every setting",
          "[scenario]") {
  const Scenario sc = load_scenario(example("planetary.json"));
  const Json j = scenario_to_json(sc);
  REQUIRE(j["environment"]["states"].size() == 97);
  REQUIRE(j["environment"].contains("edges"));
  REQUIRE(!j["environment"].contains("lomap"));
  REQUIRE(j["environment"]["states"][0]["shape"].size() >= 3);
  REQUIRE(j["solver"]["threads"] == 2);
  REQUIRE(j["loop"]["exploration_weight"] == 0.001);
  // Three robots of a class at one start are one entry.
  REQUIRE(j["robots"].size() == 3);
  REQUIRE(j["robots"][0]["count"] == 3);
}

TEST_CASE(
    "scenario_to_json keeps exchange states, dynamics, per-resource "
    "capacities and a description",
    "[scenario]") {
  Json doc = Json::parse(R"J({
    "name": "written",
    "description": "two states",
    "environment": {
      "states": [{"id": "q1", "labels": ["home"]}, {"id": "q2", "xy": [1, 0.5]}],
      "edges": [{"from": "q1", "to": "q1", "weight": 1},
                {"from": "q1", "to": "q2", "weight": 3},
                {"from": "q2", "to": "q1", "weight": 3},
                {"from": "q2", "to": "q2", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "box", "divisible": false}],
    "classes": [{"name": "a", "capabilities": ["a"], "capacity": {"box": 2},
                 "sensor": {"sigma": {"h1": 0.25}, "radius": 1}}],
    "robots": [{"class": "a", "start": "q1"}, {"class": "a", "start": "q2"},
               {"class": "a", "start": "q1"}],
    "truth": {"h1": {"q2": 0.1}, "box": {"q1": 3}},
    "specification": "F[0,8] T(1, home, {(a,1)}, {(box,1)})",
    "belief": {"prior_mean": 0.5, "prior_variance": 2, "weights": {"h1": 0}},
    "loop": {"seed": 18446744073709551615, "tolerance": 1e-9, "risk": 0.1},
    "solver": {"isolate": false, "time_limit_s": 0.25, "until_cases": false,
               "heuristic": false, "backend": "cbc-program"},
    "dynamics": {"reset": false, "production": {"box": {"q2": 1}},
                 "process_variance": {"h1": 0.5}},
    "exchange": {"labels": ["home"]}
  })J");
  const Scenario sc = parse_scenario(doc.dump(), "x.json");
  const Scenario again = read_back(sc);
  require_equal(sc, again);
  REQUIRE(again.exchange_limited);
  REQUIRE(!again.exchanges_at(1));
  const Json j = scenario_to_json(sc);
  REQUIRE(j["robots"].size() == 3);  // not in a row: three entries
  REQUIRE(j["exchange"]["states"] == Json::array({"q1"}));
}

TEST_CASE("a mission of capabilities only needs no resources or capacities",
          "[scenario]") {
  const Scenario sc = parse_scenario(R"J({
    "environment": {"grid": {"rows": 1, "cols": 3,
                             "labels": {"goal": [[0, 2]]}}},
    "classes": [{"name": "a", "capabilities": ["a"]}],
    "robots": [{"class": "a", "start": "r0c0"}],
    "specification": "F[0,4] T(1, goal, {(a,1)})"
  })J",
                                     "capabilities.json");
  REQUIRE(sc.resources.empty());
  REQUIRE(sc.truth.rows() == 0);
  REQUIRE(sc.truth.cols() == 3);
  REQUIRE(sc.classes[0].capacity.total == 0);
  require_equal(sc, read_back(sc));
  // A resource the formula asks for must still be declared.
  try {
    parse_scenario(R"J({
      "environment": {"grid": {"rows": 1, "cols": 2,
                               "labels": {"goal": [[0, 1]]}}},
      "classes": [{"name": "a", "capabilities": ["a"]}],
      "robots": [{"class": "a", "start": "r0c0"}],
      "truth": {"h1": {"r0c1": 1}},
      "specification": "F[0,4] T(1, goal, {(a,1)}, {(h1,1)})"
    })J",
                   "x.json");
    FAIL("expected InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().front().id == "scenario.unknown_resource");
  }
}
