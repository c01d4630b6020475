// One planning round: encode, solve, decode, and re-score with the monitor.
#pragma once

#include <Eigen/Core>
#include <string>

#include "catlas/encoder.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"

namespace catlas {

/// How to plan one round.
struct PlannerOptions {
  EncoderOptions encoder;
  SolverOptions solver;
  std::string write_lp;   ///< write the model as LP here (empty: don't)
  std::string write_mps;  ///< write the model as MPS here (empty: don't)
  /// Build a constructive plan first and hand it to the solver as a MIP start.
  bool heuristic_start = true;
};

/// What a round produced. `plan` is set when solve.status has a solution.
struct PlanningResult {
  Plan plan;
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
  double heuristic_satisfaction = -1;  ///< J_sat of the MIP start, -1 if none
};

/// Plans one round on stocks B (H×Q) and uncertainty map Ω. Every plan is
/// re-scored by the monitor against B: an infeasible plan, or a monitor
/// J_sat below the MILP's by more than 1e-6, throws InternalError.
PlanningResult plan_round(const Scenario& scenario,
                          const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options, MilpSolver& solver);

/// Same with a CBC solver.
PlanningResult plan_round(const Scenario& scenario,
                          const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options);

/// Uniform Ω = 1/|Q|.
Eigen::VectorXd uniform_omega(const Scenario& scenario);

}  // namespace catlas
