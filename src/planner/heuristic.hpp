// Constructive plans used as MIP starts (docs/formulation.md section 13).
#pragma once

#include <Eigen/Core>
#include <map>
#include <vector>

#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/encoder.hpp"

namespace catlas {

/// Every robot waits at its start for the whole horizon. Robots whose start
/// has no self-loop cannot wait: the result is then empty (no robots).
Plan waiting_plan(const Scenario& scenario);

/// Greedy delivery routes for task instances with fixed start times (task id
/// -> t): robots are assigned, scarcest need first, as the nearest free robots
/// with each capability a task needs at every state of its region by t; then
/// pickups are inserted one at a time, each the (robot, stocked state,
/// position) with the most requested amount per unit of added travel time
/// (amount / rs(h), within the robot's capacity) that still arrives by t.
/// Free robots become couriers to any region. Then relays, one at a time:
/// a robot bound for a region state whose task starts later is routed
/// through the state of a task that starts earlier and requests the same
/// resources, right after some of its pickups, and waits there until that
/// task's start t_S (its load counts toward the resource predicate
/// `s[q,h,t_S] >= rs(h)` while the claim consumes only `z·rs(h)`; the rest
/// goes on), provided it still arrives by its own task's start; the (state,
/// robot, position) that brings the most (amount / rs(h), up to rs(h) in all
/// per state) per unit of added travel time first. With equal starts there
/// are no relays. Routes follow shortest paths; a robot waits at the last
/// state of its route that can wait (after its relay stop). One plan of
/// timelines (no carries, no claims) per variant: all tasks equal, then each
/// task first in turn. Plans that cannot be built are left out.
std::vector<Plan> delivery_routes(const Scenario& scenario,
                                  const Eigen::MatrixXd& stocks,
                                  const std::map<int, int>& starts);

/// A safety margin against a belief that over-estimates, in two phases.
/// (1) Top-up: every chain of carries of a robot (each leaving from where the
/// previous one landed) that ends at a region state takes along, within
/// capacity, the stock of the resources requested there that lies at the
/// chain's departure states and that nothing in the plan uses later
/// (min over k' ≥ t of the replayed stock). (2) Detours: where a robot,
/// after its chain's last pickup at p (time tp), lands at the region state r
/// and is there again at tw before its next carry, the stretch is replaced by
/// shortest paths p → s → r through the non-region state s with the most
/// spare stock of r's resources that still arrives by tw, taking that stock
/// along, and a wait at r until tw (which improve_exploration may turn into
/// a walk again).
/// Region states are never thinned. Each change is kept only if the monitor,
/// on `stocks`, finds the plan feasible with no less J_sat, and its
/// exploration value on `omega` is no less; the input plan is returned when
/// nothing holds.
Plan add_margin(const Scenario& scenario, const Plan& plan,
                const Eigen::MatrixXd& stocks, const Eigen::VectorXd& omega);

/// A safety margin spread over the claims, on the robot flows of an optimal
/// `solution` of `encoding`: robot flows, integer and binary columns (window
/// choices, predicates) and exploration stay at their values; resource
/// flows r, stocks s, claims and the continuous formula columns are free,
/// J_sat may not drop (z_φ ≥ its value, weighted 10⁴ in the objective), and
/// an LP (a MILP for indivisible resources) maximises m + 0.01·mean_i e_i
/// over s[q,h,t] ≥ rs(h)·(1 + m) and s[q,h,t] ≥ rs(h)·(1 + e_i), m, e_i ∈
/// [0,1], for every state q of a resource predicate ζ[π,h,t] that is true
/// and that a claim with credit at t relies on. The belief's spare stock
/// moves along the robots' paths so that the claim with the least relative
/// surplus gets the most, and a claim the formula does not count (an F
/// instance not chosen) no longer consumes stock. Returns `solution` itself
/// when there is nothing to protect or the solve fails.
std::vector<double> spread_margin(const Scenario& scenario,
                                  const Encoding& encoding,
                                  const std::vector<double>& solution,
                                  const SolverOptions& options,
                                  MilpSolver& solver);

/// Local search on exploration: every stretch in which a robot waits at one
/// state (k0..k1) is replaced, one at a time, by a greedy walk that leaves the
/// state and is back by k1 (or, for the final stretch, ends anywhere it can
/// wait), heading each time for the state that adds the most uncertainty Ω
/// per unit of travel time (states within the class's sensor radius of the
/// walk count as observed). A change is kept only if the monitor, run on
/// `stocks`, still finds the plan feasible with no less satisfaction.
Plan improve_exploration(const Scenario& scenario, const Plan& plan,
                         const Eigen::MatrixXd& stocks,
                         const Eigen::VectorXd& omega);

}  // namespace catlas
