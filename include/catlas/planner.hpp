// One planning round: encode, solve, decode, and re-score with the monitor.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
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

/// Stocks from JSON `{"h1": {"q9": 10, ...}, ...}` (the scenario's `truth`
/// format; missing entries are 0). Throws InputError ("stocks.*") with the
/// JSON path on unknown names, non-numbers, negative or (for indivisible
/// resources) fractional amounts.
Eigen::MatrixXd stocks_from_json(const Scenario& scenario,
                                 const nlohmann::json& j,
                                 const std::string& file);
/// Reads a stocks file (see stocks_from_json).
Eigen::MatrixXd load_stocks(const Scenario& scenario, const std::string& path);
/// Reads an uncertainty map `{"q1": 0.2, ...}` (missing states 0), normalised
/// to sum 1. Throws InputError ("omega.*") on unknown states, negative
/// weights or an all-zero map.
Eigen::VectorXd load_omega(const Scenario& scenario, const std::string& path);

/// Uniform Ω = 1/|Q|.
Eigen::VectorXd uniform_omega(const Scenario& scenario);

}  // namespace catlas
