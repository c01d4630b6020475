// One planning round: encode, solve, decode, and re-score with the monitor.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/stocks.hpp"

namespace catlas {

/// Weights and switches of the encoding.
struct EncoderOptions {
  double alpha = 1.0;  ///< α, the exploration weight of this round
  double exploration_weight = 1.0;  ///< w: objective J_sat + w·α·J_exp
  double travel_penalty = 0.0;  ///< λ: − λ·Σ W(e)·x over moving edges
  /// Restrict each listed task instance: task id -> the only start times
  /// allowed (others are fixed to 0). Empty: no restriction.
  std::unordered_map<int, std::vector<int>> allowed_starts;
  /// Branch on the switch of every until evaluated at time 0 first: the
  /// binaries β_s that pick its window s (the max over the windows,
  /// docs/formulation.md section 6) get branching priority 1, so that the
  /// solver's search splits on the switch time before anything else (a hint
  /// to the solver; the model is the same).
  bool until_switch_first = false;
};

/// When a round makes its start on the graph, before it builds the model:
/// a start that meets the ceiling there proves the round without the model.
enum class GraphFirst {
  kAuto,    ///< when the model would be large (kGraphFirstColumns columns)
  kAlways,  ///< every round that can (no travel penalty, no exchange states)
  kNever,   ///< the model first, as for a small model
};

/// How to plan one round.
struct PlannerOptions {
  EncoderOptions encoder;
  SolverOptions solver;
  std::string write_lp;   ///< write the model as LP here (empty: don't)
  std::string write_mps;  ///< write the model as MPS here (empty: don't)
  /// Build a constructive plan first and hand it to the solver as a MIP start.
  bool heuristic_start = true;
  /// Whether the start is first made on the graph (GraphFirst).
  GraphFirst graph_first = GraphFirst::kAuto;
  /// A round that only needs J_sat at its best (a repair round): a start
  /// whose J_sat reaches the satisfaction bound is the round's plan, without
  /// the earlier-starts search or the exact solve (status feasible when its
  /// objective, J_exp included, is below the ceiling; `stopped_by` work).
  bool settle_at_satisfaction_bound = false;
  /// A round that only needs to beat its start (a repair round): the start
  /// is handed to the solver as its incumbent (for CBC a cutoff, without its
  /// feasibility pump and root cuts), so that the exact solve's node limit
  /// is spent on plans better than the start, and a node limit (if set) is
  /// capped by the model's size, at most 2·10⁵ / columns (a node's LP grows
  /// with the model), so that the solve stops at its work on every machine.
  bool start_as_incumbent = false;
  /// Split the round by the switch times of an until the formula evaluates
  /// at time 0 only (reached through ∧ and ∨; at most 40 switch times):
  /// one round per switch time, the best ceiling first, the others pruned
  /// by their ceilings; exact, as z(ψ1 U[a,b] ψ2) = max_c z(ψ1 U[c,c] ψ2)
  /// (docs/formulation.md section 6, "Until cases"). Not with write_lp or
  /// write_mps, which write the whole model.
  bool until_cases = true;
  /// With until_cases and heuristic_start: before a second case is solved
  /// (before the first when the top two ceilings tie), the whole model's
  /// exact solve from the whole formula's start, branching
  /// on the until's switch first (EncoderOptions::until_switch_first) within
  /// a node budget (200 nodes, not a time). Proven, it settles the round;
  /// otherwise its bound holds for every case and caps their ceilings, so
  /// that fewer are solved. Off, only each case's own ceiling and the whole
  /// start's prune them.
  bool until_whole_search = true;
  /// With until_cases: before the cases are solved, each case's LP bound
  /// (the LP relaxation of the whole model with the until kept to the
  /// case's window, MilpSolver::relaxation_bounds; one LP after the other
  /// from the last basis where the backend can) caps its ceiling, so that
  /// the cases no better than the best plan are pruned and the rest are
  /// solved best bound first (docs/formulation.md section 6, "Until
  /// cases"). A backend without LP bounds (cbc-program) leaves the ceilings
  /// as they are.
  bool until_lp_bounds = true;
  /// Leave out of the model the robots that can add nothing to the
  /// objective (no exploration term, no capability a task names, no
  /// capacity for a resource a task names, a self-loop at the start) and put
  /// them back in the plan waiting at their starts: exact, the same optimum
  /// on a model without their flows (docs/formulation.md section 6,
  /// "Robots the objective cannot see"). The plan's statistics list them
  /// (`idle_robots`). Not with write_lp or write_mps, which write the whole
  /// model.
  bool leave_out_idle_robots = true;
};

/// What a round produced. `plan` is set when solve.status has a solution;
/// `plan.status` is the round's status: the solve's (to_string), or
/// "solver_failed" when the exact solve failed and the round fell back on
/// its start or the waiting plan (solve.status then kFeasible; without
/// either there is no plan).
struct PlanningResult {
  Plan plan;
  /// Why the round's status is not the solve's: the solver's reason for
  /// failing (empty otherwise).
  std::string reason;
  SolveResult solve;
  MonitorReport check;           ///< the monitor's verdict on `plan`
  double milp_satisfaction = 0;  ///< z_φ(0) in the solver's solution
  double satisfaction = 0;       ///< the monitor's J_sat of the plan
  double exploration = 0;        ///< J_exp of the plan
  int variables = 0;
  int rows = 0;
  int integers = 0;
  double build_seconds = 0;
  double solve_seconds = 0;
  double heuristic_seconds = 0;
  double margin_seconds = 0;  ///< spread_margin and add_margin, after the solve
  double heuristic_satisfaction = -1;  ///< J_sat of the MIP start, -1 if none
  double satisfaction_bound = 1;       ///< the resource bound (1 if none)
};

/// Columns of the estimated model (estimate_model_size, catlas/limits.hpp)
/// from which GraphFirst::kAuto makes the start on the graph before the
/// model.
inline constexpr double kGraphFirstColumns = 1.5e6;

/// Whether a round of `scenario` makes its start on the graph first: with a
/// start asked for, no model to write (write_lp, write_mps), no travel
/// penalty, no exchange states (whose class-level balance the graph's
/// completion does not follow) and the round on the graph within the memory
/// limit (estimate_graph_round_bytes), when
/// options.graph_first is kAlways, or kAuto and the model is estimated at
/// kGraphFirstColumns columns or more. Such a round checks the model's size
/// against the memory limit only when it has to build the model.
bool graph_first(const Scenario& scenario, const PlannerOptions& options);

/// The stronger of two `stopped_by` words of a round's statistics
/// (docs/plan-format.md): "time_limit", then "memory_limit", then "work",
/// then none (""); a on a tie.
inline std::string stronger_stopped_by(const std::string& a,
                                       const std::string& b) {
  auto rank = [](const std::string& why) {
    return why == "time_limit"     ? 3
           : why == "memory_limit" ? 2
           : why == "work"         ? 1
                                   : 0;
  };
  return rank(b) > rank(a) ? b : a;
}

/// Plans one round on stocks B (H×Q) and uncertainty map Ω. Every plan is
/// re-scored by the monitor against B: an infeasible plan, or a monitor
/// J_sat below the MILP's by more than 1e-6, throws InternalError. A round
/// that made its start on the graph (graph_first) and is proven by it
/// builds no model (statistics: model_built false, no columns); one whose
/// model then exceeds the memory limit (check_model_size) returns that start
/// as `feasible` with the reason, or, without a start, throws InputError
/// limit.memory. With options.until_cases, a formula with an until at time
/// 0 is planned one switch time at a time (max_c J(φ_c), the optimum of the
/// whole), its statistics naming the cases (`until_cases`).
PlanningResult plan_round(const Scenario& scenario,
                          const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options, MilpSolver& solver);

/// Same with make_solver(options.solver): CBC, each solve in a child process
/// unless options.solver.isolate is false.
PlanningResult plan_round(const Scenario& scenario,
                          const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options);

}  // namespace catlas
