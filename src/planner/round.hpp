// One planning round as data handed between its stages (docs/planner.md,
// "The round"): its inputs, its budget and solver, the satisfaction bound
// and the exploration context (each made once, at its first use), and, once
// the model is built, the encoding and the ceiling.
//
// Users (besides round.cpp, which defines it): planner (plan_round.cpp,
// start.hpp); tests: planner/test_start.cpp.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/budget.hpp"
#include "planner/encoder.hpp"
#include "planner/explore/context.hpp"
#include "planner/graph_start.hpp"

namespace catlas::detail {

/// The round's solver: every solve goes to `inner`. A solve that failed
/// (kSolverFailed) is counted and the first one's reason kept (it costs that
/// candidate or bound, and the round's statistics say so); a solve stopped
/// at a limit is noted in the round's log: by time, or at its node limit
/// (work).
class RoundSolver : public MilpSolver {
 public:
  RoundSolver(MilpSolver& inner, StopLog& log) : inner_(inner), log_(log) {}
  std::string name() const override { return inner_.name(); }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override;
  int failures() const { return failures_; }
  const std::string& first_failure() const { return first_; }

 private:
  MilpSolver& inner_;
  StopLog& log_;
  int failures_ = 0;
  std::string first_;
};

/// One round of plan_round on the whole formula. The references must outlive
/// it; the budget's clock starts when it is made.
class Round {
 public:
  /// `known_bound`: the satisfaction bound when the caller has computed it
  /// (the until cases compute every case's first), else null.
  Round(const Scenario& scenario, const Eigen::MatrixXd& stocks,
        const Eigen::VectorXd& omega, const PlannerOptions& options,
        MilpSolver& backend, const std::optional<double>* known_bound);
  Round(const Round&) = delete;
  Round& operator=(const Round&) = delete;

  /// satisfaction_bound(scenario, stocks) (its solves stop at their node
  /// limits, the round's limit the net), computed at the first call or
  /// handed over at construction.
  std::optional<double> satisfaction_bound();

  /// The exploration searches' context (distances, sight, tasks) for the
  /// round's scenario, stocks and Ω, made at the first call and shared by
  /// every search of the round.
  const ExploreContext& explore();
  /// The exploration context when a search has made it, else null.
  const ExploreContext* explore_if_made() const {
    return explore_ ? &*explore_ : nullptr;
  }

  /// Whether exploration has weight in the objective (α·w > 0).
  bool exploring() const {
    return options.encoder.alpha * options.encoder.exploration_weight > 0;
  }
  /// The solver's relative gap, which ends the searches at the ceiling.
  double gap() const { return options.solver.mip_gap; }
  /// The built encoding (the caller checks `built` first).
  const Encoding& enc() const { return *built; }

  const Scenario& sc;
  const Eigen::MatrixXd& stocks;
  const Eigen::VectorXd& omega;
  const PlannerOptions& options;
  const RoundBudget budget;
  RoundSolver solver;
  /// The start on the graph, when the round made one (graph_first).
  std::optional<GraphCandidate> graph;
  /// The model, once built.
  std::optional<Encoding> built;
  /// The satisfaction bound of the built model and the objective's ceiling.
  std::optional<double> bound;
  double ceiling = 0;

 private:
  std::optional<std::optional<double>> bound_;
  std::optional<ExploreContext> explore_;
};

}  // namespace catlas::detail
