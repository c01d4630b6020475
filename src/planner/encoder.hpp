// CaTL + resources to a MILP (docs/formulation.md sections 3-8): the encoder.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include "catlas/milp.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"

namespace catlas {

/// A value in [0,1] of the encoding: a constant, or a column of the model.
struct Value {
  int var = -1;         ///< column index, or -1 for a constant
  double constant = 0;  ///< used when var < 0
  bool is_constant() const { return var < 0; }
};

/// A task instance (task started at t) and its credit column.
struct TaskInstance {
  int task = 0;
  int t = 0;
  Value value;  ///< z_T(t); for resource tasks this is the claim
};

/// How an auxiliary column of the formula encoding takes its value from the
/// columns it bounds (used to turn a plan into a complete MIP start).
struct Derivation {
  enum class Kind {
    kMean,  ///< var ≤ constant + Σ w·operand (∧, G, task value, U window)
    kMax,   ///< var ≤ max operand via β (binary) and u columns
    kCapability,  ///< ζ[π,c,t]: n[q,c,t] ≥ count ∀q ∈ region
    kResource,    ///< ζ[π,h,t]: s[q,h,t] ≥ amount ∀q ∈ region
    kClaim,       ///< z_T(t) of a resource task: ≤ bound, consumes
  };
  Kind kind = Kind::kMean;
  int var = -1;
  double constant = 0;
  std::vector<std::pair<Value, double>>
      operands;              ///< mean: (value, w); max: (value, ·)
  std::vector<int> beta, u;  ///< max: one of each per operand
  std::vector<int> region;   ///< predicates, claims
  std::vector<int> classes;  ///< capability: classes having c
  double threshold = 0;      ///< count or amount
  int resource = -1;
  int t = 0;
  int task = -1;  ///< claim
  Value bound;    ///< claim: the task's value bound
};

/// The model and the maps from model columns back to plan quantities.
struct Encoding {
  MilpModel model;
  int horizon = 0;  ///< K
  int num_states = 0, num_edges = 0, num_classes = 0, num_resources = 0;
  /// x[e,g,k] column or -1: index ((e·G + g)·(K+1) + k).
  std::vector<int> x;
  /// Resource flows: one entry per carrier group per (e,h,k).
  struct Flow {
    int edge, resource, k, var;
    bool uniform_group;  ///< carried by uniform-capacity classes (else
                         ///< per-resource)
  };
  std::vector<Flow> flows;
  /// s[q,h,k] column or -1 (then the stock is `stock_constant`):
  /// ((q·H+h)·(K+1)+k).
  std::vector<int> s;
  std::vector<double> stock_constant;
  std::vector<TaskInstance>
      instances;           ///< every task instance with a column or constant
  std::vector<int> y;      ///< y[q] column or -1
  Value satisfaction;      ///< z_φ(0)
  Eigen::MatrixXd stocks;  ///< B[h,q], the stocks relied on
  Eigen::VectorXd omega;   ///< Ω
  EncoderOptions options;
  std::vector<Derivation> derivations;  ///< in creation order
  /// Counts for reporting.
  int num_predicates = 0;

  int x_index(int e, int g, int k) const {
    return (e * num_classes + g) * (horizon + 1) + k;
  }
  int s_index(int q, int h, int k) const {
    return (q * num_resources + h) * (horizon + 1) + k;
  }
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
Encoding encode(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                const Eigen::VectorXd& omega, const EncoderOptions& options);

/// κ a class-g robot contributes for resource h in capacity rows: the
/// scenario's κ, floored for the per-resource capacity of an indivisible
/// resource (whole units must fit each robot). Uniform budgets stay as given;
/// the encoder adds Σ_{h indivisible} r_h ≤ Σ_g ⌊κ_g⌋·x_g for them.
inline double effective_capacity(const Scenario& sc, int g, int h) {
  const Capacity& c = sc.classes.at(g).capacity;
  double kappa = c.of(h);
  if (!c.uniform && !sc.resources.at(h).divisible)
    kappa = std::floor(kappa + 1e-9);
  return kappa;
}

/// A complete assignment of the model's columns that represents `plan`
/// (robot flows from the timelines, resource flows from the carries, stocks
/// replayed, each claim paid as far as the stocks and predicates allow, every
/// formula column at its largest feasible value), for use as a MIP start.
/// Returns an empty vector if the plan uses a move or flow the model does not
/// have, or picks up more than lies there.
std::vector<double> assignment_from_plan(const Scenario& scenario,
                                         const Encoding& encoding,
                                         const struct Plan& plan);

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

}  // namespace catlas
