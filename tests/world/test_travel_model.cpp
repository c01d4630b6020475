// The travel uncertainty of a scenario: edge duration
// distributions, blocked edges, class failures and the travel risk, from
// JSON and LOMAP files, with located errors for bad distributions.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "catlas/lomap.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;
using Json = nlohmann::ordered_json;

namespace {

// a <-> b <-> c, waits at a, b and c; the edge a -> b is uncertain.
Json base() {
  return Json::parse(R"J({
    "environment": {
      "states": [{"id": "a"}, {"id": "b"}, {"id": "c", "labels": ["goal"]}],
      "edges": [{"from": "a", "to": "a", "weight": 1},
                {"from": "b", "to": "b", "weight": 1},
                {"from": "c", "to": "c", "weight": 1},
                {"from": "a", "to": "b", "weight": 2,
                 "durations": [{"steps": 5, "p": 0.3}, {"steps": 2, "p": 0.7}],
                 "blocked": 0.1},
                {"from": "b", "to": "c", "weight": 1},
                {"from": "c", "to": "b", "weight": 1},
                {"from": "b", "to": "a", "weight": 2}]
    },
    "resources": [],
    "classes": [{"name": "r", "capabilities": ["r"], "capacity": 0,
                 "failure": 0.01}],
    "robots": [{"class": "r", "start": "a"}],
    "specification": "F[0,8] T(0, goal, {(r,1)}, {})"
  })J");
}

std::vector<Diagnostic> errors_of(const Json& doc) {
  try {
    parse_scenario(doc.dump(2), "t.json");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  FAIL("expected an InputError");
  return {};
}

// The one diagnostic of `doc`: its id and JSON path.
std::pair<std::string, std::string> single_error(const Json& doc) {
  const auto errors = errors_of(doc);
  REQUIRE(errors.size() == 1);
  INFO(errors[0].message);
  return {errors[0].id, errors[0].location.json_path};
}

std::vector<Diagnostic> lomap_errors(const std::string& yaml) {
  try {
    parse_lomap(yaml, "t.yaml");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  FAIL("expected an InputError");
  return {};
}

const char* kLomapHead = R"(directed: true
graph:
  nodes:
    q1: {prop: !!set {}}
    q2: {prop: !!set {goal: null}}
  edges:
  - [q1, q1, {weight: 1}]
  - [q2, q2, {weight: 1}]
)";

}  // namespace

TEST_CASE("edge durations, blocked edges and failures are read",
          "[scenario][travel]") {
  const Scenario sc = parse_scenario(base().dump(), "t.json");
  REQUIRE(sc.env.has_travel());
  CHECK(sc.has_travel_uncertainty());
  const int ab = sc.env.find_edge(0, 1);
  const EdgeTravel& t = sc.env.travel(ab);
  // Sorted by steps; the weight stays the nominal time.
  REQUIRE(t.durations.size() == 2);
  CHECK(t.durations[0].steps == 2);
  CHECK(t.durations[0].p == 0.7);
  CHECK(t.durations[1].steps == 5);
  CHECK(t.durations[1].p == 0.3);
  CHECK(t.truth.empty());
  CHECK(t.true_probabilities() == std::vector<double>{0.7, 0.3});
  CHECK(t.blocked == 0.1);
  CHECK(sc.env.edge(ab).weight == 2);
  CHECK(sc.env.allows_duration(ab, 2));
  CHECK(sc.env.allows_duration(ab, 5));
  CHECK_FALSE(sc.env.allows_duration(ab, 3));
  CHECK(sc.env.longest_duration(ab) == 5);
  // Certain edges.
  const int bc = sc.env.find_edge(1, 2);
  CHECK_FALSE(sc.env.travel(bc).given());
  CHECK(sc.env.longest_duration(bc) == 1);
  CHECK(sc.classes[0].failure == 0.01);
  CHECK(sc.loop.travel_risk < 0);  // off by default

  // The true law over the support.
  Json doc = base();
  doc["environment"]["edges"][3]["true_durations"] =
      Json::parse(R"([{"steps": 5, "p": 0.6}, {"steps": 2, "p": 0.4}])");
  doc["loop"] = {{"travel_risk", 0.05}};
  const Scenario truth = parse_scenario(doc.dump(), "t.json");
  CHECK(truth.env.travel(ab).truth == std::vector<double>{0.4, 0.6});
  CHECK(truth.env.travel(ab).true_probabilities() ==
        std::vector<double>{0.4, 0.6});
  CHECK(truth.loop.travel_risk == 0.05);
  // A support value without true probability has 0.
  doc["environment"]["edges"][3]["true_durations"] =
      Json::parse(R"([{"steps": 5, "p": 1}])");
  CHECK(parse_scenario(doc.dump(), "t.json").env.travel(ab).truth ==
        std::vector<double>{0, 1});

  // make_scenario keeps all of it.
  const Scenario rebuilt =
      make_scenario("again", truth.env, truth.resources, truth.classes,
                    truth.robots, truth.truth, truth.specification);
  CHECK(rebuilt.env.travel(ab).truth == truth.env.travel(ab).truth);
  CHECK(rebuilt.env.travel(ab).blocked == 0.1);
  CHECK(rebuilt.env.travel(ab).durations.size() == 2);
  CHECK(rebuilt.classes[0].failure == 0.01);

  // Without any of it, nothing is uncertain.
  Json plain = base();
  plain["environment"]["edges"][3].erase("durations");
  plain["environment"]["edges"][3].erase("blocked");
  plain["classes"][0].erase("failure");
  const Scenario certain = parse_scenario(plain.dump(), "t.json");
  CHECK_FALSE(certain.env.has_travel());
  CHECK_FALSE(certain.has_travel_uncertainty());
}

TEST_CASE("bad distributions are located errors", "[scenario][travel]") {
  const std::string edge = "/environment/edges/3";
  auto with_durations = [](const char* durations) {
    Json doc = base();
    doc["environment"]["edges"][3]["durations"] = Json::parse(durations);
    return doc;
  };
  using P = std::pair<std::string, std::string>;
  // Probabilities that do not sum to 1 (beyond 1e-6).
  CHECK(single_error(with_durations(
            R"([{"steps": 2, "p": 0.7}, {"steps": 5, "p": 0.2}])")) ==
        P{"scenario.distribution", edge + "/durations"});
  CHECK(single_error(with_durations(
            R"([{"steps": 2, "p": 0.7}, {"steps": 5, "p": 0.3000011}])")) ==
        P{"scenario.distribution", edge + "/durations"});
  // ... within the tolerance they do.
  CHECK_NOTHROW(parse_scenario(
      with_durations(
          R"([{"steps": 2, "p": 0.7}, {"steps": 5, "p": 0.3000001}])")
          .dump(),
      "t.json"));
  // Steps < 1, fractional, too long.
  CHECK(single_error(with_durations(R"([{"steps": 0, "p": 1}])")) ==
        P{"scenario.durations", edge + "/durations/0/steps"});
  CHECK(single_error(with_durations(R"([{"steps": 1.5, "p": 1}])")) ==
        P{"scenario.durations", edge + "/durations/0/steps"});
  CHECK(single_error(with_durations(R"([{"steps": 1000001, "p": 1}])")) ==
        P{"scenario.durations", edge + "/durations/0/steps"});
  // p outside [0, 1].
  const auto outside = errors_of(
      with_durations(R"([{"steps": 2, "p": 1.5}, {"steps": 5, "p": -0.5}])"));
  REQUIRE(outside.size() == 2);
  CHECK(outside[0].id == "scenario.probability");
  CHECK(outside[0].location.json_path == edge + "/durations/0/p");
  CHECK(outside[1].location.json_path == edge + "/durations/1/p");
  CHECK(single_error(with_durations(R"([{"steps": 2, "p": "0.5"}])")) ==
        P{"scenario.type", edge + "/durations/0/p"});
  // Steps given twice, an empty list, a missing key, an unknown key.
  CHECK(single_error(with_durations(
            R"([{"steps": 2, "p": 0.5}, {"steps": 2, "p": 0.5}])")) ==
        P{"scenario.durations", edge + "/durations/1/steps"});
  CHECK(single_error(with_durations("[]")) ==
        P{"scenario.durations", edge + "/durations"});
  CHECK(single_error(with_durations(R"([{"steps": 2}])")) ==
        P{"scenario.missing_key", edge + "/durations/0"});
  CHECK(single_error(with_durations(R"([{"steps": 2, "p": 1, "q": 0}])")) ==
        P{"scenario.unknown_key", edge + "/durations/0/q"});

  // A blocked probability outside [0, 1]; a failure likewise.
  Json doc = base();
  doc["environment"]["edges"][3]["blocked"] = 1.2;
  CHECK(single_error(doc) == P{"scenario.probability", edge + "/blocked"});
  doc = base();
  doc["classes"][0]["failure"] = -0.1;
  CHECK(single_error(doc) == P{"scenario.probability", "/classes/0/failure"});
  // A travel risk outside [0, 1).
  for (double bad : {1.0, -0.1, 2.0}) {
    doc = base();
    doc["loop"] = {{"travel_risk", bad}};
    CHECK(single_error(doc) == P{"scenario.range", "/loop/travel_risk"});
  }
  // No uncertainty on a self-loop.
  doc = base();
  doc["environment"]["edges"][0]["blocked"] = 0.5;
  CHECK(single_error(doc) == P{"scenario.self_loop", "/environment/edges/0"});
  // A blocked edge must leave a state where a robot can wait.
  doc = base();
  doc["environment"]["edges"].erase(0);  // a's self-loop
  CHECK(single_error(doc) ==
        P{"scenario.blocked", "/environment/edges/2/blocked"});
  // ... and, with exchange states, an exchange state.
  doc = base();
  doc["exchange"] = {{"states", {"b"}}};
  CHECK(single_error(doc) ==
        P{"scenario.blocked", "/environment/edges/3/blocked"});
  // true_durations over the support of durations, and only with them.
  doc = base();
  doc["environment"]["edges"][3]["true_durations"] =
      Json::parse(R"([{"steps": 3, "p": 1}])");
  CHECK(single_error(doc) == P{"scenario.durations", edge + "/true_durations"});
  doc = base();
  doc["environment"]["edges"][4]["true_durations"] =
      Json::parse(R"([{"steps": 1, "p": 1}])");
  CHECK(single_error(doc) ==
        P{"scenario.durations", "/environment/edges/4/true_durations"});
  doc = base();
  doc["environment"]["edges"][3]["true_durations"] =
      Json::parse(R"([{"steps": 2, "p": 0.5}])");
  CHECK(single_error(doc) ==
        P{"scenario.distribution", edge + "/true_durations"});
}

TEST_CASE("LOMAP edges give durations and blocked probabilities",
          "[lomap][travel]") {
  const Environment env = parse_lomap(
      std::string(kLomapHead) +
          "  - [q1, q2, {weight: 3, durations: [{steps: 4, p: 0.25}, "
          "{steps: 2, p: 0.75}], true_durations: [{steps: 4, p: 1}], "
          "blocked: 0.2}]\n"
          "  - [q2, q1, {weight: 3}]\n",
      "t.yaml");
  const int e = env.find_edge(0, 1);
  REQUIRE(e >= 0);
  const EdgeTravel& t = env.travel(e);
  REQUIRE(t.durations.size() == 2);
  CHECK(t.durations[0].steps == 2);
  CHECK(t.durations[0].p == 0.75);
  CHECK(t.truth == std::vector<double>{0, 1});
  CHECK(t.blocked == 0.2);
  CHECK_FALSE(env.travel(env.find_edge(1, 0)).given());

  // Undirected: both directions get the distribution.
  const Environment both = parse_lomap(
      "directed: false\n" + std::string(kLomapHead).substr(15) +
          "  - [q1, q2, {weight: 3, durations: [{steps: 3, p: 1}]}]\n",
      "t.yaml");
  CHECK(both.travel(both.find_edge(1, 0)).durations.size() == 1);

  auto errors = [&](const std::string& edge_line) {
    return lomap_errors(std::string(kLomapHead) + edge_line);
  };
  auto first_id = [](const std::vector<Diagnostic>& d) {
    REQUIRE(!d.empty());
    return d.front().id;
  };
  const std::string sum =
      "  - [q1, q2, {weight: 3, durations: [{steps: 4, p: 0.25}, {steps: 2, "
      "p: 0.7}]}]\n";
  const auto bad_sum = errors(sum);
  CHECK(first_id(bad_sum) == "lomap.distribution");
  CHECK(bad_sum.front().location.line == 9);  // the list, in the file
  CHECK(first_id(errors("  - [q1, q2, {durations: [{steps: 0, p: 1}]}]\n")) ==
        "lomap.durations");
  CHECK(
      first_id(errors("  - [q1, q2, {durations: [{steps: 2, p: .nan}]}]\n")) ==
      "lomap.probability");
  CHECK(first_id(errors("  - [q1, q2, {durations: [{steps: 2, p: 1.5}]}]\n")) ==
        "lomap.probability");
  CHECK(first_id(errors("  - [q1, q2, {durations: []}]\n")) ==
        "lomap.durations");
  CHECK(first_id(errors("  - [q1, q2, {durations: [{steps: 2}]}]\n")) ==
        "lomap.durations");
  CHECK(first_id(errors("  - [q1, q2, {blocked: -1}]\n")) ==
        "lomap.probability");
  CHECK(first_id(errors("  - [q1, q1, {weight: 1, blocked: 0.5}]\n")) ==
        "lomap.self_loop");
  CHECK(first_id(
            errors("  - [q1, q2, {true_durations: [{steps: 2, p: 1}]}]\n")) ==
        "lomap.durations");
  // The same edge again with another distribution.
  CHECK(first_id(errors(
            "  - [q1, q2, {durations: [{steps: 1, p: 1}]}]\n"
            "  - [q1, q2, {durations: [{steps: 2, p: 1}], weight: 1}]\n")) ==
        "lomap.duplicate_edge");
  // A blocked edge from a state without a self-loop.
  const auto no_wait = lomap_errors(
      "graph:\n  nodes:\n    q1: {}\n    q2: {}\n  edges:\n"
      "  - [q1, q2, {blocked: 0.5}]\n  - [q2, q1, {weight: 1}]\n");
  CHECK(first_id(no_wait) == "lomap.blocked");
}
