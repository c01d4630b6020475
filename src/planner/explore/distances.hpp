// Shortest travel times and paths between the states of one environment, as
// the exploration searches read them: a table of every pair on small maps,
// rows and columns computed on demand (and a bounded number kept) on large
// ones (docs/planner.md, "Exploration: the start and the bound").
//
// Users (besides distances.cpp, which defines it): planner/explore
// (context.hpp and the searches that read ExploreContext::dist); tests:
// planner/test_exploration.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "catlas/environment.hpp"

namespace catlas::detail {

/// The travel times from one state to every state (a row) or from every
/// state to one (a column), kUnreachable where there is no path. A view: it
/// keeps what it reads alive, so that it stays valid after the Distances
/// that made it drops the row or column from its cache.
class TravelTimes {
 public:
  int operator()(int q) const { return p_[static_cast<size_t>(q) * stride_]; }

 private:
  friend class Distances;
  std::shared_ptr<const std::vector<int>> keep_;
  const int* p_ = nullptr;
  size_t stride_ = 1;
};

/// Shortest travel times d(u, v) (sums of edge weights) and shortest paths.
/// Tabled: all Q² pairs at once, with the first edge of a shortest u→v path
/// from u's Dijkstra tree (kTableBytesPerPair·Q² bytes, Q Dijkstra runs). On
/// demand: the row of u (Dijkstra from u, with its tree) or the column of v
/// (Dijkstra backwards from v) computed at its first use; the ones used last
/// are kept, up to cache_bytes (at least kMinCached of them). The times are
/// the same either way; a path may differ where two are equally short. Not
/// safe to share between threads (the cache).
class Distances {
 public:
  /// Bytes of the table per ordered pair of states (a time, a first edge).
  static constexpr double kTableBytesPerPair = 8;
  /// The largest table made, in bytes (Q ≤ 2 048): above it, a table's Q
  /// Dijkstra runs and its per-path sums cost more than the searches' rows
  /// and columns on demand (a 100×100 grid: 800 MB and 10⁴ runs).
  static constexpr double kMaxTableBytes = 32.0 * (1 << 20);
  /// What the on-demand rows and columns may keep, in bytes.
  static constexpr double kCacheBytes = 64.0 * (1 << 20);
  /// The fewest rows and columns kept, whatever their size.
  static constexpr size_t kMinCached = 4;

  /// Tabled when the table fits min(table_bytes, kMaxTableBytes); else on
  /// demand, keeping at most max(cache_bytes, kMinCached rows).
  Distances(const Environment& env, double table_bytes,
            double cache_bytes = kCacheBytes);

  /// Whether every pair is tabled.
  bool tabled() const { return tabled_; }
  int num_states() const { return n_; }

  /// d(u, v); kUnreachable when v cannot be reached from u. On demand: from
  /// u's row or v's column when either is kept, else from u's row.
  int at(int u, int v) const;
  /// d(u, ·).
  TravelTimes from(int u) const;
  /// d(·, v).
  TravelTimes to(int v) const;
  /// Appends the edges of a shortest u→v path to `edges` (none when u == v
  /// or v cannot be reached from u).
  void path(int u, int v, std::vector<int>& edges) const;
  /// On demand only: by state v, the last edge of the shortest u→v path
  /// that `path` follows (Dijkstra's tree from u; -1 at u and where
  /// unreachable).
  std::shared_ptr<const std::vector<int>> tree(int u) const;

  /// On demand: the bytes of the rows and columns kept now.
  double kept_bytes() const { return kept_bytes_; }
  /// On demand: the rows and columns computed so far (a row or column
  /// dropped and used again counts twice).
  long long computed() const { return computed_; }

 private:
  struct Row {
    std::shared_ptr<const std::vector<int>> time, via;
  };
  struct Kept {
    Row row;
    std::uint64_t used = 0;
  };
  const Row& row(int u) const;
  const Row& column(int v) const;
  /// The row or column `key` of `kept`, made by `make` (taking `bytes`)
  /// when it is not kept, marked as used last.
  template <class Make>
  const Row& kept(std::map<int, Kept>& kept, int key, double bytes,
                  Make make) const;
  void make_room() const;

  const Environment* env_;
  int n_ = 0;
  bool tabled_ = false;
  std::vector<int> time_, next_;  // tabled: time_[u·n+v], next_[u·n+v]
  double cache_bytes_ = 0;
  mutable std::map<int, Kept> rows_, columns_;
  mutable std::uint64_t clock_ = 0;
  mutable double kept_bytes_ = 0;
  mutable long long computed_ = 0;
};

}  // namespace catlas::detail
