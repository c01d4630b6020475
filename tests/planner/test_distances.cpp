// The exploration searches' distances: the table and the rows and columns on
// demand give the same times, and shortest paths, within the cache's bound.
#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

#include "catlas/environment.hpp"
#include "planner/explore/distances.hpp"

using namespace catlas;
using namespace catlas::detail;

namespace {

/// A random directed graph of n states: each state gets up to three edges
/// out (weights 1-4) and, with probability 1/2, a self-loop; some pairs
/// cannot be reached.
Environment random_graph(int n, std::mt19937& rng) {
  std::vector<State> states;
  for (int q = 0; q < n; ++q)
    states.push_back({"q" + std::to_string(q), {}, {}, {}});
  std::vector<Edge> edges;
  std::uniform_int_distribution<int> to(0, n - 1), weight(1, 4), out(0, 3);
  for (int q = 0; q < n; ++q) {
    if (rng() % 2) edges.push_back({q, q, 1});
    for (int k = out(rng); k > 0; --k) {
      const int v = to(rng);
      if (v != q) edges.push_back({q, v, weight(rng)});
    }
  }
  return Environment(std::move(states), std::move(edges));
}

/// Floyd–Warshall's times, kUnreachable where there is no path.
std::vector<int> all_times(const Environment& env) {
  const int n = env.num_states();
  std::vector<long long> d(static_cast<size_t>(n) * n, kUnreachable);
  for (int q = 0; q < n; ++q) d[q * n + q] = 0;
  for (int e = 0; e < env.num_edges(); ++e) {
    const Edge& ed = env.edge(e);
    if (ed.from != ed.to)
      d[ed.from * n + ed.to] =
          std::min<long long>(d[ed.from * n + ed.to], ed.weight);
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);
  std::vector<int> out(d.size());
  for (size_t i = 0; i < d.size(); ++i)
    out[i] = d[i] >= kUnreachable ? kUnreachable : static_cast<int>(d[i]);
  return out;
}

/// Whether `edges` is a walk from u to v of length `time`.
bool is_path(const Environment& env, const std::vector<int>& edges, int u,
             int v, int time) {
  int at = u, t = 0;
  for (int e : edges) {
    if (env.edge(e).from != at) return false;
    at = env.edge(e).to;
    t += env.edge(e).weight;
  }
  return at == v && t == time;
}

}  // namespace

TEST_CASE("distances: tabled and on demand agree with Floyd-Warshall",
          "[planner][exploration][distances]") {
  std::mt19937 rng(20261224);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 24);
    const Environment env = random_graph(n, rng);
    const std::vector<int> truth = all_times(env);
    const Distances tabled(env, 1e12);
    // A cache of no bytes: it keeps kMinCached rows and columns, so that
    // almost every query drops one and computes another.
    const Distances demand(env, 0, 0);
    REQUIRE(tabled.tabled());
    REQUIRE_FALSE(demand.tabled());
    for (int u = 0; u < n; ++u) {
      const TravelTimes from_t = tabled.from(u), from_d = demand.from(u);
      for (int v = 0; v < n; ++v) {
        const int want = truth[u * n + v];
        CHECK(tabled.at(u, v) == want);
        CHECK(demand.at(u, v) == want);
        CHECK(from_t(v) == want);
        CHECK(from_d(v) == want);
        CHECK(tabled.to(v)(u) == want);
        CHECK(demand.to(v)(u) == want);
        std::vector<int> p = {-7};  // appended to, not replaced
        demand.path(u, v, p);
        CHECK(p.front() == -7);
        p.erase(p.begin());
        std::vector<int> q;
        tabled.path(u, v, q);
        if (want >= kUnreachable) {
          CHECK(p.empty());
          CHECK(q.empty());
        } else {
          CHECK(is_path(env, p, u, v, want));
          CHECK(is_path(env, q, u, v, want));
        }
      }
      // The row read at the start is still valid after the queries above
      // dropped it from the cache.
      for (int v = 0; v < n; ++v) CHECK(from_d(v) == truth[u * n + v]);
    }
    CHECK(demand.kept_bytes() <= Distances::kMinCached * 2.0 * n * sizeof(int));
  }
}

TEST_CASE("distances: the table only where it fits, rows kept within the cache",
          "[planner][exploration][distances]") {
  std::mt19937 rng(7);
  const Environment env = random_graph(40, rng);
  // 8·40² = 12 800 bytes.
  CHECK(Distances(env, 12800).tabled());
  CHECK_FALSE(Distances(env, 12799).tabled());
  // Above kMaxTableBytes nothing is tabled, whatever the memory.
  CHECK(Distances::kMaxTableBytes < 1e12);
  // A cache of 10 rows (8·40 bytes each): the rows used last are kept, the
  // ones used again are not computed again.
  const Distances d(env, 0, 10 * 8.0 * 40);
  for (int u = 0; u < 10; ++u) d.from(u);
  CHECK(d.computed() == 10);
  for (int u = 0; u < 10; ++u) d.at(u, 39 - u);
  CHECK(d.computed() == 10);
  CHECK(d.kept_bytes() <= 10 * 8.0 * 40);
  for (int u = 10; u < 40; ++u) d.from(u);
  CHECK(d.computed() == 40);
  CHECK(d.kept_bytes() <= 10 * 8.0 * 40);
  d.from(0);  // dropped long ago: computed again
  CHECK(d.computed() == 41);
  d.from(39);  // used last: kept
  CHECK(d.computed() == 41);
}
