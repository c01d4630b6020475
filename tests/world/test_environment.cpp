#include <catch2/catch.hpp>
#include <limits>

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
