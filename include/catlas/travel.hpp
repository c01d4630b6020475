// Travel uncertainty in planning and execution (docs/formulation.md
// section 14): the success probability of a plan, plans whose success
// probability is at least 1 − EPS (the scenario the planner sees is
// transformed, the planner itself is not), the realisation of an iteration
// (durations, closed edges, breakdowns) and the plan as it then happens,
// and the belief over the edges' duration distributions.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"

namespace catlas {

/// Probabilities over the support of each edge's duration distribution
/// (Environment::travel(e).durations, same order), by edge; an edge without
/// a distribution has an empty entry. What the robots believe, or the truth.
using TravelLaw = std::vector<std::vector<double>>;

/// The law the robots start from: the scenario's `durations`.
TravelLaw model_law(const Scenario& scenario);
/// The law the simulator draws from: `true_durations` where given, else
/// `durations`.
TravelLaw true_law(const Scenario& scenario);

/// F_e(d) = P(D_e <= d) under `law`: 1 for an edge without a distribution
/// when d >= W(e) (it takes W(e)), 0 when d < W(e).
double duration_cdf(const Scenario& scenario, const TravelLaw& law, int edge,
                    int d);

/// The probability that `plan` is executed as planned: every traversal
/// arrives no later than planned (a robot early at a state waits there, or
/// takes longer on the edge, so that it is where the plan has it), no edge it
/// uses is closed and no robot breaks down within the horizon:
///   P = Π_traversals F_e(d) · Π_{distinct moving edges used} (1 − b_e)
///       · Π_robots (1 − f_g)^K,
/// exact under the independence of section 14 (durations per traversal,
/// closures per edge and iteration, breakdowns per robot and step). A plan
/// executed as planned achieves at least its planned J_sat on the stocks it
/// planned on (the formula has no negation: robots earlier at a state and
/// loads earlier at a state only raise the predicates). 1 when the scenario
/// has no travel uncertainty. Throws InternalError for a plan whose
/// timelines are infeasible (monitor).
double plan_success_probability(const Scenario& scenario, const Plan& plan,
                                const TravelLaw& law);

/// The duration the planner plans each edge on: W(e) replaced by `steps[e]`
/// (>= 1), or the edge left out (`steps[e]` = 0: closed to the plan).
/// Everything else is kept; a plan of the transformed scenario is a plan of
/// the original one (its moves take durations the monitor accepts there).
/// Self-loops are never changed. Precondition (checked): one entry per edge.
Scenario travel_scenario(const Scenario& scenario,
                         const std::vector<int>& steps);

/// How plan_with_travel_risk searches the durations it plans on.
struct TravelRiskOptions {
  double eps = 0;  ///< EPS: plan success probability >= 1 − EPS, 0 <= EPS < 1
  /// Enumerate every choice of duration or closure per uncertain edge when
  /// there are at most this many combinations; otherwise the ladder.
  int exhaustive_limit = 32;
  /// At most this many planning rounds on the ladder.
  int max_rounds = 12;
};

/// The chance-constrained round and how it was found.
struct TravelPlanning {
  /// The round chosen: its plan (valid for the original scenario), J_sat
  /// and statistics; `plan.statistics["travel"]` holds the figures below.
  PlanningResult round;
  double success_probability = 1;  ///< plan_success_probability of the plan
  bool met = true;                 ///< success_probability >= 1 − EPS
  /// The level δ of the ladder chosen (-1 when the choices were
  /// enumerated or the scenario has no travel uncertainty).
  double level = -1;
  std::vector<int> steps;  ///< the durations planned on, by edge (0 closed)
  int rounds = 0;          ///< planning rounds made
  double seconds = 0;      ///< their build and solve time
};

/// Plans one round so that the plan succeeds with probability at least
/// 1 − EPS (plan_success_probability under `law`), maximising J_sat first:
/// each uncertain edge e (a distribution or b_e > 0) is planned on a
/// duration d of its support (W(e) without a distribution), or closed. With
/// at most `exhaustive_limit` combinations every combination is a round;
/// otherwise a ladder: at level δ every edge takes the shortest d with
/// g_e(d) = (1 − b_e)·F_e(d) >= 1 − δ and is closed when none has, the
/// levels being 0 and the values 1 − g_e(d) up to EPS, searched from the
/// top one down by bisection for the highest level whose plan has success
/// probability >= 1 − EPS (J_sat grows and the success probability falls
/// with the level). Of the rounds whose plan meets 1 − EPS the one with the
/// highest J_sat is chosen, then the highest objective, then the highest
/// success probability; when none meets it, the one with the highest
/// success probability (`met` false). Without travel uncertainty this is
/// plan_round itself. Every plan is re-scored by the monitor on the
/// original scenario (InternalError if it disagrees).
TravelPlanning plan_with_travel_risk(const Scenario& scenario,
                                     const Eigen::MatrixXd& stocks,
                                     const Eigen::VectorXd& omega,
                                     const PlannerOptions& options,
                                     MilpSolver& solver, const TravelLaw& law,
                                     const TravelRiskOptions& risk);

/// One round as `catlas plan` and Python's catlas.plan make it: with travel
/// uncertainty in the scenario, plan_with_travel_risk at `travel_risk` (below
/// 0: the nominal weights) on the scenario's own law, its TravelPlanning
/// left in `travel`; otherwise plan_round, `travel` left empty.
PlanningResult plan_one_round(const Scenario& scenario,
                              const Eigen::MatrixXd& stocks,
                              const Eigen::VectorXd& omega,
                              const PlannerOptions& options, double travel_risk,
                              std::optional<TravelPlanning>& travel);

// --- execution that samples (docs/formulation.md section 14, "Execution") ---

/// What the world holds for one iteration: which edges are closed, when each
/// robot breaks down, and the durations of the traversals. Drawn once per
/// iteration from the run's random source (draw_travel); the same draw gives
/// the same outcomes to every plan executed in it (a repaired plan meets
/// the same closed edges, breakdowns and, traversal by traversal, the same
/// random numbers).
struct TravelDraw {
  std::vector<char> closed;    ///< by edge: closed for this iteration
  std::vector<int> breakdown;  ///< by robot: the step F of its breakdown,
                               ///< K + 1 for none within the horizon
  std::uint64_t seed = 0;      ///< of the traversals' durations
  TravelLaw law;               ///< the law the durations are drawn from
  /// The duration of robot `robot`'s traversal number `n` (from 0, in the
  /// order it departs) along `edge`: the law's quantile of a uniform number
  /// that depends on (seed, robot, n) only; W(e) for an edge without a
  /// distribution.
  int duration(const Scenario& scenario, int robot, int n, int edge) const;
};

/// Draws an iteration's outcomes from `rng`, in a fixed order: one 64-bit
/// seed of the durations, then one uniform number per edge that may be
/// blocked (closed when below b_e, edges by index), then one per robot of a
/// class that may fail (breakdown step F = 1 + ⌊ln u / ln(1 − f)⌋, the
/// geometric law of section 14, robots by index); the durations are drawn
/// from `law` (the truth). Draws nothing (an empty draw) when the scenario
/// has no travel uncertainty, so that a run without it is unchanged.
TravelDraw draw_travel(const Scenario& scenario, const TravelLaw& law,
                       std::mt19937_64& rng);

/// One traversal as it happened.
struct Traversal {
  int robot = -1;  ///< scenario robot index
  int edge = -1;
  int t = 0;          ///< departure
  int steps = 0;      ///< the duration drawn (known at arrival)
  int planned = 0;    ///< the steps the plan gave it
  bool late = false;  ///< arrived after the plan's arrival
};

/// What happened on the way, besides the executed plan.
struct TravelEvents {
  /// Every traversal started, in robot order, then time; those interrupted
  /// by a breakdown are left out (their duration is never seen).
  std::vector<Traversal> traversals;
  /// (robot, edge, time): a robot found the edge closed and stayed.
  struct Closed {
    int robot = -1;
    int edge = -1;
    int t = 0;
  };
  std::vector<Closed> closed;
  /// (robot, step) of the breakdowns within the horizon.
  std::vector<std::pair<int, int>> breakdowns;
  int late = 0;  ///< traversals that arrived later than planned
  /// The first time the execution departs from the plan: a robot not at a
  /// state the plan has it at (late, stopped at a closed edge, broken
  /// down); -1 when it is executed as planned.
  int deviation = -1;
  bool as_planned() const { return deviation < 0; }
};

/// A plan as it happens under a draw.
struct Realisation {
  /// The plan's timelines as they happen, its carries at their real
  /// departures (those of moves not made left out), `failed` set for a
  /// robot that broke down, claims unchanged; executed against the truth
  /// by execute_plan afterwards.
  Plan plan;
  TravelEvents events;
};

/// How `plan` happens under `draw` (docs/formulation.md section 14): each
/// robot follows its moves in order; it departs at the plan's time, or when
/// it arrives if later (a late robot goes on late); a move along a closed
/// edge is not made, and the robot stays where it is to K; a traversal takes
/// the drawn duration D: late when the plan's arrival is earlier, it
/// arrives when it arrives (on the edge still at K if it has not); early, it
/// waits at the state it reached when it can (a self-loop there, and at a
/// state that is not an exchange state no load), else it takes the smallest
/// duration >= D the edge allows that is not early; a robot that breaks down
/// at F stays from F on where it is, and departs no more. The realisation of
/// a plan whose moves already take the drawn durations is that plan.
/// Throws InternalError for a plan with infeasible timelines.
Realisation realise_plan(const Scenario& scenario, const Plan& plan,
                         const TravelDraw& draw);

/// The events as a result file records them (names, not indices):
/// {"as_planned", "deviation" (or null), "traversals", "late", "closed":
/// [{"robot", "edge": [u, v], "t"}], "breakdowns": [{"robot", "t"}]}.
nlohmann::json travel_events_json(const Scenario& scenario,
                                  const TravelEvents& events);

/// Whether `eps` is an allowed travel risk: 0 <= EPS < 1.
inline bool valid_travel_risk(double eps) { return eps >= 0 && eps < 1; }

}  // namespace catlas
