#include <catch2/catch.hpp>
#include <limits>
#include <optional>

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
