// Planning with a travel risk (docs/formulation.md section 14,
// "Planning with a travel risk"): the success probability of a plan and the
// search over the durations the planner plans on. The planner is not
// changed: it plans on a transformed scenario.
#include "catlas/travel.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "catlas/error.hpp"
#include "catlas/monitor.hpp"
#include "catlas/tolerance.hpp"
#include "check/replay.hpp"

namespace catlas {

namespace {

namespace check = detail::check;

TravelLaw law_of(const Scenario& sc, bool truth) {
  TravelLaw law(sc.env.num_edges());
  if (!sc.env.has_travel()) return law;
  for (int e = 0; e < sc.env.num_edges(); ++e) {
    const EdgeTravel& t = sc.env.travel(e);
    if (truth) {
      law[e] = t.true_probabilities();
    } else {
      for (const DurationOutcome& o : t.durations) law[e].push_back(o.p);
    }
  }
  return law;
}

// Which problems of a resolved plan make its moves unusable.
bool timeline_problem(const std::string& id) {
  return id != "monitor.capacity" && id != "monitor.indivisible" &&
         id != "monitor.carry_amount" && id != "monitor.unknown_resource";
}

}  // namespace

TravelLaw model_law(const Scenario& sc) { return law_of(sc, false); }
TravelLaw true_law(const Scenario& sc) { return law_of(sc, true); }

double duration_cdf(const Scenario& sc, const TravelLaw& law, int edge, int d) {
  const EdgeTravel& t = sc.env.travel(edge);
  if (t.durations.empty()) return d >= sc.env.edge(edge).weight ? 1.0 : 0.0;
  CATLAS_CHECK(edge < static_cast<int>(law.size()) &&
                   law[edge].size() == t.durations.size(),
               "the travel law does not match the edge's durations");
  double f = 0;
  for (size_t i = 0; i < t.durations.size(); ++i)
    if (t.durations[i].steps <= d) f += law[edge][i];
  return std::min(1.0, f);
}

double plan_success_probability(const Scenario& sc, const Plan& plan,
                                const TravelLaw& law) {
  if (!sc.has_travel_uncertainty()) return 1;
  std::vector<Violation> problems;
  const check::ResolvedPlan resolved = check::resolve_plan(sc, plan, problems);
  for (const Violation& v : problems)
    if (timeline_problem(v.id))
      throw InternalError(
          "plan_success_probability: the plan's timelines "
          "are infeasible: " +
          v.to_string());
  double p = 1;
  std::vector<char> used(sc.env.num_edges(), 0);
  for (size_t j = 0; j < sc.robots.size(); ++j) {
    if (resolved.plan_robot[j] < 0) continue;
    for (const check::Move& m : resolved.trajectories[j].moves) {
      if (m.from == m.to) continue;  // a wait is certain
      const int e = sc.env.find_edge(m.from, m.to);
      CATLAS_CHECK(e >= 0, "a move along no edge");
      used[e] = 1;
      // (A move still on its edge at K: nothing depends on its arrival.)
      if (m.arrives) p *= duration_cdf(sc, law, e, m.weight);
    }
    const double f = sc.classes[sc.robots[j].cls].failure;
    if (f > 0) p *= std::pow(1 - f, sc.horizon);
  }
  for (int e = 0; e < sc.env.num_edges(); ++e)
    if (used[e]) p *= 1 - sc.env.travel(e).blocked;
  return p;
}

Scenario travel_scenario(const Scenario& sc, const std::vector<int>& steps) {
  const Environment& env = sc.env;
  CATLAS_CHECK(static_cast<int>(steps.size()) == env.num_edges(),
               "one duration per edge");
  std::vector<Edge> edges;
  std::vector<EdgeTravel> travel;
  for (int e = 0; e < env.num_edges(); ++e) {
    Edge edge = env.edge(e);
    if (edge.from != edge.to) {
      CATLAS_CHECK(steps[e] >= 0, "a duration >= 1, or 0 for closed");
      if (steps[e] == 0) continue;
      edge.weight = steps[e];
    }
    edges.push_back(edge);
    travel.push_back(env.travel(e));
  }
  Scenario out = sc;
  out.env = Environment(env.states(), std::move(edges));
  if (env.has_travel()) out.env.set_travel(std::move(travel));
  return out;
}

namespace {

// One uncertain edge's choices: durations d with their traversal success
// g = (1 − b)·F(d); closing it is always a choice too.
struct EdgeChoices {
  int edge = -1;
  std::vector<int> steps;
  std::vector<double> success;
};

std::vector<EdgeChoices> uncertain_edges(const Scenario& sc,
                                         const TravelLaw& law) {
  std::vector<EdgeChoices> out;
  for (int e = 0; e < sc.env.num_edges(); ++e) {
    const EdgeTravel& t = sc.env.travel(e);
    if (!t.given()) continue;
    EdgeChoices c;
    c.edge = e;
    if (t.durations.empty()) {
      c.steps.push_back(sc.env.edge(e).weight);
    } else {
      for (const DurationOutcome& o : t.durations) c.steps.push_back(o.steps);
    }
    for (int d : c.steps)
      c.success.push_back((1 - t.blocked) * duration_cdf(sc, law, e, d));
    out.push_back(std::move(c));
  }
  return out;
}

// ---- more reliable routes ---------------------------------------------------
// A round's plan may use an uncertain edge more often than it must (routes of
// equal J_sat differ in their success probability, which the MILP does not
// see). reroute_for_success replaces stretches of a robot's timeline by the
// most reliable walk between the same two (state, time) points, with the
// monitor as the referee.

// J_exp of a plan: Σ Ω over the states within ρ_g of a state a robot of
// class g occupies at some k < K (docs/formulation.md section 7).
double plan_exploration(const Scenario& sc, const Plan& plan,
                        const Eigen::VectorXd& omega) {
  std::vector<char> seen(sc.env.num_states(), 0);
  for (const RobotPlan& rp : plan.robots) {
    const int g = sc.find_class(rp.cls);
    for (int k = 0; k + 1 < static_cast<int>(rp.timeline.size()); ++k) {
      if (rp.timeline[k].on_edge()) continue;
      const int q = sc.env.find_state(rp.timeline[k].state);
      for (int o : states_within_hops(sc.env, q, sc.classes[g].sensor.radius))
        seen[o] = 1;
    }
  }
  double total = 0;
  for (int q = 0; q < sc.env.num_states(); ++q)
    if (seen[q]) total += omega(q);
  return total;
}

// Σ W·x of the plan's moves along moving edges: the travel the objective's
// penalty λ counts (as taken).
double plan_travel(const check::ResolvedPlan& resolved) {
  double total = 0;
  for (const check::Trajectory& traj : resolved.trajectories)
    for (const check::Move& m : traj.moves)
      if (m.from != m.to) total += m.weight;
  return total;
}

// The most reliable walk of a robot from u at t0 to v at t1 (waiting on
// self-loops; a move along e taking any duration d the edge allows, with
// factor F_e(d), times 1 − b_e for an edge no other robot uses): the
// timeline entries t0..t1 and its probability; empty when none.
struct Walk {
  std::vector<PlanStep> steps;
  double probability = 0;
};

Walk most_reliable_walk(const Scenario& sc, const TravelLaw& law, int u, int t0,
                        int v, int t1,
                        const std::vector<char>& used_by_others) {
  const Environment& env = sc.env;
  const int Q = env.num_states(), T = t1 - t0;
  std::vector<double> best((T + 1) * Q, -1);
  struct From {
    int q = -1, t = -1, edge = -1;
  };
  std::vector<From> from((T + 1) * Q);
  best[u] = 1;
  for (int t = 0; t < T; ++t)
    for (int q = 0; q < Q; ++q) {
      const double here = best[t * Q + q];
      if (here < 0) continue;
      for (int e : env.out_edges(q)) {
        const Edge& ed = env.edge(e);
        std::vector<int> durations = {ed.weight};
        for (const DurationOutcome& o : env.travel(e).durations)
          if (o.steps != ed.weight) durations.push_back(o.steps);
        for (int d : durations) {
          if (t + d > T) continue;
          double p = here;
          if (ed.from != ed.to) {
            p *= duration_cdf(sc, law, e, d);
            if (!used_by_others[e]) p *= 1 - env.travel(e).blocked;
          }
          const int at = (t + d) * Q + ed.to;
          if (p > best[at] + 1e-15) {
            best[at] = p;
            from[at] = From{q, t, e};
          }
        }
      }
    }
  Walk walk;
  if (best[T * Q + v] < 0) return walk;
  walk.probability = best[T * Q + v];
  walk.steps.assign(T + 1, PlanStep{});
  int q = v, t = T;
  while (t > 0) {
    const From f = from[t * Q + q];
    walk.steps[t] = PlanStep::at(env.state(q).id);
    for (int k = f.t + 1; k < t; ++k)
      walk.steps[k] = PlanStep::edge(env.state(f.q).id, env.state(q).id);
    q = f.q;
    t = f.t;
  }
  walk.steps[0] = PlanStep::at(env.state(u).id);
  return walk;
}

// Reroutes stretches of the plan's timelines (robot by robot, first stretch
// first, longest first) that carry nothing along the most reliable walk
// between their ends, while the plan's success probability stays below
// `target`: a reroute is kept when the monitor, on `stocks`, finds the plan
// feasible with no less J_sat, and its success probability is higher.
// Returns the number of reroutes kept; updates the round's figures.
int reroute_for_success(const Scenario& sc, const Eigen::MatrixXd& stocks,
                        const Eigen::VectorXd& omega,
                        const PlannerOptions& options, const TravelLaw& law,
                        double target, PlanningResult& round, double& success) {
  constexpr int kMaxTries = 400;
  int kept = 0, tries = 0;
  Plan& plan = round.plan;
  bool improved = true;
  while (improved && success < target && tries < kMaxTries) {
    improved = false;
    std::vector<Violation> ignored;
    const check::ResolvedPlan resolved = check::resolve_plan(sc, plan, ignored);
    for (size_t j = 0; j < sc.robots.size() && !improved; ++j) {
      const int i = resolved.plan_robot[j];
      if (i < 0) continue;
      const check::Trajectory& traj = resolved.trajectories[j];
      // The edges the other robots use.
      std::vector<char> others(sc.env.num_edges(), 0);
      for (size_t o = 0; o < sc.robots.size(); ++o)
        if (o != j)
          for (const check::Move& m : resolved.trajectories[o].moves)
            if (m.from != m.to) others[sc.env.find_edge(m.from, m.to)] = 1;
      std::vector<char> departs(sc.horizon + 1, 0);
      for (const Carry& c : plan.robots[i].carry)
        if (c.t >= 0 && c.t <= sc.horizon) departs[c.t] = 1;
      // The probability of the robot's moves within [t0, t1].
      auto stretch = [&](int t0, int t1) {
        double p = 1;
        for (const check::Move& m : traj.moves) {
          if (m.from == m.to || m.t < t0 || m.t + m.weight > t1) continue;
          const int e = sc.env.find_edge(m.from, m.to);
          p *= duration_cdf(sc, law, e, m.weight);
          if (!others[e]) p *= 1 - sc.env.travel(e).blocked;
        }
        return p;
      };
      const int K = sc.horizon;
      for (int t0 = 0; t0 < K && !improved; ++t0) {
        if (traj.at[t0] < 0 || !traj.working(t0)) continue;
        int t1 = t0;  // the stretch may not pass a departure with a load
        while (t1 < K && !departs[t1]) ++t1;
        for (; t1 > t0 && !improved; --t1) {
          if (traj.at[t1] < 0 || ++tries > kMaxTries) continue;
          const double now = stretch(t0, t1);
          if (now >= 1) continue;
          const Walk walk = most_reliable_walk(sc, law, traj.at[t0], t0,
                                               traj.at[t1], t1, others);
          if (walk.probability <= now + 1e-12) continue;
          Plan changed = plan;
          auto& timeline = changed.robots[i].timeline;
          for (int k = t0; k <= t1; ++k) timeline[k] = walk.steps[k - t0];
          const MonitorReport check = monitor_plan(sc, changed, stocks);
          if (!check.feasible ||
              check.satisfaction < round.satisfaction - kFeasibilityTol)
            continue;
          const double p = plan_success_probability(sc, changed, law);
          if (p <= success + 1e-12) continue;
          plan = std::move(changed);
          success = p;
          round.check = check;
          ++kept;
          improved = true;
        }
      }
    }
  }
  if (kept > 0) {
    std::vector<Violation> ignored;
    round.exploration = plan_exploration(sc, plan, omega);
    round.solve.objective =
        round.satisfaction +
        options.encoder.alpha * options.encoder.exploration_weight *
            round.exploration -
        options.encoder.travel_penalty *
            plan_travel(check::resolve_plan(sc, plan, ignored));
    plan.exploration = round.exploration;
    plan.objective = round.solve.objective;
  }
  return kept;
}
// ---- end more reliable routes -----------------------------------------------

struct Candidate {
  PlanningResult round;
  std::vector<int> steps;
  double level = -1;
  double success = 0;
  bool met = false;
  int rerouted = 0;
};

// Whether a is a better choice than b (see plan_with_travel_risk).
bool better(const Candidate& a, const Candidate& b) {
  constexpr double kTie = 1e-9;
  if (a.met != b.met) return a.met;
  if (!a.met) return a.success > b.success + kTie;
  if (std::abs(a.round.satisfaction - b.round.satisfaction) > kTie)
    return a.round.satisfaction > b.round.satisfaction;
  if (std::abs(a.round.solve.objective - b.round.solve.objective) > kTie)
    return a.round.solve.objective > b.round.solve.objective;
  return a.success > b.success + kTie;
}

nlohmann::json travel_statistics(const TravelPlanning& t, double eps,
                                 const char* search) {
  nlohmann::json j = {{"success_probability", t.success_probability},
                      {"rounds", t.rounds}};
  if (eps >= 0) {
    j["risk"] = eps;
    j["met"] = t.met;
    j["search"] = search;
    j["level"] = t.level >= 0 ? nlohmann::json(t.level) : nlohmann::json();
  }
  return j;
}

}  // namespace

TravelPlanning plan_with_travel_risk(const Scenario& sc,
                                     const Eigen::MatrixXd& stocks,
                                     const Eigen::VectorXd& omega,
                                     const PlannerOptions& options,
                                     MilpSolver& solver, const TravelLaw& law,
                                     const TravelRiskOptions& risk) {
  TravelPlanning out;
  if (!sc.has_travel_uncertainty()) {
    out.round = plan_round(sc, stocks, omega, options, solver);
    out.rounds = 1;
    out.seconds = out.round.build_seconds + out.round.solve_seconds;
    return out;
  }
  const double eps = risk.eps;
  CATLAS_CHECK(eps < 0 || valid_travel_risk(eps), "travel risk outside [0, 1)");
  const int E = sc.env.num_edges();
  std::vector<int> nominal(E);
  for (int e = 0; e < E; ++e) nominal[e] = sc.env.edge(e).weight;

  std::vector<Candidate> tried;
  auto evaluate = [&](const std::vector<int>& steps, double level) {
    Candidate c;
    c.steps = steps;
    c.level = level;
    c.round =
        plan_round(travel_scenario(sc, steps), stocks, omega, options, solver);
    ++out.rounds;
    out.seconds += c.round.build_seconds + c.round.solve_seconds;
    if (has_solution(c.round.solve.status)) {
      // The plan is a plan of the scenario: the monitor says so.
      const MonitorReport check = monitor_plan(sc, c.round.plan, stocks);
      if (!check.feasible ||
          std::abs(check.satisfaction - c.round.satisfaction) > kFeasibilityTol)
        throw InternalError(
            "plan_with_travel_risk: the monitor scores the plan of the "
            "transformed scenario differently on the scenario");
      c.success = plan_success_probability(sc, c.round.plan, law);
      // Below the target, routes of the same J_sat may do better.
      if (eps >= 0 && c.success < 1 - eps - 1e-12)
        c.rerouted = reroute_for_success(sc, stocks, omega, options, law,
                                         1 - eps - 1e-12, c.round, c.success);
      c.met = eps < 0 || c.success >= 1 - eps - 1e-12;
    }
    tried.push_back(std::move(c));
    return tried.back().met;
  };

  const char* search = "nominal";
  if (eps < 0) {
    evaluate(nominal, -1);
  } else {
    const std::vector<EdgeChoices> uncertain = uncertain_edges(sc, law);
    double combinations = 1;
    for (const EdgeChoices& c : uncertain)
      combinations *= static_cast<double>(c.steps.size() + 1);
    if (combinations <= risk.exhaustive_limit) {
      // Every duration or closure of every uncertain edge.
      search = "enumerated";
      std::vector<size_t> pick(uncertain.size(), 0);
      while (true) {
        std::vector<int> steps = nominal;
        for (size_t i = 0; i < uncertain.size(); ++i) {
          const EdgeChoices& c = uncertain[i];
          steps[c.edge] = pick[i] < c.steps.size() ? c.steps[pick[i]] : 0;
        }
        evaluate(steps, -1);
        size_t i = 0;
        while (i < pick.size() && ++pick[i] > uncertain[i].steps.size())
          pick[i++] = 0;
        if (i == pick.size()) break;
      }
    } else {
      // The ladder of levels δ in [0, EPS].
      search = "ladder";
      constexpr double kLevelTol = 1e-12;
      std::vector<double> levels = {0};
      for (const EdgeChoices& c : uncertain)
        for (double g : c.success)
          if (1 - g >= 0 && 1 - g <= eps + kLevelTol)
            levels.push_back(std::max(0.0, 1 - g));
      std::sort(levels.begin(), levels.end());
      levels.erase(std::unique(levels.begin(), levels.end(),
                               [](double a, double b) {
                                 return std::abs(a - b) <= kLevelTol;
                               }),
                   levels.end());
      auto steps_at = [&](double level) {
        std::vector<int> steps = nominal;
        for (const EdgeChoices& c : uncertain) {
          steps[c.edge] = 0;  // closed unless some duration is safe enough
          for (size_t i = 0; i < c.steps.size(); ++i)
            if (c.success[i] >= 1 - level - kLevelTol) {
              steps[c.edge] = c.steps[i];
              break;
            }
        }
        return steps;
      };
      int hi = static_cast<int>(levels.size()) - 1;
      if (!evaluate(steps_at(levels[hi]), levels[hi]) && hi > 0) {
        int lo = 0;
        if (evaluate(steps_at(levels[lo]), levels[lo])) {
          // Bisection: lo meets 1 − EPS, hi does not.
          while (hi - lo > 1 && out.rounds < risk.max_rounds) {
            const int mid = (lo + hi) / 2;
            if (evaluate(steps_at(levels[mid]), levels[mid]))
              lo = mid;
            else
              hi = mid;
          }
        }
      }
    }
  }
  // The best round with a plan; with none, the last round (it tells why).
  const Candidate* best = nullptr;
  for (const Candidate& c : tried)
    if (has_solution(c.round.solve.status) && (!best || better(c, *best)))
      best = &c;
  if (!best) best = &tried.back();
  out.round = best->round;
  out.steps = best->steps;
  out.level = best->level;
  out.success_probability =
      has_solution(best->round.solve.status) ? best->success : 0;
  out.met = has_solution(best->round.solve.status) && best->met;
  if (has_solution(out.round.solve.status)) {
    out.round.plan.statistics["travel"] = travel_statistics(out, eps, search);
    if (best->rerouted > 0)
      out.round.plan.statistics["travel"]["rerouted"] = best->rerouted;
  }
  return out;
}

}  // namespace catlas

// ---- execution that samples (docs/formulation.md section 14) ----------------

namespace catlas {

namespace {

// A uniform number in [0, 1) from 64 random bits (portable, unlike the
// standard distributions).
double uniform01(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// SplitMix64's finaliser: a well-mixed function of its argument.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

int TravelDraw::duration(const Scenario& sc, int robot, int n, int edge) const {
  const EdgeTravel& t = sc.env.travel(edge);
  if (t.durations.empty()) return sc.env.edge(edge).weight;
  const double u =
      uniform01(mix(seed ^ mix(static_cast<std::uint64_t>(robot) * 2 + 1) ^
                    mix(static_cast<std::uint64_t>(n) << 32)));
  CATLAS_CHECK(edge < static_cast<int>(law.size()) &&
                   law[edge].size() == t.durations.size(),
               "the draw's law does not match the edge's durations");
  double cumulative = 0;
  for (size_t i = 0; i < t.durations.size(); ++i) {
    cumulative += law[edge][i];
    if (u < cumulative) return t.durations[i].steps;
  }
  // (Rounding: the last outcome of positive probability.)
  for (size_t i = t.durations.size(); i-- > 0;)
    if (law[edge][i] > 0) return t.durations[i].steps;
  return t.durations.back().steps;
}

TravelDraw draw_travel(const Scenario& sc, const TravelLaw& law,
                       std::mt19937_64& rng) {
  TravelDraw d;
  const int E = sc.env.num_edges(), K = sc.horizon;
  d.closed.assign(E, 0);
  d.breakdown.assign(sc.robots.size(), K + 1);
  if (!sc.has_travel_uncertainty()) return d;
  d.law = law;
  d.seed = rng();
  for (int e = 0; e < E; ++e) {
    const double b = sc.env.travel(e).blocked;
    if (b > 0) d.closed[e] = uniform01(rng()) < b;
  }
  for (size_t j = 0; j < sc.robots.size(); ++j) {
    const double f = sc.classes[sc.robots[j].cls].failure;
    if (!(f > 0)) continue;
    const double u = 1 - uniform01(rng());  // in (0, 1]
    const double steps =
        f >= 1 ? 1 : 1 + std::floor(std::log(u) / std::log1p(-f));
    d.breakdown[j] = steps > K ? K + 1 : static_cast<int>(steps);
  }
  return d;
}

Realisation realise_plan(const Scenario& sc, const Plan& plan,
                         const TravelDraw& draw) {
  const Environment& env = sc.env;
  const int K = sc.horizon;
  std::vector<Violation> problems;
  const check::ResolvedPlan resolved = check::resolve_plan(sc, plan, problems);
  for (const Violation& v : problems)
    if (timeline_problem(v.id))
      throw InternalError(
          "realise_plan: the plan's timelines are "
          "infeasible: " +
          v.to_string());
  Realisation out;
  out.plan = plan;
  TravelEvents& ev = out.events;
  auto deviate = [&ev](int t) {
    if (ev.deviation < 0 || t < ev.deviation) ev.deviation = t;
  };
  for (size_t j = 0; j < sc.robots.size(); ++j) {
    const int i = resolved.plan_robot[j];
    if (i < 0) continue;
    const RobotPlan& planned = plan.robots[i];
    RobotPlan& robot = out.plan.robots[i];
    const check::Trajectory& traj = resolved.trajectories[j];
    std::vector<PlanStep> timeline(K + 1);
    std::vector<Carry> carries;
    const int breakdown =
        draw.breakdown.empty() ? K + 1 : std::min(draw.breakdown[j], K + 1);
    int q = sc.robots[j].start, ready = 0, n = 0;
    std::vector<Traversal> mine;
    // The robot is at q from `ready` to `until` (exclusive).
    auto stay = [&](int until) {
      for (int k = ready; k < until && k <= K; ++k)
        timeline[k] = PlanStep::at(env.state(q).id);
    };
    for (const check::Move& m : traj.moves) {
      if (m.from == m.to) continue;  // a wait
      const int e = env.find_edge(m.from, m.to);
      const int tau = std::max(m.t, ready);
      if (tau >= K) break;
      if (tau > m.t) deviate(m.t + 1);  // not on the edge the plan has it on
      if (!draw.closed.empty() && draw.closed[e]) {
        if (tau < breakdown) ev.closed.push_back({static_cast<int>(j), e, tau});
        deviate(tau + 1);  // the plan has it on the edge from tau + 1
        break;
      }
      stay(tau + 1);  // at q up to its departure
      const int D = draw.duration(sc, static_cast<int>(j), n++, e);
      const int planned_arrival = m.t + m.weight;
      int steps = D;
      bool carries_load = false;
      for (const Carry& c : planned.carry)
        if (c.t == m.t && c.from == env.state(m.from).id &&
            c.to == env.state(m.to).id)
          for (const auto& [name, a] : c.amounts)
            carries_load = carries_load || a > 0;
      if (tau + D < planned_arrival) {
        // Early: it waits at m.to if it can, else takes longer on the edge.
        const bool can_wait = env.self_loop(m.to) >= 0 &&
                              (sc.exchanges_at(m.to) || !carries_load);
        if (!can_wait) {
          int best = -1;
          std::vector<int> allowed = {env.edge(e).weight};
          for (const DurationOutcome& o : env.travel(e).durations)
            allowed.push_back(o.steps);
          for (int s : allowed)
            if (s >= D && tau + s >= planned_arrival && (best < 0 || s < best))
              best = s;
          CATLAS_CHECK(best > 0, "no duration to arrive on time");
          steps = best;
        }
      }
      const bool late = tau + steps > planned_arrival;
      if (late && tau < breakdown) deviate(planned_arrival);
      mine.push_back(Traversal{static_cast<int>(j), e, tau, D, m.weight, late});
      for (const Carry& c : planned.carry)
        if (c.t == m.t && c.from == env.state(m.from).id &&
            c.to == env.state(m.to).id) {
          Carry moved = c;
          moved.t = tau;
          carries.push_back(std::move(moved));
        }
      for (int k = tau + 1; k < tau + steps && k <= K; ++k)
        timeline[k] = PlanStep::edge(env.state(m.from).id, env.state(m.to).id);
      q = m.to;
      ready = tau + steps;
      if (ready > K) break;  // still on the edge at K
    }
    if (ready <= K) stay(K + 1);
    // A breakdown at F: it stays where it is from F on.
    robot.failed.reset();
    if (breakdown <= K) {
      for (int k = breakdown + 1; k <= K; ++k)
        timeline[k] = timeline[breakdown];
      robot.failed = breakdown;
      ev.breakdowns.emplace_back(static_cast<int>(j), breakdown);
      deviate(breakdown);
      std::vector<Carry> kept;
      for (const Carry& c : carries)
        if (c.t < breakdown) kept.push_back(c);
      carries = std::move(kept);
      // A traversal it was on at F is never seen to its end.
      std::vector<Traversal> seen;
      for (const Traversal& t : mine)
        if (t.t + t.steps <= breakdown) seen.push_back(t);
      mine = std::move(seen);
    }
    robot.timeline = std::move(timeline);
    robot.carry = std::move(carries);
    for (const Traversal& t : mine) ev.late += t.late ? 1 : 0;
    ev.traversals.insert(ev.traversals.end(), mine.begin(), mine.end());
  }
  return out;
}

nlohmann::json travel_events_json(const Scenario& sc,
                                  const TravelEvents& events) {
  nlohmann::json closed = nlohmann::json::array();
  for (const TravelEvents::Closed& c : events.closed)
    closed.push_back({{"robot", sc.robots.at(c.robot).id},
                      {"edge",
                       {sc.env.state(sc.env.edge(c.edge).from).id,
                        sc.env.state(sc.env.edge(c.edge).to).id}},
                      {"t", c.t}});
  nlohmann::json breakdowns = nlohmann::json::array();
  for (const auto& [robot, t] : events.breakdowns)
    breakdowns.push_back({{"robot", sc.robots.at(robot).id}, {"t", t}});
  return {{"as_planned", events.as_planned()},
          {"deviation", events.deviation >= 0 ? nlohmann::json(events.deviation)
                                              : nlohmann::json()},
          {"traversals", events.traversals.size()},
          {"late", events.late},
          {"closed", std::move(closed)},
          {"breakdowns", std::move(breakdowns)}};
}

PlanningResult plan_one_round(const Scenario& sc, const Eigen::MatrixXd& stocks,
                              const Eigen::VectorXd& omega,
                              const PlannerOptions& options, double travel_risk,
                              std::optional<TravelPlanning>& travel) {
  travel.reset();
  if (!sc.has_travel_uncertainty())
    return plan_round(sc, stocks, omega, options);
  TravelRiskOptions tro;
  tro.eps = travel_risk;
  const std::unique_ptr<MilpSolver> solver = make_solver(options.solver);
  travel = plan_with_travel_risk(sc, stocks, omega, options, *solver,
                                 model_law(sc), tro);
  return travel->round;
}

}  // namespace catlas
