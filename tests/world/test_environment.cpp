#include <catch2/catch.hpp>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "catlas/environment.hpp"

using namespace catlas;

TEST_CASE("shortest times and hop neighbourhoods", "[environment]") {
  // q0 -> q1 (w2) -> q2 (w1); q2 -> q0 (w5)
  Environment env({{"q0", {}, {}, {}},
                   {"q1", {"red"}, {}, {}},
                   {"q2", {}, {}, {}},
                   {"q3", {}, {}, {}}},
                  {{0, 1, 2}, {1, 2, 1}, {2, 0, 5}, {0, 0, 1}});
  auto d = shortest_times(env, {0});
  CHECK(d == std::vector<int>{0, 2, 3, -1});
  CHECK(env.self_loop(0) == 3);
  CHECK(env.self_loop(1) == -1);
  CHECK(env.find_edge(1, 2) == 1);
  CHECK(env.find_edge(2, 1) == -1);
  CHECK(env.states_with_label("red") == std::vector<int>{1});
  CHECK(states_within_hops(env, 1, 0) == std::vector<int>{1});
  // undirected hops: q1 sees q0 (edge q0->q1) and q2 (edge q1->q2)
  CHECK(states_within_hops(env, 1, 1) == std::vector<int>{0, 1, 2});
}

TEST_CASE("the unreachable travel time survives a sum of two",
          "[environment]") {
  // Evaluated at compile time: an overflow would not compile.
  constexpr long long two = static_cast<long long>(kUnreachable) + kUnreachable;
  STATIC_REQUIRE(two <= std::numeric_limits<int>::max());
  constexpr int sum = kUnreachable + kUnreachable;
  STATIC_REQUIRE(sum > kUnreachable);
  // Far beyond any travel time shortest_times reports on a small map.
  Environment env({{"a", {}, {}, {}}, {"b", {}, {}, {}}}, {{0, 1, 1000}});
  CHECK(shortest_times(env, {0})[1] < kUnreachable);
  CHECK(shortest_times(env, {1})[0] == -1);
}

TEST_CASE("a walk that is at a state at step k", "[environment]") {
  // q0 -> q1 (w2), q1 -> q0 (w3), no self-loops: walks are at a state at
  // steps 0, 2, 5, 7, 10, 12, ... only. With a self-loop at q1 (q2 -> q1
  // and q1's loop, a second graph) every step from 2 on is reachable.
  Environment bare({{"q0", {}, {}, {}}, {"q1", {}, {}, {}}},
                   {{0, 1, 2}, {1, 0, 3}});
  for (int k : {0, 2, 5, 7, 10, 12, 15})
    CHECK(at_a_state_at(bare, 0, k) == std::optional<bool>(true));
  for (int k : {1, 3, 4, 6, 8, 9, 11, 13})
    CHECK(at_a_state_at(bare, 0, k) == std::optional<bool>(false));
  CHECK(at_a_state_at(bare, 1, 3) == std::optional<bool>(true));
  CHECK(at_a_state_at(bare, 1, 2) == std::optional<bool>(false));
  // Too much work to decide: no answer rather than a guess.
  CHECK(at_a_state_at(bare, 0, 1000, 10) == std::nullopt);
  Environment waits({{"q0", {}, {}, {}}, {"q1", {}, {}, {}}},
                    {{0, 1, 2}, {1, 0, 3}, {1, 1, 1}});
  CHECK(at_a_state_at(waits, 0, 1) == std::optional<bool>(false));
  for (int k = 2; k <= 9; ++k)
    CHECK(at_a_state_at(waits, 0, k) == std::optional<bool>(true));
}

TEST_CASE("shortest times to a set of targets follow the edges backwards",
          "[environment]") {
  // q0 -> q1 (w2) -> q2 (w1); q2 -> q0 (w5); q3 isolated.
  Environment env({{"q0", {}, {}, {}},
                   {"q1", {}, {}, {}},
                   {"q2", {}, {}, {}},
                   {"q3", {}, {}, {}}},
                  {{0, 1, 2}, {1, 2, 1}, {2, 0, 5}, {0, 0, 1}});
  CHECK(shortest_times_to(env, {2}) == std::vector<int>{3, 1, 0, -1});
  CHECK(shortest_times_to(env, {0}) == std::vector<int>{0, 6, 5, -1});
  // The nearest of two targets.
  CHECK(shortest_times_to(env, {0, 2}) == std::vector<int>{0, 1, 0, -1});
  CHECK(shortest_times_to(env, {}) == std::vector<int>(4, -1));
  // Against the forward times of every source.
  for (int v = 0; v < env.num_states(); ++v) {
    const std::vector<int> to_v = shortest_times_to(env, {v});
    for (int u = 0; u < env.num_states(); ++u)
      CHECK(to_v[u] == shortest_times(env, {u})[v]);
  }
}

TEST_CASE("shortest path trees: the buckets and the heap give the same tree",
          "[environment]") {
  // Weights up to 64 are searched with buckets, above with a heap; both
  // visit states by (time, index), so they pick the same edge into every
  // state where shortest paths tie. An edge of weight 5000 between two extra
  // states (unreachable from the others) switches to the heap.
  std::mt19937 rng(42);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 30);
    std::vector<State> states;
    for (int q = 0; q < n + 2; ++q)
      states.push_back({"q" + std::to_string(q), {}, {}, {}});
    std::vector<Edge> edges;
    for (int q = 0; q < n; ++q)
      for (int k = static_cast<int>(rng() % 4); k > 0; --k)
        edges.push_back(
            {q, static_cast<int>(rng() % n), 1 + static_cast<int>(rng() % 3)});
    const Environment buckets(states, edges);
    edges.push_back({n, n + 1, 5000});
    const Environment heap(states, edges);
    REQUIRE(buckets.max_weight() <= 3);
    REQUIRE(heap.max_weight() == 5000);
    for (int src = 0; src < n; ++src) {
      const ShortestPathTree a = shortest_path_tree(buckets, {src});
      const ShortestPathTree b = shortest_path_tree(heap, {src});
      CHECK(a.time == b.time);
      CHECK(a.via == b.via);
      CHECK(shortest_times_to(buckets, {src}) ==
            shortest_times_to(heap, {src}));
    }
    const std::vector<int> many = {0, n - 1, 0};  // repeated sources
    CHECK(shortest_path_tree(buckets, many).via ==
          shortest_path_tree(heap, many).via);
  }
}
