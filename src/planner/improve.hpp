// Improvers: changes to a plan that keep what it achieves (docs/planner.md,
// "The round"). Every change is accepted by one rule, Acceptance
// (improve.cpp); the margin improver (margin.cpp) is declared here, the
// exploration improvers in planner/explore/explore.hpp.
//
// Users (besides improve.cpp, which defines it): planner (explore/accept.hpp,
// explore/explore.cpp, margin.cpp, plan_round.cpp); tests:
// planner/test_margin.cpp, planner/test_pipeline.cpp.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"
#include "check/schedule_monitor.hpp"
#include "plan/schedule.hpp"
#include "planner/deadline.hpp"
#include "planner/decoder.hpp"

namespace catlas::detail {

struct ExploreContext;

/// The rule every improver's change must pass: on the planning stocks the
/// monitor finds the plan feasible, its J_sat is no lower than
/// min_satisfaction and its J_exp (on Ω) no lower than min_exploration, both
/// within 1e-9.
class Acceptance {
 public:
  Acceptance(const Scenario& scenario, const Eigen::MatrixXd& stocks,
             const Eigen::VectorXd& omega, double min_satisfaction,
             double min_exploration);
  /// The floors at `plan`'s own values; nullopt when the monitor finds
  /// `plan` infeasible on `stocks`.
  static std::optional<Acceptance> no_worse_than(const Scenario& scenario,
                                                 const Eigen::MatrixXd& stocks,
                                                 const Eigen::VectorXd& omega,
                                                 const Schedule& plan);

  bool accepts(const Schedule& plan) const;
  /// accepts, with `plan`'s J_exp on Ω already known: `exploration`.
  bool accepts(const Schedule& plan, double exploration) const;
  /// J_exp of the plans to accept from `sight` (sight_table; it must outlive
  /// the rule) instead of a hop search at every step: the same values.
  void use_sight(const SightTable& sight) { sight_ = &sight; }
  double min_satisfaction() const { return min_satisfaction_; }
  double min_exploration() const { return min_exploration_; }
  /// A local search keeps what it gained: later changes must keep it too.
  void raise_exploration(double floor) { min_exploration_ = floor; }

  const Scenario& scenario() const { return scenario_; }
  const Eigen::MatrixXd& stocks() const { return stocks_; }
  const Eigen::VectorXd& omega() const { return omega_; }

 private:
  const Scenario& scenario_;
  const Eigen::MatrixXd& stocks_;
  const Eigen::VectorXd& omega_;
  const SightTable* sight_ = nullptr;
  double min_satisfaction_;
  double min_exploration_;
};

/// Margin improver, against a belief that over-estimates: top-ups (chains of
/// carries ending at a region take along spare stock of what is requested
/// there), then detours through spare stock where a robot has time, each
/// followed by improve_exploration (planner/explore/explore.hpp). Each phase's
/// change is kept only when Acceptance::no_worse_than(plan) accepts it; a
/// failed top-up returns `plan` (docs/planner.md, "Delivery margin").
/// `context`: the round's exploration context for the same scenario, stocks
/// and Ω, when it has one; else one is made at the first detour.
Schedule add_margin(const Scenario& scenario, const Schedule& plan,
                    const Eigen::MatrixXd& stocks, const Eigen::VectorXd& omega,
                    const ExploreContext* context = nullptr);

/// The margin's first phase alone: the top-ups of add_margin, kept when
/// Acceptance::no_worse_than(plan) accepts them (else `plan`). Its cost grows
/// with the plan's shipments, not with the map: the margin of a plan made at
/// scale, where the detours' walks would search states × horizon per robot.
Schedule add_top_ups(const Scenario& scenario, const Schedule& plan,
                     const Eigen::MatrixXd& stocks,
                     const Eigen::VectorXd& omega);

}  // namespace catlas::detail
