// Candidate generators: the waiting plan and the delivery routes under each
// start variant, each completed by a fixed-flow solve of the easy model.
#include "planner/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "catlas/tolerance.hpp"
#include "check/schedule_monitor.hpp"
#include "planner/decoder.hpp"
#include "planner/explore/explore.hpp"

namespace catlas::detail {
namespace {

/// `encoding` with every robot flow fixed to its value in `flows` (a column
/// vector of the model's size), the rest (resources, predicates, claims,
/// exploration) solved as a MILP and decoded. Empty plan if that fails.
Schedule plan_on_flows(const Scenario& sc, const Encoding& enc,
                       const std::vector<double>& flows,
                       const SolverOptions& so, MilpSolver& solver) {
  MilpModel fixed = enc.model;
  fix_robot_flows(sc, enc, flows, fixed);
  SolveResult r = solver.solve(fixed, so);
  if (!has_solution(r.status)) return {};
  return decode_schedule(sc, enc, r.values);
}

/// FNV-1a over the values' bytes: equal assignments, equal hashes.
size_t hash_of(const std::vector<double>& values) {
  uint64_t h = 1469598103934665603ull;
  for (double v : values) {
    unsigned char bytes[sizeof(double)];
    std::memcpy(bytes, &v, sizeof v);
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  }
  return static_cast<size_t>(h);
}

}  // namespace

std::optional<Candidate> make_candidate(const Scenario& sc, const Encoding& enc,
                                        Schedule plan) {
  if (plan.robots.empty()) return std::nullopt;
  std::vector<double> a = assignment_from_schedule(sc, enc, plan);
  // An empty assignment is a failure, except for a model without columns.
  if (static_cast<int>(a.size()) != enc.model.num_variables() ||
      enc.model.max_violation(a) > kFeasibilityTol)
    return std::nullopt;
  // With exchange states the class-level model can hold a plan the robots
  // cannot carry out one by one (docs/formulation.md section 12): the
  // monitor is the referee of every candidate then.
  if (sc.exchange_restricted() &&
      !monitor_schedule(sc, plan, enc.stocks).feasible)
    return std::nullopt;
  const double objective = enc.model.objective_value(a);
  return Candidate{std::move(plan), std::move(a), objective, {}, {}, {}};
}

Schedule waiting_plan(const Scenario& sc) {
  Schedule plan;
  plan.horizon = sc.horizon;
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    if (sc.env.self_loop(sc.robots[j].start) < 0) return Schedule{};
    RobotRoute route = start_route(sc, j);
    wait_until(route, sc.horizon);
    plan.robots.push_back(std::move(route));
  }
  return plan;
}

std::map<int, Interval> eventually_windows(const Formula& f) {
  std::map<int, Interval> out;
  for (const Formula& op : top_level_operands(f)) {
    Interval window;
    if (const Task* task = eventually_task(op, &window)) out[task->id] = window;
  }
  return out;
}

namespace {

/// Adds to `out` what `f` asks of its tasks under `demand`; false when a
/// task occurs twice.
bool add_demands(const Formula& f, TaskDemand demand, bool late_switch,
                 std::map<int, TaskDemand>& out) {
  const Interval& w = demand.first;
  const int span = demand.span;
  auto shifted = [](Interval i, int lo, int hi) {
    return Interval{i.a + lo, i.b + hi};
  };
  return std::visit(
      Overloaded{
          [](const TrueFormula&) { return true; },
          [&](const Task& task) { return out.emplace(task.id, demand).second; },
          [&](const And& a) {
            for (const Formula& op : a.operands)
              if (!add_demands(op, demand, late_switch, out)) return false;
            return true;
          },
          [&](const Or& o) {
            for (const Formula& op : o.operands)
              if (!add_demands(op, demand, late_switch, out)) return false;
            return true;
          },
          [&](const Eventually& e) {
            const int c = e.interval.a, d = e.interval.b;
            if (span == 0)
              return add_demands(e.operand, {shifted(w, c, d), 0}, late_switch,
                                 out);
            return add_demands(e.operand,
                               {shifted(w, d, d), std::max(0, span - (d - c))},
                               late_switch, out);
          },
          [&](const Always& g) {
            const int c = g.interval.a, d = g.interval.b;
            return add_demands(g.operand, {shifted(w, c, c), span + d - c},
                               late_switch, out);
          },
          [&](const Until& u) {
            // The switch after c steps: the earliest, or the latest.
            const int c = late_switch ? u.interval.b : u.interval.a;
            if (!add_demands(u.right, {shifted(w, c, c), span}, late_switch,
                             out))
              return false;
            return c == 0 ||
                   add_demands(u.left, {w, span + c - 1}, late_switch, out);
          },
      },
      f->value);
}

}  // namespace

std::optional<std::map<int, TaskDemand>> task_demands(const Formula& f,
                                                      bool late_switch) {
  std::map<int, TaskDemand> out;
  if (!add_demands(f, TaskDemand{}, late_switch, out)) return std::nullopt;
  return out;
}

std::vector<std::map<int, int>> staggered_starts(
    const Scenario& sc, const std::map<int, Interval>& windows,
    const Schedule& plan) {
  std::map<int, const Task*> by_id;
  for (const Task* task : tasks(sc.formula)) by_id[task->id] = task;
  auto requests = [&](int task, const std::string& h) {
    for (const auto& [name, amount] : by_id.at(task)->resources)
      if (name == h && amount > 0) return true;
    return false;
  };
  std::vector<std::map<int, int>> out;
  for (const auto& [s, window_s] : windows) {
    const Task& task_s = *by_id.at(s);
    if (task_s.resources.empty()) continue;
    double credit = 0;
    for (const Claim& c : plan.claims)
      if (c.task == s) credit = std::max(credit, c.credit);
    if (credit >= 1 - kFeasibilityTol) continue;
    std::vector<ShortestPathTree> from_s;
    for (int qs : sc.env.states_with_label(task_s.label))
      from_s.push_back(shortest_path_tree(sc.env, {qs}));
    for (const auto& [b, window_b] : windows) {
      if (b == s) continue;
      bool shared = false;
      for (const auto& [h, amount] : task_s.resources)
        shared = shared || (amount > 0 && requests(b, h));
      if (!shared) continue;
      int travel = 0;
      for (const ShortestPathTree& tree : from_s) {
        for (int qb : sc.env.states_with_label(by_id.at(b)->label))
          travel = tree.time[qb] < 0 ? kUnreachable
                                     : std::max(travel, tree.time[qb]);
      }
      const int t = std::min(window_s.b, window_b.b - travel);
      if (t < window_s.a || t >= window_s.b) continue;
      std::map<int, int> starts;
      for (const auto& [task, window] : windows) starts[task] = window.b;
      starts[s] = t;
      if (std::find(out.begin(), out.end(), starts) == out.end())
        out.push_back(std::move(starts));
    }
  }
  return out;
}

void start_candidates(const Scenario& sc, const Eigen::MatrixXd& stocks,
                      const Eigen::VectorXd& omega, const Encoding& enc,
                      const PlannerOptions& options,
                      const std::map<int, int>& starts,
                      const std::map<int, int>& spans,
                      const RoundBudget& budget, MilpSolver& solver,
                      const std::function<bool(Candidate)>& take,
                      bool couriers) {
  SolverOptions so = options.solver;
  so.mip_start.clear();
  EncoderOptions eo = options.encoder;
  eo.alpha = 0;
  for (const auto& [task, t] : starts) {
    const auto span = spans.find(task);
    std::vector<int>& allowed = eo.allowed_starts[task];
    for (int k = t; k <= t + (span == spans.end() ? 0 : span->second); ++k)
      allowed.push_back(k);
  }
  // Within the round's limit: a build cut by it gives no candidate.
  std::optional<Encoding> built;
  try {
    built = encode(sc, stocks, omega, eo, budget.end());
  } catch (const DeadlinePassed&) {
    return;
  }
  const Encoding& easy = *built;
  for (const Schedule& routes :
       couriers ? courier_routes(sc, stocks, starts, spans)
                : delivery_routes(sc, stocks, starts, spans)) {
    if (budget.expired()) return;
    std::vector<double> flows = assignment_from_schedule(sc, easy, routes);
    if (flows.empty()) continue;
    so.time_limit_s = budget.candidate_solve_s();
    so.node_limit = search_work(sc).candidate_nodes;
    std::optional<Candidate> c =
        make_candidate(sc, enc, plan_on_flows(sc, easy, flows, so, solver));
    if (!c) continue;
    c->generator = couriers ? "courier_routes" : "delivery_routes";
    if (!take(std::move(*c))) return;
  }
}

std::optional<Candidate> best_candidate(
    const Scenario& sc, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const Encoding& enc,
    const PlannerOptions& options, double ceiling, const RoundBudget& budget,
    MilpSolver& solver) {
  std::optional<Candidate> best;
  auto consider = [&](Schedule plan, const char* generator) {
    std::optional<Candidate> c = make_candidate(sc, enc, std::move(plan));
    if (!c) return;
    c->generator = generator;
    if (!best || c->objective > best->objective + kZeroTol) best = std::move(c);
  };
  auto reached_ceiling = [&] {
    return best && within_gap(ceiling, best->objective, options.solver.mip_gap);
  };
  const auto windows = eventually_windows(sc.formula);
  // The demands of any shape; for a top-level ∧/∨ of F[a,b] T operands they
  // are the windows themselves, and nothing more is tried.
  std::optional<std::map<int, TaskDemand>> demands = task_demands(sc.formula);
  if (demands) {
    std::map<int, TaskDemand> flat;
    for (const auto& [task, window] : windows) flat[task] = {window, 0};
    if (*demands == flat) demands.reset();
  }
  // Past the round's limit no more candidates are made (the waiting plan is
  // there when none was).
  auto try_starts = [&](const std::map<int, int>& starts,
                        const std::map<int, int>& spans) {
    if (reached_ceiling() || budget.expired()) return;
    start_candidates(sc, stocks, omega, enc, options, starts, spans, budget,
                     solver, [&](Candidate c) {
                       if (!best || c.objective > best->objective + kZeroTol)
                         best = std::move(c);
                       return !reached_ceiling() && !budget.expired();
                     });
  };
  if (!enc.satisfaction.is_constant() && !windows.empty()) {
    std::map<int, int> latest;
    for (const auto& [task, window] : windows) latest[task] = window.b;
    try_starts(latest, {});
    if (best && !budget.expired())
      for (const auto& starts : staggered_starts(sc, windows, best->plan))
        try_starts(starts, {});
  }
  // Other shapes: every task at the latest, then at the earliest end of its
  // window (each a consistent witness of the formula).
  // (A variant equal to one tried already, e.g. windows of one step, is
  // not built again.)
  std::vector<std::pair<std::map<int, int>, std::map<int, int>>> tried;
  auto try_demands = [&](const std::map<int, TaskDemand>& asked, bool latest) {
    if (reached_ceiling() || budget.expired()) return;
    std::map<int, int> starts, spans;
    for (const auto& [task, d] : asked) {
      starts[task] = latest ? d.first.b : d.first.a;
      spans[task] = d.span;
    }
    auto variant = std::make_pair(std::move(starts), std::move(spans));
    if (std::find(tried.begin(), tried.end(), variant) != tried.end()) return;
    try_starts(variant.first, variant.second);
    tried.push_back(std::move(variant));
  };
  if (!enc.satisfaction.is_constant() && demands && !demands->empty()) {
    try_demands(*demands, true);
    try_demands(*demands, false);
    // With an until: its switch at the latest time too.
    const auto late = task_demands(sc.formula, true);
    if (late && *late != *demands) try_demands(*late, true);
    // Each task from when its robots can be there: a hold (a span) that
    // starts before they can arrive is held for what is left of it.
    const std::map<int, TaskDemand> reachable = reachable_demands(sc, *demands);
    if (reachable != *demands) {
      try_demands(reachable, true);
      try_demands(reachable, false);
    }
  }
  if (!best) consider(waiting_plan(sc), "waiting");
  return best;
}

namespace {

/// Shortest-path trees from every robot's start (one per distinct start).
struct StartTrees {
  explicit StartTrees(const Scenario& sc) {
    for (const Robot& r : sc.robots)
      if (index.emplace(r.start, static_cast<int>(trees.size())).second)
        trees.push_back(shortest_path_tree(sc.env, {r.start}));
  }
  int time(int start, int q) const { return trees[index.at(start)].time[q]; }
  std::vector<ShortestPathTree> trees;
  std::map<int, int> index;
};

int earliest_presence(const Scenario& sc, const Task& task,
                      const StartTrees& from) {
  int earliest = kUnreachable;
  for (int q : sc.env.states_with_label(task.label)) {
    int at_q = 0;  // when every capability count can be met at q
    for (const auto& [capability, count] : task.capabilities) {
      if (count <= 0) continue;
      std::vector<int> times;
      for (const Robot& r : sc.robots) {
        if (!sc.classes[r.cls].has(capability)) continue;
        const int t = from.time(r.start, q);
        if (t >= 0) times.push_back(t);
      }
      if (static_cast<int>(times.size()) < count) {
        at_q = kUnreachable;
        break;
      }
      std::nth_element(times.begin(), times.begin() + (count - 1), times.end());
      at_q = std::max(at_q, times[count - 1]);
    }
    earliest = std::min(earliest, at_q);
  }
  return earliest;
}

}  // namespace

int earliest_presence(const Scenario& sc, const Task& task) {
  return earliest_presence(sc, task, StartTrees(sc));
}

std::map<int, TaskDemand> reachable_demands(
    const Scenario& sc, const std::map<int, TaskDemand>& demands) {
  std::map<int, const Task*> by_id;
  for (const Task* task : tasks(sc.formula)) by_id[task->id] = task;
  const StartTrees from(sc);
  std::map<int, TaskDemand> out = demands;
  for (auto& [task, d] : out) {
    const int e = earliest_presence(sc, *by_id.at(task), from);
    const int last = d.first.b + d.span;  // the hold's last start
    if (e <= d.first.a || e > last) continue;
    if (e <= d.first.b) {
      d.first.a = e;
    } else {
      d.first = {e, e};
      d.span = last - e;
    }
  }
  return out;
}

std::map<int, TaskDemand> start_demands(const Formula& formula) {
  if (std::optional<std::map<int, TaskDemand>> d = task_demands(formula))
    return *d;
  std::map<int, TaskDemand> out;
  for (const auto& [task, window] : eventually_windows(formula))
    out[task] = {window, 0};
  return out;
}

std::map<int, int> earlier_starts(const std::map<int, TaskDemand>& demands,
                                  int delta) {
  std::map<int, int> out;
  for (const auto& [task, d] : demands)
    out[task] = std::max(d.first.a, d.first.b - delta);
  return out;
}

SearchWork search_work(const Scenario& sc) {
  return SearchWork(static_cast<int>(sc.robots.size()),
                    static_cast<int>(tasks(sc.formula).size()), sc.horizon);
}

Candidate improved_from(const Candidate& from, Candidate next, const char* by,
                        const MoveCounts& moves) {
  next.generator = from.generator;
  next.improvers = from.improvers;
  next.improvers.push_back(by);
  next.moves = from.moves;
  for (const auto& [name, n] : moves) next.moves[name] += n;
  return next;
}

Candidate explored(const ExploreContext& context, const Encoding& enc,
                   Candidate c, double ceiling, double mip_gap,
                   WorkBudget& work, bool kicks) {
  const Scenario& sc = context.sc;
  MoveCounts moves;
  std::optional<Candidate> stretched =
      make_candidate(sc, enc, improve_exploration(context, c.plan, &moves));
  if (stretched && stretched->objective > c.objective + kZeroTol)
    c = improved_from(c, std::move(*stretched), "improve_exploration", moves);
  if (within_gap(ceiling, c.objective, mip_gap)) return c;
  moves.clear();
  std::optional<Candidate> windows = make_candidate(
      sc, enc, explore_windows(context, c.plan, work, kicks, &moves));
  if (windows && windows->objective > c.objective + kZeroTol)
    c = improved_from(c, std::move(*windows), "explore_windows", moves);
  return c;
}

Candidate explored(const Scenario& sc, const Eigen::MatrixXd& stocks,
                   const Eigen::VectorXd& omega, const Encoding& enc,
                   Candidate c, double ceiling, double mip_gap,
                   WorkBudget& work, bool kicks) {
  return explored(ExploreContext(sc, stocks, omega), enc, std::move(c), ceiling,
                  mip_gap, work, kicks);
}

namespace {
/// How many of the earlier-starts search's candidates the exact route search
/// starts from.
constexpr int kRouteStarts = 4;
/// The earlier-starts search stops after this many variants in a row
/// without a better candidate (on the case study's repair round at t = 18
/// the 89 variants took 51 s; the last improvement, 0.3 % of the objective,
/// came at the 63rd).
constexpr int kVariantPatience = 8;
/// At most this many variants in all.
constexpr int kMaxVariants = 32;
}  // namespace

Candidate search_earlier_starts(const Scenario& sc,
                                const Eigen::MatrixXd& stocks,
                                const Eigen::VectorXd& omega,
                                const Encoding& enc,
                                const PlannerOptions& options, Candidate best,
                                double ceiling, WorkBudget& work,
                                const RoundBudget& budget, MilpSolver& solver) {
  return search_earlier_starts(ExploreContext(sc, stocks, omega), enc, options,
                               std::move(best), ceiling, work, budget, solver);
}

Candidate search_earlier_starts(const ExploreContext& context,
                                const Encoding& enc,
                                const PlannerOptions& options, Candidate best,
                                double ceiling, WorkBudget& work,
                                const RoundBudget& budget, MilpSolver& solver) {
  const Scenario& sc = context.sc;
  const Eigen::MatrixXd& stocks = context.stocks;
  const Eigen::VectorXd& omega = context.omega;
  const double gap = options.solver.mip_gap;
  // Each variant (and the window search on `best` first) gets its own
  // budget of search_work's variant_moves, so that one whose searches run
  // long does not take the later variants' work; `work` is the exact route
  // search's. A variant stops early at the ceiling or when its searches
  // end by themselves.
  const long long variant_moves = search_work(sc).variant_moves;
  WorkBudget starts = work.sibling(variant_moves);
  // The variants go on while they improve: at most kVariantPatience in a
  // row without a better candidate, at most kMaxVariants in all (work, the
  // same on every machine), and until the round's net (time, a stop
  // request) passes.
  int variants = 0, since_better = 0;
  auto left = [&] {
    return variants < kMaxVariants && since_better < kVariantPatience &&
           !work.net().passed();
  };
  const std::map<int, TaskDemand> demands = start_demands(sc.formula);
  int longest = 0;
  for (const auto& [task, d] : demands)
    longest = std::max(longest, d.first.b - d.first.a);
  std::map<int, int> spans;
  for (const auto& [task, d] : demands) spans[task] = d.span;
  const std::map<int, int> latest = earlier_starts(demands, 0);
  // Tried already: (starts, with couriers); the greedy at the latest starts
  // made `best`.
  std::vector<std::pair<std::map<int, int>, bool>> tried{{latest, false}};
  std::vector<size_t> seen;  // hashes of the raw candidates explored already
  // The explored candidates of highest objective (at most kRouteStarts, best
  // first): the exact route search's starting points.
  std::vector<Candidate> pool;
  auto keep = [&](const Candidate& c) {
    auto at = std::find_if(pool.begin(), pool.end(), [&](const Candidate& o) {
      return c.objective > o.objective + kZeroTol;
    });
    if (at - pool.begin() < kRouteStarts) pool.insert(at, c);
    if (static_cast<int>(pool.size()) > kRouteStarts) pool.pop_back();
  };
  auto try_variant = [&](const std::map<int, int>& starts_at, bool couriers) {
    if (within_gap(ceiling, best.objective, gap) || !left()) return;
    auto key = std::make_pair(starts_at, couriers);
    if (std::find(tried.begin(), tried.end(), key) != tried.end()) return;
    tried.push_back(std::move(key));
    ++variants;
    ++since_better;
    starts = work.sibling(variant_moves);
    start_candidates(
        sc, stocks, omega, enc, options, starts_at, spans, budget, solver,
        [&](Candidate c) {
          // A candidate evaluated is a unit of the search's work.
          if (!starts.spend(1)) return false;
          const size_t h = hash_of(c.assignment);
          if (std::find(seen.begin(), seen.end(), h) != seen.end())
            return starts.spend(0);
          seen.push_back(h);
          c.generator = "earlier_starts/" + c.generator;
          c = explored(context, enc, std::move(c), ceiling, gap, starts,
                       /*kicks=*/true);
          keep(c);
          if (c.objective > best.objective + kZeroTol) {
            best = std::move(c);
            since_better = 0;
          }
          return !within_gap(ceiling, best.objective, gap) && starts.spend(0);
        },
        couriers);
  };
  // The window search on `best` first goes on where its own share cut it,
  // with the kicks.
  best = explored(context, enc, std::move(best), ceiling, gap, starts,
                  /*kicks=*/true);
  keep(best);
  // Then the same starts with the pickups handed to other robots, then
  // earlier starts, each with the greedy's routes and then with couriers.
  try_variant(latest, true);
  for (int delta = 1; delta <= longest; ++delta) {
    if (within_gap(ceiling, best.objective, gap) || !left()) break;
    for (bool couriers : {false, true})
      try_variant(earlier_starts(demands, delta), couriers);
    if (demands.size() < 2) continue;
    for (const auto& [task, d] : demands) {
      std::map<int, int> starts_at = latest;
      starts_at[task] = std::max(d.first.a, d.first.b - delta);
      for (bool couriers : {false, true}) try_variant(starts_at, couriers);
    }
  }
  // What the starts left: the exact route search from the best few, each
  // getting an equal part of what is left.
  for (size_t i = 0; i < pool.size(); ++i) {
    if (within_gap(ceiling, best.objective, gap) || !work.spend(0)) break;
    WorkBudget share =
        work.part(work.left() / static_cast<long long>(pool.size() - i));
    MoveCounts moves;
    std::optional<Candidate> routed = make_candidate(
        sc, enc, explore_routes(context, pool[i].plan, share, &moves));
    work.absorb(share);
    if (routed && routed->objective > best.objective + kZeroTol)
      best =
          improved_from(pool[i], std::move(*routed), "explore_routes", moves);
  }
  return best;
}

}  // namespace catlas::detail
