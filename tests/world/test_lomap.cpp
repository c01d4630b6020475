#include <catch2/catch.hpp>
#include <map>
#include <string>

#include "catlas/lomap.hpp"

using namespace catlas;

namespace {

const std::string kPlanetary =
    std::string(CATLAS_SOURCE_DIR) + "/examples/planetary-10x15.yaml";

// The diagnostics of parsing `yaml`, which must fail.
std::vector<Diagnostic> lomap_errors(const std::string& yaml) {
  try {
    parse_lomap(yaml, "t.yaml");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  FAIL("expected an InputError");
  return {};
}

int edge_weight(const Environment& env, const std::string& from,
                const std::string& to) {
  int e = env.find_edge(env.find_state(from), env.find_state(to));
  return e < 0 ? -1 : env.edge(e).weight;
}

}  // namespace

TEST_CASE("the planetary case study file", "[lomap]") {
  Environment env = load_lomap(kPlanetary);
  CHECK(env.num_states() == 97);
  // 210 edge lines, 6 of which repeat an earlier edge exactly (multi: false):
  // 204 distinct edges.
  CHECK(env.num_edges() == 204);
  CHECK(env.states_with_label("red") ==
        std::vector<int>{env.find_state("q128")});
  CHECK(env.states_with_label("yellow") ==
        std::vector<int>{env.find_state("q52")});
  CHECK(env.states_with_label("green") ==
        std::vector<int>{env.find_state("q90")});
  CHECK(env.labels() ==
        std::vector<std::string>{"white", "yellow", "green", "red"});

  // States in numeric-suffix order; commented-out cells (q2) are absent.
  CHECK(env.state(0).id == "q1");
  CHECK(env.state(1).id == "q3");
  CHECK(env.state(96).id == "q150");
  CHECK(env.find_state("q128") == 82);
  CHECK(env.find_state("q2") == -1);

  // Geometry: coordinate "(8, 9)" is (column, row); shape kept.
  const State& red = env.state(env.find_state("q128"));
  REQUIRE(red.xy);
  CHECK(red.xy->x == 8);
  CHECK(red.xy->y == 9);
  REQUIRE(red.shape.size() == 4);
  CHECK(red.shape[2].x == 16);
  CHECK(red.shape[2].y == 18);
  CHECK(env.state(0).labels == std::vector<std::string>{"white"});

  // Craters (colour brown) have no edges at all; every other state can wait.
  for (const char* crater : {"q17", "q19", "q20", "q49", "q92", "q134"}) {
    int q = env.find_state(crater);
    REQUIRE(q >= 0);
    CHECK(env.out_edges(q).empty());
    CHECK(env.in_edges(q).empty());
  }
  int isolated = 0;
  for (int q = 0; q < env.num_states(); ++q) {
    if (env.out_edges(q).empty() && env.in_edges(q).empty())
      ++isolated;
    else
      CHECK(env.self_loop(q) >= 0);
  }
  CHECK(isolated == 44);

  std::map<int, int> weights;
  for (const auto& e : env.edges()) ++weights[e.weight];
  CHECK(weights ==
        std::map<int, int>{{1, 155}, {2, 19}, {3, 12}, {4, 16}, {5, 2}});
  CHECK(edge_weight(env, "q1", "q46") == 3);
  CHECK(edge_weight(env, "q90", "q150") == 4);
  CHECK(edge_weight(env, "q87", "q117") == 2);
  CHECK(edge_weight(env, "q117", "q87") == -1);  // the file never gives it
}

TEST_CASE("a YAML syntax error names line and column", "[lomap]") {
  auto errors =
      lomap_errors("!Ts\ngraph:\n  nodes: {q1: {prop: [a, b}\n  edges: []\n");
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "lomap.yaml_syntax");
  CHECK(errors[0].location.file == "t.yaml");
  // At the '}' that should have closed the list: yaml-cpp's 0-based mark
  // (2, 26) printed 1-based.
  CHECK(errors[0].location.line == 3);
  CHECK(errors[0].location.column == 27);
  CHECK(errors[0].to_string().rfind("t.yaml:3:27: invalid YAML: ", 0) == 0);
}

TEST_CASE("small LOMAP files: labels, weights, ordering, merging", "[lomap]") {
  Environment env = parse_lomap(R"(!Ts
directed: true
graph:
  nodes:
    s10:
      prop: !!set {goal: null, lit: null}
      coordinate: (3, 4)
    s2: {prop: [base]}
    s1:
  edges:
  - [s1, s2, {weight: 2, prob: 1}]
  - [s2, s1]
  - [s1, s2, {weight: 2}]
  - [s10, s10, {weight: 1}]
)",
                                "t.yaml");
  REQUIRE(env.num_states() == 3);
  CHECK(env.state(0).id == "s1");  // 1 < 2 < 10, not "s1" < "s10" < "s2"
  CHECK(env.state(1).id == "s2");
  CHECK(env.state(2).id == "s10");
  CHECK(env.state(2).labels == std::vector<std::string>{"goal", "lit"});
  CHECK(env.state(1).labels == std::vector<std::string>{"base"});
  CHECK(env.state(0).labels.empty());
  CHECK_FALSE(env.state(0).xy);
  REQUIRE(env.state(2).xy);
  CHECK(env.state(2).xy->x == 3);
  CHECK(env.state(2).xy->y == 4);
  REQUIRE(env.num_edges() == 3);  // the repeated s1 -> s2 is one edge
  CHECK(edge_weight(env, "s1", "s2") == 2);
  CHECK(edge_weight(env, "s2", "s1") == 1);  // no attributes: weight 1
  CHECK(env.self_loop(2) >= 0);
}

TEST_CASE("ids without a numeric suffix sort by name", "[lomap]") {
  Environment env = parse_lomap(
      "graph:\n  nodes: {beta: , alpha: , q3: }\n  edges: []\n", "t.yaml");
  REQUIRE(env.num_states() == 3);
  CHECK(env.state(0).id == "alpha");
  CHECK(env.state(1).id == "beta");
  CHECK(env.state(2).id == "q3");
}

TEST_CASE("undirected LOMAP graphs get both directions", "[lomap]") {
  Environment env = parse_lomap(
      "directed: false\ngraph:\n  nodes: {a1: , a2: }\n  edges:\n"
      "  - [a1, a2, {weight: 3}]\n  - [a1, a1]\n",
      "t.yaml");
  CHECK(env.num_edges() == 3);
  CHECK(edge_weight(env, "a1", "a2") == 3);
  CHECK(edge_weight(env, "a2", "a1") == 3);
}

TEST_CASE("missing graph or nodes", "[lomap]") {
  auto no_graph = lomap_errors("!Ts\nname: x\n");
  REQUIRE(no_graph.size() == 1);
  CHECK(no_graph[0].id == "lomap.missing_key");
  CHECK(no_graph[0].message == "the document has no 'graph'");
  CHECK(no_graph[0].location.line == 1);

  auto no_nodes = lomap_errors("graph:\n  edges: []\n");
  REQUIRE(no_nodes.size() == 1);
  CHECK(no_nodes[0].id == "lomap.missing_key");
  CHECK(no_nodes[0].message == "'graph' has no 'nodes'");
  CHECK(no_nodes[0].location.line == 2);
  CHECK(no_nodes[0].location.column == 3);

  auto not_a_map = lomap_errors("graph:\n  nodes: [q1]\n  edges: []\n");
  REQUIRE(not_a_map.size() == 1);
  CHECK(not_a_map[0].id == "lomap.type");
  CHECK(not_a_map[0].location.line == 2);
  CHECK(not_a_map[0].location.column == 10);
}

TEST_CASE("bad edges are all reported with line and column", "[lomap]") {
  auto errors = lomap_errors(R"(graph:
  nodes: {q1: , q3: }
  edges:
  - [q1, q2, {weight: 1}]
  - [q1, q3, {weight: 0}]
  - [q3, q1, {weight: 1.5}]
  - [q3, q3, {weight: 2}]
  - [q1, q1, {weight: one}]
  - [q1]
  - [q3, q1, {weight: 1}]
  - [q3, q1, {weight: 4}]
)");
  REQUIRE(errors.size() == 7);
  CHECK(errors[0].id == "lomap.unknown_node");
  CHECK(errors[0].message ==
        "edge names unknown node 'q2' (not in graph.nodes)");
  CHECK(errors[0].location.line == 4);
  CHECK(errors[0].location.column == 10);
  CHECK(errors[1].id == "lomap.weight");
  CHECK(errors[1].message == "expected an integer weight >= 1, got '0'");
  CHECK(errors[1].location.line == 5);
  CHECK(errors[1].location.column == 23);
  CHECK(errors[2].id == "lomap.weight");
  CHECK(errors[2].location.line == 6);
  CHECK(errors[3].id == "lomap.self_loop");
  CHECK(errors[3].message ==
        "a self-loop (waiting at 'q3') must have weight 1, got 2");
  CHECK(errors[3].location.line == 7);
  CHECK(errors[4].id == "lomap.weight");
  CHECK(errors[4].message == "expected an integer weight >= 1, got 'one'");
  CHECK(errors[5].id == "lomap.edge");
  CHECK(errors[5].location.line == 9);
  CHECK(errors[6].id == "lomap.duplicate_edge");
  CHECK(errors[6].message ==
        "edge 'q3' -> 'q1' is given again with weight 4 (weight 1 at line 10)");
  CHECK(errors[6].location.line == 11);
}

TEST_CASE("bad node attributes", "[lomap]") {
  auto errors = lomap_errors(R"(graph:
  nodes:
    q1: {prop: red, coordinate: (1 2)}
    q2: {shape: [[0, 0], [1]]}
    q1: {}
  edges: []
)");
  REQUIRE(errors.size() == 4);
  CHECK(errors[0].id == "lomap.prop");
  CHECK(errors[0].location.line == 3);
  CHECK(errors[0].location.column == 16);
  CHECK(errors[1].id == "lomap.coordinate");
  CHECK(errors[1].message ==
        "node 'q1': expected a coordinate \"(column, row)\", got '(1 2)'");
  CHECK(errors[2].id == "lomap.shape");
  CHECK(errors[2].location.line == 4);
  CHECK(errors[3].id == "lomap.duplicate_node");
  CHECK(errors[3].location.line == 5);
}

TEST_CASE("an unreadable LOMAP file", "[lomap]") {
  try {
    load_lomap("/nonexistent/dir/x.yaml");
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.id() == "io.read");
    CHECK(e.diagnostics()[0].location.file == "/nonexistent/dir/x.yaml");
  }
}
