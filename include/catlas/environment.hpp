// The transition system Env = (Q, E, W, AP, L) of docs/formulation.md
// section 1.
#pragma once

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "catlas/error.hpp"

namespace catlas {

/// A point in the plane (drawing only).
struct Point {
  double x = 0;
  double y = 0;
};

/// A state q with its labels L(q) and optional geometry for drawing.
struct State {
  std::string id;
  std::vector<std::string> labels;  ///< L(q), may be empty
  std::optional<Point> xy;          ///< position (grid: column,row)
  std::vector<Point> shape;         ///< polygon (LOMAP), may be empty
};

/// A directed edge e = (from, to) with travel time W(e) >= 1. A self-loop
/// (from == to, weight 1) lets a robot wait at `from`.
struct Edge {
  int from = -1;
  int to = -1;
  int weight = 1;
};

// --- travel uncertainty ---
/// How far the probabilities of a duration distribution may sum from 1.
inline constexpr double kProbabilityTol = 1e-6;

/// One possible traversal time of an edge: `steps` time steps (>= 1) with
/// probability `p`.
struct DurationOutcome {
  int steps = 1;
  double p = 0;
};

/// What is uncertain about travelling along one edge (docs/formulation.md
/// section 14): a discrete distribution of its traversal time D_e, and the
/// probability b_e that the edge is closed for a whole iteration. The edge's
/// weight W(e) stays its nominal time, on which the planner plans unless told
/// to plan with a travel risk.
struct EdgeTravel {
  /// The model: support ascending, Σ p = 1. Empty: D_e = W(e) always. The
  /// planner's prior, and the simulator's law unless `truth` is given.
  std::vector<DurationOutcome> durations;
  /// The true probabilities of the support of `durations` (same order), which
  /// the simulator draws from; empty: those of `durations`.
  std::vector<double> truth;
  double blocked = 0;  ///< b_e: closed for an iteration with this probability
  bool given() const { return !durations.empty() || blocked > 0; }
  /// The probabilities the simulator draws D_e from.
  std::vector<double> true_probabilities() const {
    if (!truth.empty()) return truth;
    std::vector<double> p;
    for (const DurationOutcome& o : durations) p.push_back(o.p);
    return p;
  }
};
// --- end travel uncertainty ---

/// Immutable transition system with adjacency indexes. States and edges are
/// numbered densely from 0 in the order given.
class Environment {
 public:
  Environment() = default;
  /// Builds the indexes. Preconditions (checked): edge endpoints are valid
  /// state indices, weights >= 1, state ids are unique.
  Environment(std::vector<State> states, std::vector<Edge> edges)
      : states_(std::move(states)), edges_(std::move(edges)) {
    out_.resize(states_.size());
    in_.resize(states_.size());
    self_loop_.assign(states_.size(), -1);
    index_.reserve(states_.size());
    for (int q = 0; q < num_states(); ++q) {
      bool fresh = index_.emplace(states_[q].id, q).second;
      CATLAS_CHECK(fresh, "duplicate state id " + states_[q].id);
    }
    for (int e = 0; e < num_edges(); ++e) {
      const Edge& ed = edges_[e];
      CATLAS_CHECK(ed.from >= 0 && ed.from < num_states() && ed.to >= 0 &&
                       ed.to < num_states() && ed.weight >= 1,
                   "bad edge");
      out_[ed.from].push_back(e);
      in_[ed.to].push_back(e);
      if (ed.from == ed.to) self_loop_[ed.from] = e;
      max_weight_ = std::max(max_weight_, ed.weight);
    }
  }

  int num_states() const { return static_cast<int>(states_.size()); }
  int num_edges() const { return static_cast<int>(edges_.size()); }
  /// The largest edge weight (0 without edges).
  int max_weight() const { return max_weight_; }
  const std::vector<State>& states() const { return states_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const State& state(int q) const { return states_.at(q); }
  const Edge& edge(int e) const { return edges_.at(e); }

  /// Index of the state with this id, or -1.
  int find_state(std::string_view id) const {
    auto it = index_.find(std::string(id));
    return it == index_.end() ? -1 : it->second;
  }
  /// Index of the edge (from, to), or -1 (the first one if several). A scan
  /// of from's out-edges: degrees are small, and a hash of every edge cost
  /// more to build than all lookups (a 1000 x 1000 grid).
  int find_edge(int from, int to) const {
    for (int e : out_.at(from))
      if (edges_[e].to == to) return e;
    return -1;
  }
  /// Edges leaving / entering q (self-loop included).
  const std::vector<int>& out_edges(int q) const { return out_.at(q); }
  const std::vector<int>& in_edges(int q) const { return in_.at(q); }
  /// Index of the self-loop at q, or -1 (robots can wait only where >= 0).
  int self_loop(int q) const { return self_loop_.at(q); }
  bool has_label(int q, std::string_view label) const {
    for (const auto& l : states_.at(q).labels)
      if (l == label) return true;
    return false;
  }
  /// L^{-1}(label): states carrying the label, ascending.
  std::vector<int> states_with_label(std::string_view label) const {
    std::vector<int> out;
    for (int q = 0; q < num_states(); ++q)
      if (has_label(q, label)) out.push_back(q);
    return out;
  }
  // --- travel uncertainty ---
  /// Sets the travel uncertainty of the edges: one entry per edge, or none
  /// (every edge certain). Preconditions (checked): the size, no uncertainty
  /// on a self-loop, supports ascending and >= 1.
  void set_travel(std::vector<EdgeTravel> travel) {
    CATLAS_CHECK(
        travel.empty() || static_cast<int>(travel.size()) == num_edges(),
        "one travel entry per edge");
    bool any = false;
    for (int e = 0; e < static_cast<int>(travel.size()); ++e) {
      const EdgeTravel& t = travel[e];
      CATLAS_CHECK(!t.given() || edges_[e].from != edges_[e].to,
                   "a self-loop has no travel uncertainty");
      for (size_t i = 0; i < t.durations.size(); ++i)
        CATLAS_CHECK(
            t.durations[i].steps >= 1 &&
                (i == 0 || t.durations[i].steps > t.durations[i - 1].steps),
            "durations ascending and >= 1");
      CATLAS_CHECK(t.truth.empty() || t.truth.size() == t.durations.size(),
                   "true probabilities over the support");
      any = any || t.given();
    }
    travel_ = any ? std::move(travel) : std::vector<EdgeTravel>();
  }
  /// Some edge has a duration distribution or may be blocked.
  bool has_travel() const { return !travel_.empty(); }
  /// The travel uncertainty of edge e (empty when certain).
  const EdgeTravel& travel(int e) const {
    static const EdgeTravel kCertain;
    return travel_.empty() ? kCertain : travel_.at(e);
  }
  /// Whether a traversal of e may take `steps`: W(e), or a value of its
  /// duration distribution's support.
  bool allows_duration(int e, int steps) const {
    if (steps == edges_.at(e).weight) return true;
    for (const DurationOutcome& o : travel(e).durations)
      if (o.steps == steps) return true;
    return false;
  }
  /// The longest traversal of e: max(W(e), the support's largest value).
  int longest_duration(int e) const {
    int d = edges_.at(e).weight;
    for (const DurationOutcome& o : travel(e).durations)
      d = std::max(d, o.steps);
    return d;
  }
  // --- end travel uncertainty ---

  /// Every label carried by some state, in order of first appearance.
  std::vector<std::string> labels() const {
    std::vector<std::string> out;
    std::unordered_set<std::string_view> seen;
    for (const auto& s : states_)
      for (const auto& l : s.labels)
        if (seen.insert(l).second) out.push_back(l);
    return out;
  }

 private:
  std::vector<State> states_;
  std::vector<Edge> edges_;
  std::vector<std::vector<int>> out_;
  std::vector<std::vector<int>> in_;
  std::vector<int> self_loop_;
  int max_weight_ = 0;
  std::unordered_map<std::string, int> index_;
  std::vector<EdgeTravel> travel_;  ///< by edge; empty: every edge certain
};

/// The travel time of a state that cannot be reached: far beyond the horizon
/// K of any plan catlas can build, and small enough that two of them add up
/// without overflowing an int (algorithms that add travel times use it where
/// shortest_times says -1).
inline constexpr int kUnreachable = std::numeric_limits<int>::max() / 4;

/// Travel times above this count as unreachable in shortest_times and
/// shortest_path_tree (it exceeds every horizon catlas accepts, and keeps
/// t + time within int).
inline constexpr int kMaxTravelTime = 1 << 30;

/// Shortest travel time (sum of weights) from any of `sources` to every
/// state; -1 where unreachable (or farther than kMaxTravelTime). Dijkstra,
/// O(E log Q).
std::vector<int> shortest_times(const Environment& env,
                                const std::vector<int>& sources);

/// Shortest travel time from every state to the nearest of `targets` (the
/// edges followed backwards); -1 where none can be reached (or farther than
/// kMaxTravelTime). Dijkstra, O(E log Q).
std::vector<int> shortest_times_to(const Environment& env,
                                   const std::vector<int>& targets);

/// Shortest travel times from a set of sources, with the last edge of one
/// shortest path into every reached state.
struct ShortestPathTree {
  std::vector<int> time;  ///< -1 where unreachable
  std::vector<int> via;   ///< edge entering the state on the path; -1 at a
                          ///< source or where unreachable
  /// The edges of a shortest path from the sources to `target` (empty when
  /// target is a source or unreachable; check time[target]).
  std::vector<int> path_to(const Environment& env, int target) const;
};

/// Dijkstra from `sources` (ties broken by lower state index).
ShortestPathTree shortest_path_tree(const Environment& env,
                                    const std::vector<int>& sources);

/// Hop distance ignoring direction and weights (a sensor sees across an edge
/// both ways, docs/formulation.md section 7), from `source`, up to `max_hops`;
/// returns the states within `max_hops` (source included), ascending.
std::vector<int> states_within_hops(const Environment& env, int source,
                                    int max_hops);

/// Whether some walk from `start` is at a state (not on an edge) at step k,
/// waiting only on self-loops: true when a state with a self-loop is
/// reachable by k; otherwise the steps at which walks are at states are
/// followed exactly up to k (the states reached at each step). Returns
/// std::nullopt instead of deciding when that would take more than
/// `max_work` edge visits. A robot whose start fails this for the horizon K
/// makes every round infeasible (docs/formulation.md section 3).
std::optional<bool> at_a_state_at(const Environment& env, int start, int k,
                                  long long max_work = 20000000);

}  // namespace catlas
