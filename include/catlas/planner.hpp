// One planning round: encode, solve, decode, and re-score with the monitor.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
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
  double margin_seconds = 0;  ///< spread_margin and add_margin, after the solve
  double heuristic_satisfaction = -1;  ///< J_sat of the MIP start, -1 if none
  double satisfaction_bound = 1;       ///< the resource bound (1 if none)
};

/// The resource bound: an upper bound on J_sat from the stocks alone, for a
/// formula that is an ∧ (mean) or ∨ (max) of operands of which some are
/// `F[a,b] T` with resources (other operands count 1). With S_h = Σ_q B[h,q]
/// and u_ih = rs_i(h)·|R_i| it is the optimum of the small MILP
///   max mean_i z_i,  (1 + |rs_i|)·z_i − Σ_h ζ_ih ≤ 1,  z ∈ [0,1],
///   Σ_i u_ih·z_i ≤ S_h  (claims consume z·rs at every region state),
///   ζ_ih ∈ {0,1}, and ζ_ih = 0 where u_ih > S_h (a resource predicate needs
///   rs at every state of the region at once).
/// For ∨ the max of the single-task bounds. It ignores travel, time and
/// capacity, so no plan can beat it. nullopt for other shapes or without
/// resource tasks.
std::optional<double> satisfaction_bound(const Scenario& scenario,
                                         const Eigen::MatrixXd& stocks,
                                         MilpSolver& solver);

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
/// An uncertainty map from JSON `{"q1": 0.2, ...}` (missing states 0),
/// normalised to sum 1. Throws InputError ("omega.*", JSON path, in `file`) on
/// unknown states, negative weights or an all-zero map.
Eigen::VectorXd omega_from_json(const Scenario& scenario,
                                const nlohmann::json& j,
                                const std::string& file);
/// Reads an uncertainty map file (see omega_from_json).
Eigen::VectorXd load_omega(const Scenario& scenario, const std::string& path);

/// Stocks as JSON in the format stocks_from_json reads (zero entries left out;
/// amounts printed to full precision, so they read back exactly).
nlohmann::json stocks_to_json(const Scenario& scenario,
                              const Eigen::MatrixXd& stocks);
/// An uncertainty map as JSON `{state: weight}` (zero weights left out), the
/// format load_omega reads.
nlohmann::json omega_to_json(const Scenario& scenario,
                             const Eigen::VectorXd& omega);

/// Uniform Ω = 1/|Q|.
Eigen::VectorXd uniform_omega(const Scenario& scenario);

}  // namespace catlas
