// CaTL + resources to a MILP (docs/formulation.md sections 3-8): the encoder.
//
// Users (besides encoder.cpp, which defines it): planner (bound.cpp,
// candidates.hpp, decoder.hpp, encoder/builder.hpp, encoder/operators.hpp,
// exact_solve.hpp, exploration_bound.hpp, margin_lp.hpp, mip_start.cpp,
// pinned_round.cpp); tests: planner/test_decoder.cpp, planner/test_encoder.cpp,
// planner/test_exchange.cpp, planner/test_exploration.cpp,
// planner/test_graph_start.cpp, planner/test_margin.cpp,
// planner/test_mip_start.cpp, planner/test_pipeline.cpp,
// planner/test_planner.cpp.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

#include "catlas/milp.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/tolerance.hpp"
#include "plan/schedule.hpp"
#include "planner/deadline.hpp"

namespace catlas::detail {

/// The column of a quantity the model does not have.
constexpr int kNoColumn = -1;

/// A table over two keys and the steps k = 0..K, row-major in (a, b, k):
/// the one index formula of every per-step table of the encoding (robot
/// flows x[e,g,k], stocks s[q,h,k]), of the encoder's reachability tables
/// and of the MIP start's replay.
template <class T>
class StepTable {
 public:
  StepTable() = default;
  /// num_a × num_b × (horizon + 1) cells, each `fill`.
  StepTable(int num_a, int num_b, int horizon, const T& fill)
      : num_b_(num_b),
        steps_(horizon + 1),
        cells_(static_cast<size_t>(num_a) * num_b * (horizon + 1), fill) {}

  T& operator()(int a, int b, int k) { return cells_[index(a, b, k)]; }
  const T& operator()(int a, int b, int k) const {
    return cells_[index(a, b, k)];
  }
  /// Every cell, in (a, b, k) order.
  const std::vector<T>& cells() const { return cells_; }

 private:
  size_t index(int a, int b, int k) const {
    return (static_cast<size_t>(a) * num_b_ + b) * steps_ + k;
  }
  int num_b_ = 0;
  int steps_ = 0;
  std::vector<T> cells_;
};

/// A quantity of the encoding: a constant, or a column of the model (the
/// formula's values lie in [0,1]; stocks are amounts).
struct Value {
  int var = kNoColumn;  ///< column index, or kNoColumn for a constant
  double constant = 0;  ///< used when var < 0
  bool is_constant() const { return var < 0; }
};

/// A task instance (task started at t) and its credit column.
struct TaskInstance {
  int task = 0;
  int t = 0;
  Value value;  ///< z_T(t); for resource tasks this is the claim
};

/// A resource flow column r[e,h,k]: the amount of h that the robots of one
/// carrier group take along edge e, leaving at k.
struct ResourceFlow {
  int edge, resource, k, var;
  bool uniform_group;  ///< carried by uniform-capacity classes (else
                       ///< per-resource)
  /// With exchange states (docs/formulation.md section 4) one flow per
  /// class: the class that carries it; -1 for a carrier group's flow.
  int cls = -1;
};

/// One carrier slot of a class on a move next to a state that is not an
/// exchange state (docs/formulation.md section 4, "Exchange states"): slot
/// s ∈ [0, N_g) of class g on edge e leaving at k, a binary `occupied`
/// y[e,k,g,s] (one class-g robot takes e at k as slot s) and its load
/// columns l[e,h,k,g,s] (what that robot carries), which add up to the
/// class's flow r[e,h,k,g]. A slot keeps its robot and its load through
/// every state that is not an exchange state.
struct LoadSlot {
  int edge, k, cls, slot;
  int occupied;            ///< the binary y column
  std::vector<int> loads;  ///< per resource: the l column, or kNoColumn
};

/// How an auxiliary column of the formula encoding takes its value from the
/// columns it bounds (used to turn a plan into a complete MIP start). Each
/// kind holds its column `var` (always a column of the model).
///
/// var ≤ constant + Σ w·operand (∧, G, task value, U window).
struct MeanDerivation {
  int var = kNoColumn;
  double constant = 0;
  std::vector<std::pair<Value, double>> operands;  ///< (value, w)
};
/// var ≤ max operand via β (binary) and u columns, one of each per operand.
struct MaxDerivation {
  int var = kNoColumn;
  std::vector<Value> operands;
  std::vector<int> beta, u;
};
/// ζ[π,c,t]: n[q,c,t] ≥ count ∀q ∈ region, n counting the classes having c.
struct CapabilityDerivation {
  int var = kNoColumn;
  std::vector<int> region;
  std::vector<int> classes;  ///< the classes having c
  int count = 0;
  int t = 0;
};
/// ζ[π,h,t]: s[q,h,t] ≥ amount ∀q ∈ region.
struct ResourceDerivation {
  int var = kNoColumn;
  std::vector<int> region;
  int resource = -1;
  double amount = 0;
  int t = 0;
};
/// z_T(t) of a resource task: ≤ bound, consumes from every state of region.
struct ClaimDerivation {
  int var = kNoColumn;
  int task = -1;
  int t = 0;
  std::vector<int> region;
  Value bound;  ///< the task's value bound
};
/// u = amount·claim: the whole units of an indivisible resource a claim
/// consumes at each state of its region (an integer column).
struct UnitsDerivation {
  int var = kNoColumn;
  int claim = kNoColumn;  ///< the claim column z_T(t)
  double amount = 0;      ///< rs_T(h)
};
using Derivation =
    std::variant<MeanDerivation, MaxDerivation, CapabilityDerivation,
                 ResourceDerivation, ClaimDerivation, UnitsDerivation>;

/// The column a derivation gives its value to.
inline int column_of(const Derivation& d) {
  return std::visit([](const auto& kind) { return kind.var; }, d);
}

namespace encoder {
class Builder;
}

/// The model of one round and the layout of its columns: which column holds
/// each robot flow, stock, resource flow, exploration credit and derived
/// formula value. The layout is read through the accessors (only the encoder
/// writes it); the model may be extended by its users (extra rows, columns
/// after the encoding's).
class Encoding {
 public:
  MilpModel model;
  Value satisfaction;  ///< z_φ(0)
  std::vector<TaskInstance>
      instances;           ///< every task instance with a column or constant
  Eigen::MatrixXd stocks;  ///< B[h,q], the stocks relied on
  Eigen::VectorXd omega;   ///< Ω
  EncoderOptions options;
  /// Counts for reporting.
  int num_predicates = 0;

  int horizon() const { return horizon_; }  ///< K
  int num_states() const { return num_states_; }
  int num_edges() const { return num_edges_; }
  int num_classes() const { return num_classes_; }
  int num_resources() const { return num_resources_; }

  /// The column of x[e,g,k], the number of class-g robots that take edge e
  /// at step k (0 ≤ k ≤ K), or kNoColumn where no class-g robot can be at
  /// e's source at k with e's target still reaching K in time.
  int robot_flow(int e, int g, int k) const { return robot_flows_(e, g, k); }
  /// Calls f(column) for every robot flow column, in (e, g, k) order.
  template <class F>
  void for_each_robot_flow(F&& f) const {
    for (int v : robot_flows_.cells())
      if (v != kNoColumn) f(v);
  }

  /// s[q,h,k], the amount of h at q at step k (before the departures and
  /// claims of k): a column, or the constant it is (B[h,q] at k = 0, 0 where
  /// no amount of h can lie or none could still be used).
  Value stock(int q, int h, int k) const {
    const int v = stock_columns_(q, h, k);
    if (v != kNoColumn) return Value{v, 0};
    return Value{kNoColumn, k == 0 ? stocks(h, q) : 0.0};
  }
  /// Calls f(column) for every stock column, in (q, h, k) order.
  template <class F>
  void for_each_stock_column(F&& f) const {
    for (int v : stock_columns_.cells())
      if (v != kNoColumn) f(v);
  }

  /// The resource flows r[e,h,k], one per carrier group, in creation order.
  const std::vector<ResourceFlow>& resource_flows() const {
    return resource_flows_;
  }

  /// The carrier slots (exchange states only; classes of two robots or
  /// more), in creation order: the N_g slots of one (e, k, g) together, in
  /// slot order.
  const std::vector<LoadSlot>& load_slots() const { return load_slots_; }
  /// The index in load_slots() of slot 0 of (e, k, g), or -1 where the move
  /// has no slots.
  int first_load_slot(int e, int k, int g) const {
    auto it = first_slot_.find(slot_key(e, k, g));
    return it == first_slot_.end() ? -1 : it->second;
  }

  /// The column of y[q] (q observed, weighted w·α·Ω(q) in the objective),
  /// or kNoColumn.
  int exploration_column(int q) const { return exploration_columns_[q]; }
  /// Calls f(column) for every exploration column, in state order.
  template <class F>
  void for_each_exploration_column(F&& f) const {
    for (int v : exploration_columns_)
      if (v != kNoColumn) f(v);
  }

  /// The switch of the until `node` evaluated at t = 0 (a node of the
  /// encoded formula), as column bounds: out[s − a] for its switch time s of
  /// [a, b] keeps of its max over windows, z ≤ max_s v_s, window s alone
  /// (the u of every other window's operand at most 0; when window s is a
  /// constant c_s, the constant operand's u at most c_s). With them the
  /// model is that of the formula with U[s,s] in place of U[a,b]. Empty when
  /// the until's value at 0 is no max of columns (a constant, or one
  /// window's column) or `node` is not an until of the formula.
  std::vector<BoundChanges> switch_bounds(const FormulaNode* node) const {
    auto it = switch_bounds_.find(node);
    return it == switch_bounds_.end() ? std::vector<BoundChanges>{}
                                      : it->second;
  }

  /// The derived formula columns, in creation order.
  const std::vector<Derivation>& derivations() const { return derivations_; }
  /// Calls f(d) for every derivation d of kind `Kind`, in creation order.
  template <class Kind, class F>
  void for_each_derivation(F&& f) const {
    for (const Derivation& d : derivations_)
      if (const Kind* kind = std::get_if<Kind>(&d)) f(*kind);
  }

 private:
  friend class encoder::Builder;
  int horizon_ = 0;
  int num_states_ = 0, num_edges_ = 0, num_classes_ = 0, num_resources_ = 0;
  StepTable<int> robot_flows_;    ///< x[e,g,k] column or kNoColumn
  StepTable<int> stock_columns_;  ///< s[q,h,k] column or kNoColumn
  std::vector<ResourceFlow> resource_flows_;
  std::vector<LoadSlot> load_slots_;
  std::unordered_map<long long, int> first_slot_;  ///< by slot_key
  long long slot_key(int e, int k, int g) const {
    return (static_cast<long long>(e) * (horizon_ + 1) + k) * num_classes_ + g;
  }
  std::vector<int> exploration_columns_;  ///< y[q] column or kNoColumn
  std::vector<Derivation> derivations_;
  std::map<const FormulaNode*, std::vector<BoundChanges>> switch_bounds_;
};

/// Builds the MILP for one round: stocks B (H×Q, ≥ 0) the plan may rely on
/// and the uncertainty map Ω (Q, sums to 1).
///
/// Robot flow: integer x[e,g,k] ∈ [0, N_g] only where class g can be at e's
/// source at exactly k and e's target can still reach time K;
/// Σ_{e=(q,·)} x[e,g,0] = η_{q,g};
/// Σ_{e=(q,·)} x[e,g,k] = Σ_{e=(·,q)} x[e,g,k−W(e)] for 1 ≤ k ≤ K−1.
/// Resources: r[e,h,k] ≥ 0 on moving edges, s[q,h,k] ≥ 0;
/// s[q,h,0] = B[h,q]; s[q,h,k] − Σ_out r − use[q,h,k] ≥ 0;
/// s[q,h,k+1] = s[q,h,k] − Σ_out r[·,h,k] − use[q,h,k] + Σ_in r[·,h,k+1−W];
/// uniform capacity Σ_h r[e,h,k] ≤ Σ_g κ_g x[e,g,k]; per-resource
/// r[e,h,k] ≤ Σ_g κ_{g,h} x[e,g,k]; use[q,h,k] = Σ_{T∋q} z_T(k)·rs_T(h).
/// Predicates (one-sided): n[q,c,t] ≥ cp(c)·ζ[π,c,t] ∀q ∈ L⁻¹(π);
/// s[q,h,t] ≥ rs(h)·ζ[π,h,t] ∀q ∈ L⁻¹(π).
/// Operators: z_∧ ≤ mean(z_i); z_∨ ≤ Σ u_i, u_i ≤ z_i, u_i ≤ β_i, Σ β_i ≤ 1
/// (β binary); F = ∨ over the window, G = ∧ over the window, U per
/// docs/formulation.md section 6; task z_T(t) ≤ mean(capability child, ζ_h).
/// Exploration: y[q] ≤ Σ_g Σ_{hops(q',q) ≤ ρ_g} Σ_{k<K} n[q',g,k], y ∈ [0,1].
/// Objective: max z_φ(0) + w·α·Σ_q Ω(q)·y[q] − λ·Σ W(e)·x[e,g,k].
/// The families are built in src/planner/encoder/ (builder.hpp lists them).
/// With a `deadline`, the build stops when it passes (DeadlinePassed).
Encoding encode(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                const Eigen::VectorXd& omega, const EncoderOptions& options,
                const Deadline& deadline = {});

/// κ a class-g robot contributes for resource h in capacity rows: the
/// scenario's κ, floored for the per-resource capacity of an indivisible
/// resource (whole units must fit each robot). Uniform budgets stay as given;
/// the encoder adds Σ_{h indivisible} r_h ≤ Σ_g ⌊κ_g⌋·x_g for them.
inline double effective_capacity(const Scenario& sc, int g, int h) {
  const Capacity& c = sc.classes.at(g).capacity;
  double kappa = c.of(h);
  if (!c.uniform && !sc.resources.at(h).divisible)
    kappa = std::floor(kappa + kZeroTol);
  return kappa;
}

/// A complete assignment of the model's columns that represents `schedule`
/// (robot flows from the steps, resource flows from the shipments, stocks
/// replayed, each claim paid as far as the stocks and predicates allow, every
/// formula column at its largest feasible value), for use as a MIP start.
/// Returns an empty vector if the schedule uses a move or flow the model does
/// not have, or picks up more than lies there.
std::vector<double> assignment_from_schedule(const Scenario& scenario,
                                             const Encoding& encoding,
                                             const Schedule& schedule);
/// The same for a plan file's plan (empty also when its names do not
/// resolve).
std::vector<double> assignment_from_plan(const Scenario& scenario,
                                         const Encoding& encoding,
                                         const Plan& plan);

/// Fixes, in `model` (a copy of `encoding.model`), every robot flow
/// x[e,g,k] at its value in `values`; every resource flow r[e,h,k] whose
/// capacity row then allows nothing (no robot of a class that can carry h
/// on e at k) at 0; and every stock s[q,h,k] of a (q,h) that no open flow
/// reaches or leaves and that no claim's region contains at B[h,q] (the
/// balance rows then say s[q,h,k] = s[q,h,k−1]). Exact, and the solver no
/// longer sees those columns.
void fix_robot_flows(const Scenario& scenario, const Encoding& encoding,
                     const std::vector<double>& values, MilpModel& model);

/// Value of a Value under a solution vector.
inline double value_of(const Value& v, const std::vector<double>& x) {
  return v.is_constant() ? v.constant : x.at(v.var);
}

}  // namespace catlas::detail
