#include <algorithm>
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

// A small valid scenario: q1 <-> q2 <-> q12 (q12 labelled goal), two
// resources, two classes.
Json base() {
  return Json::parse(R"J({
    "environment": {
      "states": [{"id": "q1", "labels": ["home"], "xy": [0, 0]},
                 {"id": "q2"},
                 {"id": "q12", "labels": ["goal", "home"]}],
      "edges": [{"from": "q1", "to": "q1", "weight": 1},
                {"from": "q1", "to": "q2", "weight": 2},
                {"from": "q2", "to": "q1", "weight": 2},
                {"from": "q2", "to": "q12", "weight": 1},
                {"from": "q12", "to": "q2", "weight": 1},
                {"from": "q12", "to": "q12", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "box", "divisible": false}],
    "classes": [{"name": "a", "capabilities": ["a", "camera"], "capacity": 5},
                {"name": "b", "capabilities": ["b"],
                 "capacity": {"box": 2},
                 "sensor": {"sigma": {"h1": 0.5}, "radius": 1}}],
    "robots": [{"class": "a", "start": "q1", "count": 2},
               {"class": "b", "start": "q2"},
               {"class": "a", "start": "q12"}],
    "truth": {"h1": {"q2": 2.5}, "box": {"q12": 3}},
    "specification": "F[0,4] T(1, goal, {(a,1),(b,1)}, {(h1,2)})"
  })J");
}

Scenario parse(const Json& doc, const std::string& file = "dir/s.json") {
  return parse_scenario(doc.dump(2), file);
}

// The diagnostics of a document that must be rejected.
std::vector<Diagnostic> errors_of_text(const std::string& text,
                                       const std::string& file = "dir/s.json") {
  try {
    parse_scenario(text, file);
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  FAIL("expected an InputError");
  return {};
}
std::vector<Diagnostic> errors_of(const Json& doc) {
  return errors_of_text(doc.dump(2));
}

// The 1-based line and column of the first `needle` in `text`.
std::pair<int, int> position_of(const std::string& text,
                                const std::string& needle) {
  const size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  const size_t line_start = text.rfind('\n', at) + 1;  // npos + 1 == 0
  const int line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  return {line, static_cast<int>(at - line_start) + 1};
}

// Exactly one diagnostic, with this id, JSON path and message.
void check_single(const std::vector<Diagnostic>& errors, const std::string& id,
                  const std::string& path, const std::string& message) {
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == id);
  CHECK(errors[0].location.file == "dir/s.json");
  CHECK(errors[0].location.json_path == path);
  CHECK(errors[0].message == message);
}

}  // namespace

TEST_CASE("a valid scenario is resolved to indices", "[scenario]") {
  Scenario s = parse(base());
  CHECK(s.name == "s");  // the file stem
  CHECK(s.file == "dir/s.json");
  CHECK(s.env.num_states() == 3);
  CHECK(s.env.num_edges() == 6);
  CHECK(s.env.state(2).labels == std::vector<std::string>{"goal", "home"});
  REQUIRE(s.env.state(0).xy);
  CHECK_FALSE(s.env.state(1).xy);
  CHECK(s.env.state(1).labels.empty());
  CHECK(s.env.edge(1).weight == 2);
  REQUIRE(s.num_resources() == 2);
  CHECK(s.resources[1].name == "box");
  CHECK_FALSE(s.resources[1].divisible);
  REQUIRE(s.num_classes() == 2);
  CHECK(s.classes[0].capacity.uniform);
  CHECK(s.classes[0].capacity.total == 5);
  CHECK(s.classes[0].capacity.of(1) == 5);
  CHECK_FALSE(s.classes[1].capacity.uniform);
  CHECK(s.classes[1].capacity.per_resource == std::vector<double>{0, 2});
  CHECK(s.classes[1].sensor.sigma == std::vector<double>{0.5, 0});
  CHECK(s.classes[1].sensor.radius == 1);
  CHECK(s.truth.rows() == 2);
  CHECK(s.truth.cols() == 3);
  Eigen::MatrixXd truth(2, 3);
  truth << 0, 2.5, 0, 0, 0, 3;
  CHECK(s.truth == truth);
  CHECK(s.horizon == 5);
  REQUIRE(s.formula);
  CHECK(s.specification == "F[0,4] T(1, goal, {(a,1),(b,1)}, {(h1,2)})");
}

TEST_CASE("robots expand into class-numbered ids in file order", "[scenario]") {
  Scenario s = parse(base());
  REQUIRE(s.robots.size() == 4);
  std::vector<std::string> ids;
  for (const auto& r : s.robots) ids.push_back(r.id);
  CHECK(ids == std::vector<std::string>{"a.1", "a.2", "b.1", "a.3"});
  CHECK(s.robots[1].cls == 0);
  CHECK(s.robots[1].start == 0);
  CHECK(s.robots[2].cls == 1);
  CHECK(s.robots[2].start == 1);
  CHECK(s.robots[3].start == 2);
}

TEST_CASE("defaults of optional parts", "[scenario]") {
  Json doc = base();
  doc.erase("truth");
  doc["classes"][0].erase("sensor");
  Scenario s = parse(doc, "minimal.json");
  CHECK(s.name == "minimal");
  CHECK(s.truth == Eigen::MatrixXd::Zero(2, 3));
  CHECK(s.classes[0].sensor.sigma == std::vector<double>{0, 0});
  CHECK(s.classes[0].sensor.radius == 0);
  CHECK(s.belief.prior_mean == 0);
  CHECK(s.belief.prior_variance == 3.0);
  CHECK(s.belief.weights == std::vector<double>{1, 1});
  CHECK(s.loop.alpha == 1.0);
  CHECK(s.loop.decay == 0.8);
  CHECK(s.loop.max_iterations == 20);
  CHECK(s.loop.patience == 2);
  CHECK(s.loop.tolerance == 1e-6);
  CHECK(s.loop.seed == 1);
  CHECK(s.loop.exploration_weight == 1.0);
  CHECK(s.solver.time_limit_s == 60);
  CHECK(s.solver.mip_gap == 0.001);
  CHECK(s.solver.threads == 2);

  doc["name"] = "named";
  doc["belief"] = {{"prior_variance", 2}, {"weights", {{"box", 0.5}}}};
  doc["loop"] = {{"seed", 18446744073709551615ull}, {"patience", 3}};
  doc["solver"] = {{"threads", 1}};
  s = parse(doc);
  CHECK(s.name == "named");
  CHECK(s.belief.prior_variance == 2);
  CHECK(s.belief.weights == std::vector<double>{1, 0.5});
  CHECK(s.loop.seed == 18446744073709551615ull);
  CHECK(s.loop.patience == 3);
  CHECK(s.loop.decay == 0.8);
  CHECK(s.solver.threads == 1);
  CHECK(s.solver.mip_gap == 0.001);
}

TEST_CASE("grid environments", "[scenario]") {
  Json doc = base();
  doc["environment"] = Json::parse(R"J({"grid": {
      "rows": 3, "cols": 3, "weight": 2, "blocked": [[1, 1]],
      "labels": {"goal": [[2, 2], [0, 2]], "home": [[0, 0]]}}})J");
  for (auto& robot : doc["robots"]) robot["start"] = "r0c0";
  doc.erase("truth");
  Scenario s = parse(doc);
  const Environment& env = s.env;
  REQUIRE(env.num_states() == 8);
  std::vector<std::string> ids;
  for (const auto& st : env.states()) ids.push_back(st.id);
  CHECK(ids == std::vector<std::string>{"r0c0", "r0c1", "r0c2", "r1c0", "r1c2",
                                        "r2c0", "r2c1", "r2c2"});
  CHECK(env.find_state("r1c1") == -1);  // blocked
  const State& r1c2 = env.state(env.find_state("r1c2"));
  REQUIRE(r1c2.xy);
  CHECK(r1c2.xy->x == 2);  // xy = [col, row]
  CHECK(r1c2.xy->y == 1);
  CHECK(env.states_with_label("goal") ==
        std::vector<int>{env.find_state("r0c2"), env.find_state("r2c2")});
  CHECK(env.states_with_label("home") == std::vector<int>{0});
  // 8 undirected neighbour pairs (12 minus the 4 of the centre), both ways,
  // plus 8 waiting loops.
  CHECK(env.num_edges() == 24);
  auto weight = [&](const char* a, const char* b) {
    int e = env.find_edge(env.find_state(a), env.find_state(b));
    return e < 0 ? -1 : env.edge(e).weight;
  };
  CHECK(weight("r0c0", "r0c1") == 2);
  CHECK(weight("r0c1", "r0c0") == 2);
  CHECK(weight("r0c0", "r1c0") == 2);
  CHECK(weight("r1c0", "r0c0") == 2);
  CHECK(weight("r0c0", "r0c0") == 1);
  CHECK(weight("r0c1", "r1c1") == -1);
  CHECK(weight("r0c0", "r1c1") == -1);  // no diagonals
  CHECK(weight("r0c2", "r1c2") == 2);
  for (int q = 0; q < env.num_states(); ++q) CHECK(env.self_loop(q) >= 0);
  // Out-edges in increasing order of the target.
  std::vector<int> targets;
  for (int e : env.out_edges(env.find_state("r1c0")))
    targets.push_back(env.edge(e).to);
  CHECK(targets == std::vector<int>{0, 3, 5});

  doc["environment"]["grid"] = {{"rows", 1}, {"cols", 2}, {"wait", false}};
  doc["specification"] = "F[0,2] T(0, goal, {(a,1)})";
  doc["environment"]["grid"]["labels"] = {{"goal", {{0, 1}}}};
  s = parse(doc);
  CHECK(s.env.num_edges() == 2);
  CHECK(s.env.self_loop(0) == -1);
  CHECK(s.env.edge(0).weight == 1);  // default weight
}

TEST_CASE("malformed JSON gives line and column", "[scenario]") {
  auto errors =
      errors_of_text("{\n  \"name\": \"x\",\n  \"resources\": [,]\n}");
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "scenario.json_syntax");
  CHECK(errors[0].location.line == 3);
  CHECK(errors[0].location.column == 17);
  CHECK(errors[0].context == "  \"resources\": [,]\n                ^");
  CHECK(errors[0].to_string().rfind(
            "dir/s.json:3:17: invalid JSON: syntax error", 0) == 0);

  // Windows line ends: the caret line has no '\r'.
  auto crlf = errors_of_text("{\r\n  \"name\": x\r\n}");
  REQUIRE(crlf.size() == 1);
  CHECK(crlf[0].location.line == 2);
  CHECK(crlf[0].location.column == 11);
  CHECK(crlf[0].context == "  \"name\": x\n          ^");

  auto eof = errors_of_text("{\"name\": \"x\"");
  REQUIRE(eof.size() == 1);
  CHECK(eof[0].location.line == 1);
  CHECK(eof[0].location.column == 13);
}

TEST_CASE("a key given twice in one object", "[scenario]") {
  std::string text = base().dump();
  text.insert(text.size() - 1, ", \"robots\": []");
  auto errors = errors_of_text(text);
  check_single(errors, "scenario.duplicate_key", "/robots",
               "key 'robots' is given twice in this object");
  // Paths inside arrays count elements.
  errors = errors_of_text(
      R"J({"classes": [{"name": "a"}, {"name": "b", "name": "c"}]})J");
  REQUIRE(errors.size() >= 1);
  CHECK(errors[0].id == "scenario.duplicate_key");
  CHECK(errors[0].location.json_path == "/classes/1/name");
}

TEST_CASE("wrong types name the path and the expected type", "[scenario]") {
  Json doc = base();
  doc["robots"][1]["count"] = "3";
  check_single(errors_of(doc), "scenario.type", "/robots/1/count",
               "expected an integer, got a string \"3\"");
  doc = base();
  doc["environment"]["states"][0]["labels"] = "home";
  check_single(errors_of(doc), "scenario.type", "/environment/states/0/labels",
               "expected an array, got a string \"home\"");
  doc = base();
  doc["resources"][0]["divisible"] = 1;
  check_single(errors_of(doc), "scenario.type", "/resources/0/divisible",
               "expected a boolean, got a number 1");
  doc = base();
  doc["environment"]["states"][0]["xy"] = {1};
  check_single(errors_of(doc), "scenario.type", "/environment/states/0/xy",
               "expected a point [x, y], got an array");
  check_single(errors_of_text("[1]"), "scenario.type", "",
               "expected an object, got an array");
}

TEST_CASE("missing and unknown keys", "[scenario]") {
  Json doc = base();
  doc.erase("specification");
  auto errors = errors_of(doc);
  check_single(errors, "scenario.missing_key", "",
               "missing required key 'specification'");
  CHECK(errors[0].to_string() ==
        "dir/s.json: missing required key 'specification' "
        "[scenario.missing_key]");

  doc = base();
  doc["environment"]["edges"][2].erase("weight");
  check_single(errors_of(doc), "scenario.missing_key", "/environment/edges/2",
               "missing required key 'weight'");

  doc = base();
  doc["robots"][2]["strat"] = "q1";
  errors = errors_of(doc);
  check_single(errors, "scenario.unknown_key", "/robots/2/strat",
               "unknown key 'strat'; did you mean 'start'?");
  CHECK(
      errors[0].to_string() ==
      "dir/s.json /robots/2/strat: unknown key 'strat'; did you mean 'start'? "
      "[scenario.unknown_key]");

  doc = base();
  doc["loop"] = {{"max_iteration", 3}};
  check_single(errors_of(doc), "scenario.unknown_key", "/loop/max_iteration",
               "unknown key 'max_iteration'; did you mean 'max_iterations'?");
}

TEST_CASE("did you mean only when close", "[scenario]") {
  // The start of a key suggests the key.
  Json doc = base();
  doc["spec"] = doc["specification"];
  doc.erase("specification");
  auto errors = errors_of(doc);
  REQUIRE(errors.size() == 2);
  CHECK(errors[0].message ==
        "unknown key 'spec'; did you mean 'specification'?");
  CHECK(errors[1].message == "missing required key 'specification'");
  // A key like no other suggests nothing.
  doc = base();
  doc["_comment"] = "a note";
  check_single(errors_of(doc), "scenario.unknown_key", "/_comment",
               "unknown key '_comment'");
  doc = base();
  doc["robots"][0]["start"] = "depot";
  check_single(errors_of(doc), "scenario.unknown_state", "/robots/0/start",
               "unknown state 'depot'");
  doc = base();
  doc["classes"][0]["sensor"] = {{"range", 1}};
  check_single(errors_of(doc), "scenario.unknown_key",
               "/classes/0/sensor/range", "unknown key 'range'");
  // Close ones still do: one edit in a short name, two in a long one.
  doc = base();
  doc["robots"][0]["start"] = "q22";
  check_single(errors_of(doc), "scenario.unknown_state", "/robots/0/start",
               "unknown state 'q22'; did you mean 'q2'?");
  doc = base();
  doc["enviromnent"] = doc["environment"];
  doc.erase("environment");
  errors = errors_of(doc);
  REQUIRE(errors.size() >= 1);
  CHECK(errors[0].message ==
        "unknown key 'enviromnent'; did you mean 'environment'?");
}

TEST_CASE("a scenario may name its schema and describe itself", "[scenario]") {
  Json doc = base();
  doc["$schema"] = "catlas-scenario.schema.json";
  doc["description"] = "three states, two classes";
  const Scenario s = parse(doc);
  CHECK(s.description == "three states, two classes");
  CHECK(parse(base()).description.empty());
  doc["description"] = 3;
  check_single(errors_of(doc), "scenario.type", "/description",
               "expected a string, got a number 3");
  doc = base();
  doc["$schema"] = false;
  check_single(errors_of(doc), "scenario.type", "/$schema",
               "expected a string, got a boolean false");
}

TEST_CASE("unknown names suggest the closest valid one", "[scenario]") {
  Json doc = base();
  doc["robots"][2]["start"] = "q122";
  check_single(errors_of(doc), "scenario.unknown_state", "/robots/2/start",
               "unknown state 'q122'; did you mean 'q12'?");
  doc = base();
  doc["robots"][0]["class"] = "c";
  check_single(errors_of(doc), "scenario.unknown_class", "/robots/0/class",
               "unknown class 'c'; did you mean 'a'?");
  doc = base();
  doc["environment"]["edges"][3]["to"] = "q3";
  check_single(errors_of(doc), "scenario.unknown_state",
               "/environment/edges/3/to",
               "unknown state 'q3'; did you mean 'q1'?");
  doc = base();
  doc["classes"][1]["capacity"] = {{"bx", 1}};
  check_single(errors_of(doc), "scenario.unknown_resource",
               "/classes/1/capacity/bx",
               "unknown resource 'bx'; did you mean 'box'?");
  doc = base();
  doc["truth"]["h2"] = {{"q1", 1}};
  check_single(errors_of(doc), "scenario.unknown_resource", "/truth/h2",
               "unknown resource 'h2'; did you mean 'h1'?");
  doc = base();
  doc["truth"]["h1"]["q13"] = 1;
  // q13 is one edit from both q1 and q12: the first declared wins.
  check_single(errors_of(doc), "scenario.unknown_state", "/truth/h1/q13",
               "unknown state 'q13'; did you mean 'q1'?");
}

TEST_CASE("the formula must name existing labels, capabilities and resources",
          "[scenario]") {
  Json doc = base();
  doc["specification"] =
      "F[0,4] T(1, goal, {(a,1)}) &&\n  F[0,2] T(0, gaol, {(camra,1)}, "
      "{(h3,1)})";
  const std::string text = doc.dump(2);
  auto errors = errors_of_text(text);
  REQUIRE(errors.size() == 3);
  // Where the task starts, in the file: its line, and its column in the
  // line as written (the "\n" before it counts two columns).
  const auto [line, column] = position_of(text, "T(0, gaol");
  for (const auto& e : errors) {
    CHECK(e.location.file == "dir/s.json");
    CHECK(e.location.json_path == "/specification");
    CHECK(e.location.line == line);
    CHECK(e.location.column == column);
  }
  CHECK(errors[0].id == "scenario.unknown_label");
  CHECK(errors[0].message ==
        "label 'gaol' is carried by no state; did you mean 'goal'?");
  CHECK(errors[0].to_string() ==
        "dir/s.json:" + std::to_string(line) + ":" + std::to_string(column) +
            " /specification: label 'gaol' is carried by no state; did you "
            "mean 'goal'? [scenario.unknown_label]");
  CHECK(errors[1].id == "scenario.unknown_capability");
  CHECK(errors[1].message ==
        "capability 'camra' belongs to no class; did you mean 'camera'?");
  CHECK(errors[2].id == "scenario.unknown_resource");
  CHECK(errors[2].message ==
        "resource 'h3' is not declared; did you mean 'h1'?");
}

TEST_CASE("formula syntax errors keep their position and caret", "[scenario]") {
  Json doc = base();
  doc["specification"] = "F[0,4] T(1, goal, {(a,1)}";
  const std::string text = doc.dump(2);
  auto errors = errors_of_text(text);
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id.rfind("formula.", 0) == 0);
  CHECK(errors[0].location.file == "dir/s.json");
  CHECK(errors[0].location.json_path == "/specification");
  // The formula ends early: the error is at the string's closing quote.
  const auto [line, column] = position_of(text, "(a,1)}\"");
  CHECK(errors[0].location.line == line);
  CHECK(errors[0].location.column == column + 6);
  // The context shows the formula with a caret below the problem.
  CHECK(errors[0].context ==
        "F[0,4] T(1, goal, {(a,1)}\n" + std::string(25, ' ') + "^");
  CHECK(errors[0].to_string().rfind("dir/s.json:" + std::to_string(line) + ":",
                                    0) == 0);
}

TEST_CASE("formula positions point into the file, escapes as written",
          "[scenario]") {
  // The specification on line 3, after escapes that decode to fewer bytes
  // than they are written with: a backslash-u escape of 'g', a tab and a
  // newline.
  const std::string spec =
      R"S("F[0,4]\tT(1, \u0067oal, {(a,1)}) &&\n F[0,2] T(0, gaol, {(a,1)})")S";
  Json doc = base();
  doc.erase("specification");
  std::string text = doc.dump();
  text.insert(text.size() - 1, ",\n\n  \"specification\": " + spec + "\n");
  const auto errors = errors_of_text(text);
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "scenario.unknown_label");
  const auto [line, column] = position_of(text, "T(0, gaol");
  CHECK(line == 3);
  CHECK(errors[0].location.line == 3);
  CHECK(errors[0].location.column == column);
  // A key given twice: the position of the value the parser keeps.
  Json twice = base();
  std::string two = twice.dump();
  two.insert(two.size() - 1,
             R"S(, "specification": "F[0,4] T(1, gaol, {(a,1)})")S");
  const auto again = errors_of_text(two);
  REQUIRE(again.size() == 2);  // the duplicate key and the unknown label
  CHECK(again[1].id == "scenario.unknown_label");
  CHECK(again[1].location.column == position_of(two, "T(1, gaol").second);
}

TEST_CASE("duplicate states, resources, classes and edges", "[scenario]") {
  Json doc = base();
  doc["environment"]["states"][1]["id"] = "q1";
  doc.erase("truth");
  doc["robots"] = Json::array();
  auto errors = errors_of(doc);
  REQUIRE(errors.size() >= 1);
  CHECK(errors[0].id == "scenario.duplicate_state");
  CHECK(errors[0].location.json_path == "/environment/states/1/id");
  CHECK(errors[0].message ==
        "duplicate state 'q1' (first at /environment/states/0/id)");

  doc = base();
  doc["resources"][1]["name"] = "h1";
  doc.erase("truth");
  doc["classes"][1].erase("capacity");
  doc["classes"][1]["capacity"] = 1;
  doc["classes"][1].erase("sensor");
  check_single(errors_of(doc), "scenario.duplicate_resource",
               "/resources/1/name",
               "duplicate resource 'h1' (first at /resources/0/name)");

  doc = base();
  doc["classes"].push_back(doc["classes"][0]);
  check_single(errors_of(doc), "scenario.duplicate_class", "/classes/2/name",
               "duplicate class 'a' (first at /classes/0/name)");

  doc = base();
  doc["environment"]["edges"].push_back(
      {{"from", "q1"}, {"to", "q2"}, {"weight", 2}});
  check_single(errors_of(doc), "scenario.duplicate_edge",
               "/environment/edges/6",
               "duplicate edge 'q1' -> 'q2' (first at /environment/edges/1)");

  doc = base();
  doc["classes"][0]["capabilities"] = {"a", "a"};
  check_single(errors_of(doc), "scenario.duplicate_capability",
               "/classes/0/capabilities/1",
               "duplicate capability 'a' (first at /classes/0/capabilities/0)");
}

TEST_CASE("edge weights", "[scenario]") {
  Json doc = base();
  doc["environment"]["edges"][1]["weight"] = 0;
  check_single(errors_of(doc), "scenario.weight", "/environment/edges/1/weight",
               "expected an integer weight >= 1, got 0");
  doc["environment"]["edges"][1]["weight"] = 1.5;
  check_single(errors_of(doc), "scenario.weight", "/environment/edges/1/weight",
               "expected an integer weight >= 1, got 1.5");
  doc["environment"]["edges"][1]["weight"] = 3.0;  // integral: accepted
  CHECK(parse(doc).env.edge(1).weight == 3);
  doc = base();
  doc["environment"]["edges"][5]["weight"] = 2;
  check_single(errors_of(doc), "scenario.self_loop",
               "/environment/edges/5/weight",
               "a self-loop (waiting at 'q12') must have weight 1, got 2");
}

TEST_CASE("truth amounts", "[scenario]") {
  Json doc = base();
  doc["truth"]["h1"]["q1"] = -1;
  check_single(errors_of(doc), "scenario.truth_amount", "/truth/h1/q1",
               "expected an amount >= 0, got -1");
  doc = base();
  doc["truth"]["box"]["q1"] = 1.5;
  check_single(
      errors_of(doc), "scenario.truth_amount", "/truth/box/q1",
      "resource 'box' is indivisible: expected a whole amount, got 1.5");
  doc = base();
  doc["truth"]["box"]["q1"] = -2;
  check_single(errors_of(doc), "scenario.truth_amount", "/truth/box/q1",
               "expected an amount >= 0, got -2");
  doc = base();
  doc["truth"]["h1"]["q1"] = 1.5;  // divisible: fine
  CHECK(parse(doc).truth(0, 0) == 1.5);
}

TEST_CASE("sensors, capacities and settings out of range", "[scenario]") {
  Json doc = base();
  doc["classes"][1]["sensor"]["sigma"]["h1"] = -0.5;
  check_single(errors_of(doc), "scenario.range", "/classes/1/sensor/sigma/h1",
               "expected a number >= 0, got -0.5");
  doc = base();
  doc["classes"][0]["capacity"] = -1;
  check_single(errors_of(doc), "scenario.range", "/classes/0/capacity",
               "expected a number >= 0, got -1");
  doc = base();
  doc["classes"][1]["capacity"]["box"] = -1;
  check_single(errors_of(doc), "scenario.range", "/classes/1/capacity/box",
               "expected a number >= 0, got -1");
  doc = base();
  doc["classes"][1]["sensor"]["radius"] = -1;
  check_single(errors_of(doc), "scenario.range", "/classes/1/sensor/radius",
               "expected an integer >= 0, got -1");
  doc = base();
  doc["loop"] = {{"decay", 1.5}};
  check_single(errors_of(doc), "scenario.range", "/loop/decay",
               "expected a number between 0 and 1, got 1.5");
  doc = base();
  doc["belief"] = {{"prior_variance", 0}};
  check_single(errors_of(doc), "scenario.range", "/belief/prior_variance",
               "expected a number > 0, got 0");
  doc = base();
  doc["belief"] = {{"weights", {{"h1", 0}, {"box", 0}}}};
  check_single(errors_of(doc), "scenario.range", "/belief/weights",
               "expected at least one positive weight");
  doc = base();
  doc["solver"] = {{"threads", 0}};
  check_single(errors_of(doc), "scenario.range", "/solver/threads",
               "expected an integer between 1 and 1024, got 0");
}

TEST_CASE("robot counts and starts", "[scenario]") {
  Json doc = base();
  doc["robots"][0]["count"] = 0;
  check_single(errors_of(doc), "scenario.count", "/robots/0/count",
               "expected an integer count between 1 and 100000, got 0");
  doc["robots"][0]["count"] = 2.5;
  check_single(errors_of(doc), "scenario.count", "/robots/0/count",
               "expected an integer count between 1 and 100000, got 2.5");
  doc = base();
  doc["environment"]["states"].push_back({{"id", "q7"}});
  doc["robots"][1]["start"] = "q7";
  check_single(errors_of(doc), "scenario.stuck_start", "/robots/1/start",
               "state 'q7' has no outgoing edge (not even a self-loop), so a "
               "robot cannot start there");
}

TEST_CASE("grid sizes and cells", "[scenario]") {
  Json doc = base();
  doc.erase("truth");
  for (auto& robot : doc["robots"]) robot["start"] = "r0c0";
  doc["environment"] = {{"grid", {{"rows", 0}, {"cols", 2}}}};
  check_single(errors_of(doc), "scenario.grid_size", "/environment/grid/rows",
               "expected an integer between 1 and 1000000, got 0");
  doc["environment"] = {{"grid", {{"rows", 2000}, {"cols", 2000}}}};
  check_single(errors_of(doc), "scenario.grid_size", "/environment/grid",
               "a grid has at most 1000000 cells, got 2000 x 2000");
  doc["environment"] = Json::parse(
      R"J({"grid": {"rows": 2, "cols": 3, "blocked": [[2, 0], [1, 1]],
                   "labels": {"goal": [[1, 1], [0, 3], [1, 2]]}}})J");
  auto errors = errors_of(doc);
  REQUIRE(errors.size() == 3);
  CHECK(errors[0].id == "scenario.grid_cell");
  CHECK(errors[0].location.json_path == "/environment/grid/blocked/0");
  CHECK(errors[0].message ==
        "cell [2,0] is outside the 2 x 3 grid (rows 0..1, columns 0..2)");
  CHECK(errors[1].id == "scenario.grid_cell");
  CHECK(errors[1].location.json_path == "/environment/grid/labels/goal/0");
  CHECK(errors[1].message ==
        "cell [1,1] is blocked, so it is not a state and cannot carry a label");
  CHECK(errors[2].location.json_path == "/environment/grid/labels/goal/1");
  doc["environment"]["grid"] = {
      {"rows", 2}, {"cols", 2}, {"blocked", {{0, "x"}}}};
  check_single(errors_of(doc), "scenario.type", "/environment/grid/blocked/0",
               "expected a cell [row, column] of integers, got an array");
}

TEST_CASE("exactly one kind of environment", "[scenario]") {
  Json doc = base();
  doc["environment"]["grid"] = {{"rows", 1}, {"cols", 1}};
  check_single(
      errors_of(doc), "scenario.environment", "/environment",
      "expected exactly one of 'states' with 'edges', 'lomap' or 'grid'");
  doc["environment"] = Json::object();
  check_single(
      errors_of(doc), "scenario.environment", "/environment",
      "expected exactly one of 'states' with 'edges', 'lomap' or 'grid'");
}

TEST_CASE("LOMAP environments resolve relative to the scenario file",
          "[scenario]") {
  Json doc = base();
  doc.erase("truth");
  doc["environment"] = {{"lomap", "missing.yaml"}};
  check_single(
      errors_of(doc), "io.read", "/environment/lomap",
      "cannot read LOMAP file 'missing.yaml' (looked for dir/missing.yaml)");
  // The examples directory holds the planetary file.
  doc["environment"] = {{"lomap", "planetary-10x15.yaml"}};
  for (auto& robot : doc["robots"]) robot["start"] = "q1";
  doc["specification"] = "F[0,4] T(1, red, {(a,1)})";
  Scenario s = parse_scenario(doc.dump(), example("inline.json"));
  CHECK(s.env.num_states() == 97);
}

TEST_CASE("several problems are reported at once", "[scenario]") {
  Json doc = base();
  doc["environment"]["edges"][0]["weight"] = 0;
  doc["classes"][0]["capacity"] = "lots";
  doc["robots"][1]["count"] = -1;
  doc["robots"][2]["start"] = "q21";
  doc["truth"]["h1"]["q2"] = -3;
  doc["specification"] = "F[0,4] T(1, nowhere, {(a,1)})";
  doc["solver"] = {{"mip_gap", -1}, {"threds", 2}};
  auto errors = errors_of(doc);
  std::vector<std::string> where;
  for (const auto& e : errors)
    where.push_back(e.id + " " + e.location.json_path);
  // A bad edge weight or capacity does not hide references to the states
  // and classes, but the labels of a broken environment are not checked.
  CHECK(where ==
        std::vector<std::string>{"scenario.weight /environment/edges/0/weight",
                                 "scenario.type /classes/0/capacity",
                                 "scenario.count /robots/1/count",
                                 "scenario.unknown_state /robots/2/start",
                                 "scenario.truth_amount /truth/h1/q2",
                                 "scenario.unknown_key /solver/threds",
                                 "scenario.range /solver/mip_gap"});
  // what() lists them one per line.
  CHECK_THROWS_WITH(
      parse(doc),
      Catch::StartsWith("dir/s.json /environment/edges/0/weight: ") &&
          Catch::Contains(
              "\ndir/s.json /robots/2/start: unknown state 'q21'") &&
          Catch::EndsWith("/solver/mip_gap: expected a number >= 0, got -1 "
                          "[scenario.range]"));
}

TEST_CASE("a missing scenario file", "[scenario]") {
  try {
    load_scenario("no/such/scenario.json");
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.id() == "io.read");
    CHECK(e.diagnostics()[0].location.file == "no/such/scenario.json");
  }
}

TEST_CASE("make_scenario validates like the reader", "[scenario]") {
  Environment env(
      {{"q1", {}, Point{0, 0}, {}}, {"q2", {"goal"}, std::nullopt, {}}},
      {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}});
  std::vector<Resource> resources = {{"h1", true}, {"box", false}};
  RobotClass a{"a", {"a"}, Capacity{true, 4, {}}, Sensor{}};
  RobotClass b{"b", {"b"}, Capacity{false, 0, {1, 2}}, Sensor{{0.5, 0.25}, 1}};
  std::vector<Robot> robots = {{"", 0, 0}, {"", 1, 1}, {"a.2", 0, 1}};
  Eigen::MatrixXd truth = Eigen::MatrixXd::Zero(2, 2);
  truth(1, 1) = 2;
  Scenario s = make_scenario("made", env, resources, {a, b}, robots, truth,
                             "F[0,3] T(0, goal, {(a,1)}, {(box,2)})");
  CHECK(s.name == "made");
  CHECK(s.file.empty());
  CHECK(s.horizon == 3);
  REQUIRE(s.robots.size() == 3);
  CHECK(s.robots[0].id == "a.1");
  CHECK(s.robots[1].id == "b.1");
  CHECK(s.robots[2].id == "a.2");
  CHECK(s.robots[2].start == 1);
  CHECK(s.classes[0].sensor.sigma == std::vector<double>{0, 0});
  CHECK(s.classes[1].sensor.sigma == std::vector<double>{0.5, 0.25});
  CHECK(s.classes[1].capacity.per_resource == std::vector<double>{1, 2});
  CHECK(s.env.state(0).xy);
  CHECK(s.truth == truth);
  CHECK(make_scenario("empty", env, resources, {a, b}, robots,
                      Eigen::MatrixXd(), "F[0,1] T(0, goal, {(a,1)})")
            .truth == Eigen::MatrixXd::Zero(2, 2));

  truth(1, 0) = 0.5;  // indivisible
  a.sensor.sigma = {-1, 0};
  try {
    make_scenario("bad", env, resources, {a, b}, robots, truth,
                  "F[0,3] T(0, nowhere, {(a,1)})");
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    std::vector<std::string> where;
    for (const auto& d : e.diagnostics())
      where.push_back(d.id + " " + d.location.json_path);
    CHECK(where ==
          std::vector<std::string>{"scenario.range /classes/0/sensor/sigma/h1",
                                   "scenario.truth_amount /truth/box/q1",
                                   "scenario.unknown_label /specification"});
  }
}

TEST_CASE("the planetary example is the paper's case study", "[scenario]") {
  Scenario s = load_scenario(example("planetary.json"));
  CHECK(s.name == "planetary");
  CHECK(s.env.num_states() == 97);
  CHECK(s.env.num_edges() == 204);
  CHECK(s.horizon == 32);
  REQUIRE(s.num_resources() == 2);
  CHECK(s.resources[0].name == "h1");
  CHECK(s.resources[1].divisible);
  REQUIRE(s.num_classes() == 3);
  for (const auto& g : s.classes) {
    CHECK(g.capacity.uniform);
    CHECK(g.capacity.total == 50);
    CHECK(g.capabilities == std::vector<std::string>{g.name});
  }
  CHECK(s.classes[0].sensor.sigma == std::vector<double>{1.5, 1.5});
  CHECK(s.classes[1].sensor.sigma == std::vector<double>{2.4, 2.4});
  CHECK(s.classes[1].sensor.radius == 1);
  CHECK(s.classes[2].sensor.radius == 0);
  REQUIRE(s.robots.size() == 9);
  CHECK(s.robots[0].id == "a.1");
  CHECK(s.robots[5].id == "b.3");
  CHECK(s.robots[8].id == "c.3");
  CHECK(s.robots[0].start == s.env.find_state("q1"));
  CHECK(s.robots[3].start == s.env.find_state("q136"));
  CHECK(s.robots[6].start == s.env.find_state("q15"));
  CHECK(s.truth.row(0).sum() == 50);
  CHECK(s.truth.row(1).sum() == 50);
  CHECK(s.truth(0, s.env.find_state("q73")) == 15);
  CHECK(s.truth(1, s.env.find_state("q73")) == 5);
  CHECK(s.truth(1, s.env.find_state("q80")) == 15);
  CHECK(tasks(s.formula).size() == 3);
  CHECK(s.belief.prior_variance == 3.0);
  CHECK(s.loop.decay == 0.8);
  CHECK(s.loop.seed == 1);
  CHECK(s.solver.mip_gap == 0.001);
}

TEST_CASE("the other examples load", "[scenario]") {
  Scenario grid = load_scenario(example("scalability-5x5-m1.json"));
  CHECK(grid.env.num_states() == 25);
  CHECK(grid.env.num_edges() == 25 + 2 * 40);
  CHECK(grid.horizon == 16);
  CHECK(grid.env.states_with_label("BottomRight") ==
        std::vector<int>{grid.env.find_state("r0c4")});
  CHECK(grid.env.states_with_label("TopRight") ==
        std::vector<int>{grid.env.find_state("r4c4")});
  CHECK(grid.robots[1].start == grid.env.find_state("r4c0"));
  CHECK(grid.robots[2].start == grid.env.find_state("r2c0"));
  CHECK(grid.truth.row(0).sum() == 15);
  CHECK(grid.truth.row(1).sum() == 15);
  CHECK(grid.truth(0, grid.env.find_state("r1c3")) == 8);
  CHECK(grid.classes[1].sensor.sigma == std::vector<double>{0.8, 0.8});

  Scenario line = load_scenario(example("tiny-line.json"));
  CHECK(line.env.num_states() == 3);
  CHECK(line.horizon == 5);
  CHECK(line.num_resources() == 0);
  CHECK(line.robots.size() == 1);

  Scenario carry = load_scenario(example("tiny-carry.json"));
  CHECK(carry.horizon <= 6);
  REQUIRE(carry.num_resources() == 2);
  CHECK_FALSE(carry.resources[0].divisible);
  CHECK_FALSE(carry.classes[0].capacity.uniform);
  CHECK(carry.classes[0].capacity.of(0) == 2);
  CHECK(carry.classes[1].capacity.of(0) == 0);
  CHECK(carry.num_classes() == 2);
}

TEST_CASE("whole_unit_credit: the largest credit consuming whole units",
          "[scenario]") {
  const Scenario sc = parse_scenario(
      R"json({"name": "units", "environment": {"states": [{"id": "a",
          "labels": ["site"]}], "edges": [{"from": "a", "to": "a",
          "weight": 1}]},
          "resources": [{"name": "crate", "divisible": false},
                        {"name": "box", "divisible": false},
                        {"name": "fuel", "divisible": true}],
          "classes": [{"name": "A", "capabilities": ["x"], "capacity": 1}],
          "robots": [{"class": "A", "start": "a"}],
          "specification": "T(0, site, {(x,1)}, {(crate,3)}) && T(0, site, {(x,1)}, {(crate,2),(box,3)}) && T(0, site, {(x,1)}, {(crate,1.5),(fuel,2)}) && T(0, site, {(x,1)}, {(fuel,2)})"})json",
      "units.json");
  const std::vector<const Task*> t = tasks(sc.formula);
  CHECK(whole_unit_credit(sc, *t[0], 0.5) == Approx(1.0 / 3));
  CHECK(whole_unit_credit(sc, *t[0], 0.7) == Approx(2.0 / 3));
  CHECK(whole_unit_credit(sc, *t[0], 2.0 / 3) == Approx(2.0 / 3));
  CHECK(whole_unit_credit(sc, *t[0], 1.0) == 1.0);
  CHECK(whole_unit_credit(sc, *t[0], 0.2) == 0.0);
  CHECK(whole_unit_credit(sc, *t[0], -0.1) == 0.0);
  // 2 crates and 3 boxes: 2c and 3c whole only at 0 and 1.
  CHECK(whole_unit_credit(sc, *t[1], 0.9) == 0.0);
  CHECK(whole_unit_credit(sc, *t[1], 1.0) == 1.0);
  // 1.5 crates: 1.5 c whole at 0 and 2/3; fuel is divisible.
  CHECK(whole_unit_credit(sc, *t[2], 0.9) == Approx(2.0 / 3));
  CHECK(whole_unit_credit(sc, *t[3], 0.37) == 0.37);
}

// --- dynamics ---
TEST_CASE("dynamics: defaults and a full section", "[scenario][dynamics]") {
  const Scenario plain = parse(base());
  CHECK(plain.dynamics.reset);
  CHECK(plain.dynamics.production.size() == 0);
  CHECK(plain.dynamics.process_variance.empty());
  CHECK_FALSE(plain.dynamics.given());
  Json doc = base();
  doc["dynamics"] = Json::parse(R"J({"reset": false,
      "production": {"h1": {"q2": 0.5, "q1": 0}, "box": {"q12": 2}},
      "process_variance": {"h1": 0.05}})J");
  const Scenario sc = parse(doc);
  CHECK_FALSE(sc.dynamics.reset);
  REQUIRE(sc.dynamics.production.rows() == 2);
  REQUIRE(sc.dynamics.production.cols() == 3);
  CHECK(sc.dynamics.production(0, 1) == 0.5);
  CHECK(sc.dynamics.production(1, 2) == 2);
  CHECK(sc.dynamics.production.sum() == 2.5);
  CHECK(sc.dynamics.process_variance == std::vector<double>{0.05, 0});
  CHECK(sc.dynamics.given());
  doc["dynamics"] = {{"process_variance", 0.1}};  // one number: every resource
  const Scenario uniform = parse(doc);
  CHECK(uniform.dynamics.reset);
  CHECK(uniform.dynamics.process_variance == std::vector<double>{0.1, 0.1});
  CHECK(uniform.dynamics.given());
  doc["dynamics"] = {{"reset", false}};
  CHECK(parse(doc).dynamics.given());
}

TEST_CASE("dynamics: bad values are located errors", "[scenario][dynamics]") {
  auto with = [](const char* dynamics) {
    Json doc = base();
    doc["dynamics"] = Json::parse(dynamics);
    return errors_of(doc);
  };
  check_single(with(R"({"reset": false, "production": {"h1": {"q2": -1}}})"),
               "scenario.production", "/dynamics/production/h1/q2",
               "expected an amount >= 0 per iteration, got -1");
  check_single(
      with(R"({"reset": false, "production": {"box": {"q2": 0.5}}})"),
      "scenario.production", "/dynamics/production/box/q2",
      "resource 'box' is indivisible: expected a whole amount per iteration, "
      "got 0.5");
  check_single(with(R"({"reset": false, "production": {"h2": {"q2": 1}}})"),
               "scenario.unknown_resource", "/dynamics/production/h2",
               "unknown resource 'h2'; did you mean 'h1'?");
  check_single(with(R"({"reset": false, "production": {"h1": {"q3": 1}}})"),
               "scenario.unknown_state", "/dynamics/production/h1/q3",
               "unknown state 'q3'; did you mean 'q1'?");
  check_single(with(R"({"production": {"h1": {"q2": 1}}})"),
               "scenario.dynamics", "/dynamics/production",
               "production needs \"reset\": false (with reset the truth "
               "starts afresh every iteration)");
  check_single(with(R"({"reset": false, "production": [1]})"), "scenario.type",
               "/dynamics/production", "expected an object, got an array");
  check_single(with(R"({"reset": false, "production": {"h1": 2}})"),
               "scenario.type", "/dynamics/production/h1",
               "expected an object {state: amount}, got a number 2");
  // Production 0 with reset is harmless: nothing is produced.
  Json doc = base();
  doc["dynamics"] = Json::parse(R"({"production": {"h1": {"q2": 0}}})");
  CHECK_FALSE(parse(doc).dynamics.given());

  auto pv = with(R"({"process_variance": {"h1": -0.5}})");
  REQUIRE(pv.size() == 1);
  CHECK(pv[0].id == "scenario.range");
  CHECK(pv[0].location.json_path == "/dynamics/process_variance/h1");
  pv = with(R"({"process_variance": -1})");
  REQUIRE(pv.size() == 1);
  CHECK(pv[0].id == "scenario.range");
  CHECK(pv[0].location.json_path == "/dynamics/process_variance");
  pv = with(R"({"process_variance": {"h3": 1}})");
  REQUIRE(pv.size() == 1);
  CHECK(pv[0].id == "scenario.unknown_resource");
  CHECK(pv[0].message == "unknown resource 'h3'; did you mean 'h1'?");
  pv = with(R"({"process_variance": "much"})");
  REQUIRE(pv.size() == 1);
  CHECK(pv[0].id == "scenario.type");
  pv = with(R"({"reset": "no"})");
  REQUIRE(pv.size() == 1);
  CHECK(pv[0].id == "scenario.type");
  CHECK(pv[0].location.json_path == "/dynamics/reset");
  pv = with(R"({"rest": false})");
  REQUIRE(pv.size() == 1);
  CHECK(pv[0].id == "scenario.unknown_key");
  CHECK(pv[0].message == "unknown key 'rest'; did you mean 'reset'?");
  pv = with(R"({"process_variance": {"h1": 2e9}})");
  REQUIRE(pv.size() == 1);
  CHECK(pv[0].id == "limit.number");
  // A huge number no double holds, and the JSON spelling of nan, are refused
  // by the reader before the section is read.
  Json ok = base();
  std::string text = ok.dump();
  text.insert(text.size() - 1,
              R"(,"dynamics": {"process_variance": {"h1": 1e999}})");
  auto huge = errors_of_text(text);
  REQUIRE(huge.size() == 1);
  CHECK(huge[0].id == "limit.number");
  text = ok.dump();
  text.insert(text.size() - 1,
              R"(,"dynamics": {"process_variance": {"h1": NaN}})");
  auto nan = errors_of_text(text);
  REQUIRE(nan.size() == 1);
  CHECK(nan[0].id == "scenario.json_syntax");
  // Every problem at once.
  auto many = with(
      R"({"reset": false, "production": {"h1": {"q2": -1, "q9": 1}},
          "process_variance": {"box": -1}})");
  CHECK(many.size() == 3);
}
// --- end dynamics ---

// ---- exchange states ---------------------------------------------

TEST_CASE("exchange: states and labels designate their union",
          "[scenario][exchange]") {
  Scenario all = parse(base());
  CHECK_FALSE(all.exchange_restricted());
  for (int q = 0; q < 3; ++q) CHECK(all.exchanges_at(q));
  Json doc = base();
  doc["exchange"] = Json::parse(R"({"states": ["q2"], "labels": ["goal"]})");
  Scenario s = parse(doc);
  CHECK(s.exchange_restricted());
  CHECK_FALSE(s.exchanges_at(0));
  CHECK(s.exchanges_at(1));
  CHECK(s.exchanges_at(2));
  doc["exchange"] = Json::parse(R"({"labels": ["home"]})");
  s = parse(doc);
  CHECK(s.exchanges_at(0));
  CHECK_FALSE(s.exchanges_at(1));
  CHECK(s.exchanges_at(2));
  // Naming a state twice, or by name and by label, is the same.
  doc["exchange"] = Json::parse(R"({"states": ["q1", "q1"], "labels": []})");
  s = parse(doc);
  CHECK(s.exchanges_at(0));
  CHECK_FALSE(s.exchanges_at(1));
  CHECK_FALSE(s.exchanges_at(2));
}

TEST_CASE("exchange: unknown names and an empty object are located errors",
          "[scenario][exchange]") {
  Json doc = base();
  doc["exchange"] = Json::parse(R"({"states": ["q1", "q122"]})");
  check_single(errors_of(doc), "scenario.unknown_state", "/exchange/states/1",
               "unknown state 'q122'; did you mean 'q12'?");
  doc["exchange"] = Json::parse(R"({"labels": ["gaol"]})");
  check_single(errors_of(doc), "scenario.unknown_label", "/exchange/labels/0",
               "label 'gaol' is carried by no state; did you mean 'goal'?");
  doc["exchange"] = Json::parse(R"({"state": ["q1"]})");
  check_single(errors_of(doc), "scenario.unknown_key", "/exchange/state",
               "unknown key 'state'; did you mean 'states'?");
  for (const char* empty :
       {"{}", R"({"states": []})", R"({"states": [], "labels": []})"}) {
    INFO(empty);
    doc["exchange"] = Json::parse(empty);
    const auto errors = errors_of(doc);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].id == "scenario.exchange_empty");
    CHECK(errors[0].location.json_path == "/exchange");
  }
  doc["exchange"] = Json::parse(R"({"states": "q1"})");
  REQUIRE(errors_of(doc).size() == 1);
  CHECK(errors_of(doc)[0].id == "scenario.type");
  CHECK(errors_of(doc)[0].location.json_path == "/exchange/states");
  doc["exchange"] = Json::parse(R"({"labels": [3]})");
  CHECK(errors_of(doc).at(0).location.json_path == "/exchange/labels/0");
}

TEST_CASE("exchange: the key does not hide other errors",
          "[scenario][exchange]") {
  Json doc = base();
  doc["exchange"] = Json::parse(R"({"states": ["q9"]})");
  doc["robots"][0]["class"] = "c";
  const auto errors = errors_of(doc);
  CHECK(errors.size() == 2);
}
// ---- end exchange states ----------------------------------------------------

TEST_CASE("robots whose start has no walk that is at a state at K",
          "[scenario]") {
  // Without q2 -> q12, a robot at q2 (no self-loop) leaves only along
  // q2 -> q1 (weight 2): it is on the edge at step 1 and at q1 from step 2.
  Json doc = base();
  auto& edges = doc["environment"]["edges"];
  for (size_t i = 0; i < edges.size(); ++i)
    if (edges[i]["from"] == "q2" && edges[i]["to"] == "q12") {
      edges.erase(i);
      break;
    }
  doc["specification"] = "F[0,1] T(0, goal, {(a,1)})";
  const Scenario k1 = parse(doc);
  REQUIRE(k1.horizon == 1);
  // a.1, a.2 at q1, b.1 at q2, a.3 at q12: only b.1.
  CHECK(robots_without_walk(k1) == std::vector<int>{2});
  doc["specification"] = "F[0,2] T(0, goal, {(a,1)})";
  CHECK(robots_without_walk(parse(doc)).empty());
  CHECK(robots_without_walk(parse(base())).empty());
}
