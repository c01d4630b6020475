#include "planner/explore/distances.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "catlas/error.hpp"

namespace catlas::detail {

namespace {

/// Dijkstra's times with kUnreachable for -1.
std::vector<int> or_unreachable(std::vector<int> time) {
  for (int& t : time)
    if (t < 0) t = kUnreachable;
  return time;
}

}  // namespace

Distances::Distances(const Environment& env, double table_bytes,
                     double cache_bytes)
    : env_(&env), n_(env.num_states()), cache_bytes_(cache_bytes) {
  const double n = n_;
  tabled_ = kTableBytesPerPair * n * n <= std::min(table_bytes, kMaxTableBytes);
  if (!tabled_) return;
  time_.assign(static_cast<size_t>(n_) * n_, kUnreachable);
  next_.assign(static_cast<size_t>(n_) * n_, -1);
  std::vector<int> chain;
  for (int src = 0; src < n_; ++src) {
    const ShortestPathTree tree = shortest_path_tree(env, {src});
    const size_t base = static_cast<size_t>(src) * n_;
    int* first = &next_[base];  // first edge of the tree's path to v
    for (int v = 0; v < n_; ++v) {
      if (tree.time[v] < 0) continue;
      time_[base + v] = tree.time[v];
      // Up the tree to the source or to a state whose first edge is known.
      for (int u = v; u != src && first[u] < 0; u = env.edge(tree.via[u]).from)
        chain.push_back(u);
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const int from = env.edge(tree.via[*it]).from;
        first[*it] = from == src ? tree.via[*it] : first[from];
      }
      chain.clear();
    }
  }
}

void Distances::make_room() const {
  const double entry = static_cast<double>(n_) * sizeof(int);
  while (rows_.size() + columns_.size() >= kMinCached &&
         kept_bytes_ + 2 * entry > cache_bytes_) {
    // Drop the one used longest ago.
    auto oldest = [](std::map<int, Kept>& kept) {
      return std::min_element(kept.begin(), kept.end(),
                              [](const auto& a, const auto& b) {
                                return a.second.used < b.second.used;
                              });
    };
    auto r = oldest(rows_), c = oldest(columns_);
    const bool from_rows =
        c == columns_.end() ||
        (r != rows_.end() && r->second.used < c->second.used);
    if (from_rows) {
      kept_bytes_ -= 2 * entry;
      rows_.erase(r);
    } else {
      kept_bytes_ -= entry;
      columns_.erase(c);
    }
  }
}

template <class Make>
const Distances::Row& Distances::kept(std::map<int, Kept>& kept, int key,
                                      double bytes, Make make) const {
  CATLAS_CHECK(!tabled_ && key >= 0 && key < n_,
               "Distances: state " + std::to_string(key) + " on demand");
  auto it = kept.find(key);
  if (it == kept.end()) {
    make_room();
    Kept k;
    k.row = make();
    kept_bytes_ += bytes;
    ++computed_;
    it = kept.emplace(key, std::move(k)).first;
  }
  it->second.used = ++clock_;
  return it->second.row;
}

const Distances::Row& Distances::row(int u) const {
  return kept(rows_, u, 2.0 * n_ * sizeof(int), [&] {
    ShortestPathTree tree = shortest_path_tree(*env_, {u});
    Row r;
    r.time = std::make_shared<const std::vector<int>>(
        or_unreachable(std::move(tree.time)));
    r.via = std::make_shared<const std::vector<int>>(std::move(tree.via));
    return r;
  });
}

const Distances::Row& Distances::column(int v) const {
  return kept(columns_, v, 1.0 * n_ * sizeof(int), [&] {
    Row r;
    r.time = std::make_shared<const std::vector<int>>(
        or_unreachable(shortest_times_to(*env_, {v})));
    return r;
  });
}

int Distances::at(int u, int v) const {
  if (tabled_) return time_[static_cast<size_t>(u) * n_ + v];
  if (auto it = rows_.find(u); it != rows_.end()) {
    it->second.used = ++clock_;
    return (*it->second.row.time)[v];
  }
  if (auto it = columns_.find(v); it != columns_.end()) {
    it->second.used = ++clock_;
    return (*it->second.row.time)[u];
  }
  return (*row(u).time)[v];
}

TravelTimes Distances::from(int u) const {
  TravelTimes out;
  if (tabled_) {
    out.p_ = &time_[static_cast<size_t>(u) * n_];
    return out;
  }
  out.keep_ = row(u).time;
  out.p_ = out.keep_->data();
  return out;
}

TravelTimes Distances::to(int v) const {
  TravelTimes out;
  if (tabled_) {
    out.p_ = &time_[v];
    out.stride_ = static_cast<size_t>(n_);
    return out;
  }
  out.keep_ = column(v).time;
  out.p_ = out.keep_->data();
  return out;
}

std::shared_ptr<const std::vector<int>> Distances::tree(int u) const {
  return row(u).via;
}

void Distances::path(int u, int v, std::vector<int>& edges) const {
  if (u == v) return;
  if (tabled_) {
    for (int a = u; a != v;) {
      const int e = next_[static_cast<size_t>(a) * n_ + v];
      if (e < 0) return;  // unreachable (only at the first step)
      edges.push_back(e);
      a = env_->edge(e).to;
    }
    return;
  }
  const std::shared_ptr<const std::vector<int>> via = row(u).via;
  const size_t first = edges.size();
  for (int q = v; (*via)[q] >= 0; q = env_->edge((*via)[q]).from)
    edges.push_back((*via)[q]);
  std::reverse(edges.begin() + static_cast<std::ptrdiff_t>(first), edges.end());
}

}  // namespace catlas::detail
