// The encoder's builder (docs/formulation.md sections 3-8), shared by the
// files of src/planner/encoder/: flows.cpp (robot and resource flows,
// reachability, capacity, stocks), formula.cpp (the formula recursion,
// predicates, tasks, claims) and objective.cpp (exploration, objective).
//
// Users: planner (encoder.cpp); planner/encoder (flows.cpp, formula.cpp,
// objective.cpp).
#pragma once

#include <Eigen/Core>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "catlas/formula.hpp"
#include "catlas/milp.hpp"
#include "catlas/scenario.hpp"
#include "planner/deadline.hpp"
#include "planner/encoder.hpp"
#include "planner/encoder/operators.hpp"

namespace catlas::detail {
namespace encoder {

/// The concatenation of `parts` in one allocation (model names are built
/// for every column and row).
template <class... Parts>
std::string cat(const Parts&... parts) {
  const std::string_view views[] = {std::string_view(parts)...};
  size_t size = 0;
  for (std::string_view v : views) size += v.size();
  std::string out;
  out.reserve(size);
  for (std::string_view v : views) out.append(v);
  return out;
}

/// `v` as "%.10g" (amounts in model names).
std::string fmt(double v);

/// Everything the encoder needs while it builds one model. `build` adds the
/// columns and rows in a fixed order (robot flows, stocks and resource
/// flows, the formula, flow rows, resource rows, exploration, objective),
/// so that a scenario always gives the same model, name for name.
class Builder {
 public:
  Builder(const Scenario& sc, const Eigen::MatrixXd& stocks,
          const Eigen::VectorXd& omega, const EncoderOptions& options,
          const Deadline& deadline = {});
  /// The encoding; throws DeadlinePassed when the deadline passes first.
  Encoding build();

 private:
  /// Throws DeadlinePassed once the deadline has passed (looked at between
  /// the families and in their outer loops).
  void check_deadline() const {
    if (deadline_.passed()) throw DeadlinePassed("building the model");
  }

  // ---- names (encoder.cpp) ------------------------------------------------
  const std::string& qid(int q) const { return env_.state(q).id; }
  /// "from>to" of edge e.
  const std::string& edge_name(int e);

  // ---- robot flows (flows.cpp) ----------------------------------------------
  /// reaches_horizon_ (from q at k some walk ends at a state exactly at K) and
  /// can_be_at_ (some class-g robot can be at q at exactly k: its start at 0,
  /// then every move whose target still reaches K).
  void robot_reachability();
  /// A move of class g along e leaving at k has a column: the class has
  /// robots, one can be at e's source at k and e's target reaches K.
  bool robot_move_possible(int e, int g, int k) const;
  /// Room in the model for what it will get (over-estimated: untouched
  /// capacity costs address space only): the robot flows, a resource flow
  /// per robot flow and resource, a stock per state, resource and time, and
  /// rows of about the same number.
  void reserve_model();
  /// Integer x[e,g,k] ∈ [0, N_g] where robot_move_possible(e, g, k).
  void create_robot_flows();
  /// Adds coef·n[q,g,k] to expr, n as a sum of x columns: departures
  /// Σ_{e=(q,·)} x[e,g,k] for k < K, arrivals Σ_{e=(·,q)} x[e,g,k−W(e)] at K.
  void add_occupancy(LinExpr& expr, int q, int g, int k, double coef) const;
  /// flow[q,g,k]: Σ_{e=(q,·)} x[e,g,k] − Σ_{e=(·,q)} x[e,g,k−W(e)] = η_{q,g}
  /// at k = 0, = 0 for 1 ≤ k ≤ K−1 (rows without terms and rhs skipped).
  void robot_flow_rows();

  // ---- resources (flows.cpp) ------------------------------------------------
  /// Class g has robots and a capacity for h.
  bool can_carry(int g, int h) const;
  /// Some class able to carry h has a flow column on (e, k).
  bool carrier_exists(int e, int h, int k) const;
  /// requested_at_ (an instance of a task requesting h may consume at q at
  /// t), reaches_request_ (the stock of h at (q,k) can still get to a
  /// request: stays, or is carried by a class that can be on the edge),
  /// can_be_present_ (some amount of h can lie at q at k: B[h,q] > 0 at 0,
  /// then stays or is carried), total_stock_ (Σ_q B[h,q]).
  void resource_reachability();
  /// s[q,h,k] is a column: some h can lie at (q,k) and still be requested.
  bool stock_matters(int h, int q, int k) const;
  /// Stocks s[q,h,k] ∈ [0, Σ_q B[h,q]] for 1 ≤ k ≤ K where stock_matters
  /// (constant B[h,q] at k = 0, 0 elsewhere); resource flows r[e,h,k] ∈
  /// [0, min(Σ_q B[h,q], Σ_g κ_{g,h} N_g)] on moving edges, one per carrier
  /// group (uniform-capacity classes "U", per-resource ones "P"; the sum
  /// over the group's carriers of h with a column x[e,g,k], none if it is
  /// 0), where the stock at the source matters and the target's can still
  /// be requested. Integer for an indivisible h.
  void create_resource_flows();
  VarType type_of(int h) const;
  /// κ_{g,h} of capacity rows (effective_capacity).
  double capacity(int g, int h) const;
  /// Adds coef·s[q,h,k] to expr; returns the constant part.
  double add_stock(LinExpr& expr, int q, int h, int k, double coef) const;
  /// rest[q,h,k]: s[q,h,k] − Σ_out r[·,h,k] − use[q,h,k] ≥ 0 where something
  /// leaves; stock[q,h,k]: s[q,h,k+1] = s[q,h,k] − Σ_out r[·,h,k] −
  /// use[q,h,k] + Σ_in r[·,h,k+1−W] where s[q,h,k+1] is a column, use being
  /// Σ z_T(k)·rs_T(h) over the claims on q; per (e,k) and uniform group
  /// cap[e,k,U]: Σ_h r[e,h,k] ≤ Σ_g κ_g x[e,g,k] and, with a fractional κ_g
  /// and an indivisible h, capwhole[e,k]: Σ_{h indivisible} r[e,h,k] ≤
  /// Σ_g ⌊κ_g⌋ x[e,g,k]; per-resource cap[e,k,h]: r[e,h,k] ≤ Σ_g κ_{g,h}
  /// x[e,g,k].
  void resource_rows();
  /// At a state q that is not an exchange state (docs/formulation.md section
  /// 4, "Exchange states"), for k < K, pass[q,h,k]: Σ_out r[·,h,k] −
  /// Σ_in r[·,h,k−W] = 0 (what arrives at k leaves at k, nothing else
  /// leaves), per class g (the flows are per class then); the rest and
  /// stock rows of q leave out the flows.
  void pass_through_row(int q, int h, int k, int g, const std::vector<int>& out,
                        const std::vector<int>& in);
  void class_resource_flows(int e, int h, int k);
  /// With exchange states, the resource flows of (e, h, k) are one column
  /// per class g that can carry h and has a column x[e,g,k]
  /// (r[e,h,k,g] ∈ [0, min(Σ_q B[h,q], κ'_g(h)·N_g)]), so that a load
  /// passing a state that is not an exchange state stays with its class.

  /// With exchange states, for every class g with N_g ≥ 2 robots and every
  /// moving e = (u, v) and k with a flow r[e,h,k,g] where u is not an
  /// exchange state, or v is not one and k + W(e) < K: N_g slots, each a
  /// binary y[e,k,g,s] and loads l[e,h,k,g,s] ∈ [0, min(Σ_q B[h,q],
  /// κ'_g(h))] for every h with a flow r[e,h,k,g] (integer for an
  /// indivisible h).
  void create_load_slots();
  /// The rows of the slots (docs/formulation.md section 4, "Carrier
  /// slots"): per (e, k, g) slotlink Σ_s y[e,k,g,s] ≤ x[e,g,k] and per h
  /// slotsum r[e,h,k,g] = Σ_s l[e,h,k,g,s]; per slot the capacity
  /// (uniform Σ_h l ≤ κ_g·y, with whole units Σ_{h indivisible} l ≤
  /// ⌊κ_g⌋·y; per resource l_h ≤ κ'_g(h)·y); at q not an exchange state, for
  /// k < K, class g and slot s: slotin Σ_{e ∈ in_mv(q)} y[e,k−W(e),g,s] ≤ 1,
  /// slotout Σ_{e ∈ out_mv(q)} y[e,k,g,s] ≤ 1 and per h slotpass
  /// Σ_out l[e,h,k,g,s] − Σ_in l[e,h,k−W(e),g,s] = 0: one robot in, one
  /// robot out, the same load.
  void load_slot_rows();

  // ---- formula (formula.cpp) ------------------------------------------------
  /// Records in evaluated_instances_ the (task, t) instances the formula
  /// evaluates from node at t (resources are only useful where such an
  /// instance can consume them).
  void collect_instance_times(const FormulaNode* node, int t);
  /// options.allowed_starts lets task start at t.
  bool instance_allowed(int task, int t) const;
  Value constant(double c) const { return Value{kNoColumn, c}; }
  /// z ≤ Σ w_i v_i (+ constant part); a fresh column unless constant (or a
  /// single operand of weight 1, returned as it is).
  Value weighted_mean(const std::vector<std::pair<Value, double>>& parts,
                      const std::string& name);
  /// z ≤ max_i v_i: z ≤ Σ u_i, u_i ≤ v_i, u_i ≤ β_i, Σ β_i ≤ 1 (β binary; a
  /// constant operand becomes u's bound). Constant when an operand is 1 or
  /// all are constant; the operand itself when it is the only column.
  /// `priority` > 0: the β_i's branching priority (MilpModel::set_priority).
  /// `columns` (optional): receives the operands (constants merged into one,
  /// last), β and u when a max was emitted.
  Value max_of(std::vector<Value> operands, const std::string& name,
               int priority = 0, MaxColumns* columns = nullptr);
  /// The bounds of Encoding::switch_bounds for the max `columns` emitted
  /// over the windows `ops` (one change set per window, in order).
  static std::vector<BoundChanges> switch_bounds(const std::vector<Value>& ops,
                                                 const MaxColumns& columns);
  /// ζ[π,c,t] with n[q,c,t] − count·ζ ≥ 0 ∀q ∈ L⁻¹(π) (continuous for a
  /// count of 1, binary otherwise); constant 0 where the region is empty or
  /// some state of it cannot get `count` such robots at t; memoised.
  Value capability_predicate(const std::string& label, const std::string& cap,
                             int count, int t);
  /// ζ[π,h,t] binary with s[q,h,t] − amount·ζ ≥ 0 ∀q ∈ L⁻¹(π) whose stock is
  /// a column; constant 1 if every stock there is a constant ≥ amount, 0 if
  /// one is a smaller constant or the region is empty; memoised.
  Value resource_predicate(const std::string& label, int h, double amount,
                           int t);
  /// z_T(t) ≤ mean(capability predicates over [t, t+d], resource predicates)
  /// with weights 1/(1+|rs|); constant 0 if the start is not allowed or a
  /// requested stock in the region is constantly 0. A resource task's value
  /// is its claim: a column ≤ its bound that consumes rs_T(h)·z_T(t) from
  /// every state of the region at t (claims_on_stock_).
  Value encode_task(const Task& task, int t);
  /// Whole units of indivisible resources (docs/formulation.md section 4,
  /// "Claims"): for every claim z_T(t) and indivisible h with rs_T(h) > 0,
  /// an integer u ∈ [0, ⌊rs_T(h)⌋] with rs_T(h)·z_T(t) − u = 0, unless the
  /// stock already makes the consumption whole: some region state q has a
  /// balance row stock[q,h,t] (an integer column s[q,h,t+1]) on which z_T(t)
  /// is the only claim (every other term of that row is integer).
  void whole_unit_claims();
  /// z of node at t: ⊤ 1, tasks encode_task, ∧ the mean, ∨ the max, F the
  /// max and G the mean over the window, U per docs/formulation.md section 6
  /// (max over s of mean(right at s, mean of left over [t, s))); memoised.
  Value formula_value(const FormulaNode* node, int t);

  // ---- exploration and objective (objective.cpp) ----------------------------
  /// y[q] ∈ [0,1], objective coefficient w·α·Ω(q), y[q] ≤ Σ_g Σ_{hops(q',q) ≤
  /// ρ_g} Σ_{k<K} n[q',g,k], for every q with Ω(q) > 0 some robot can see
  /// (none when w·α ≤ 0).
  void exploration();
  /// max z_φ(0) + w·α·Σ_q Ω(q)·y[q] − λ·Σ W(e)·x[e,g,k] over moving edges
  /// (the y coefficients are set by exploration()).
  void objective();

  const Scenario& sc_;
  const Environment& env_;
  const int K_;  ///< the horizon
  Deadline deadline_;
  Encoding enc_;
  std::vector<int> robots_in_class_;  ///< N_g
  StepTable<char> reaches_horizon_;   ///< (q, 0, k)
  StepTable<char> can_be_at_;         ///< (g, q, k)
  StepTable<char> requested_at_;      ///< (h, q, k)
  StepTable<char> reaches_request_;   ///< (h, q, k)
  StepTable<char> can_be_present_;    ///< (h, q, k)
  std::vector<double> total_stock_;   ///< Σ_q B[h,q] per h
  /// (node, t) pairs collect_instance_times has been through.
  std::set<std::pair<const FormulaNode*, int>> instance_walk_visited_;
  /// (task, t) instances the formula evaluates.
  std::set<std::pair<int, int>> evaluated_instances_;
  std::vector<std::string> edge_names_;  ///< "from>to", built on first use
  /// z of (node, t), once encoded.
  std::map<std::pair<const FormulaNode*, int>, Value> formula_values_;
  /// The number of each formula node in model names ("n=").
  std::map<const FormulaNode*, int> node_numbers_;
  /// ζ of (label, capability, count, t).
  std::map<std::tuple<std::string, std::string, int, int>, Value>
      capability_predicates_;
  /// ζ of (label, resource, amount, t).
  std::map<std::tuple<std::string, int, double, int>, Value>
      resource_predicates_;
  /// (q, h, t) -> the claims consuming there: (claim column, rs_T(h)).
  std::map<std::tuple<int, int, int>, std::vector<std::pair<int, double>>>
      claims_on_stock_;
};

}  // namespace encoder
}  // namespace catlas::detail
