// The monitor's replay (docs/formulation.md sections 3-6): resolving a plan
// against the scenario and replaying its stocks and claims.
#include "check/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "catlas/error.hpp"
#include "catlas/formula.hpp"
#include "catlas/tolerance.hpp"

namespace catlas::detail::check {

std::string num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

void add(std::vector<Violation>& out, std::string id, std::string robot, int t,
         std::string message) {
  out.push_back(
      Violation{std::move(id), std::move(robot), t, std::move(message)});
}

namespace {

// ---------------------------------------------------------------------------
// Trajectories

/// A timeline entry resolved to indices.
struct Position {
  bool known = false;  ///< every id resolved
  bool on_edge = false;
  int state = -1;
  int from = -1;
  int to = -1;
  bool same_edge(const Position& o) const {
    return on_edge && o.on_edge && from == o.from && to == o.to;
  }
};

std::string edge_name(const Environment& env, int u, int v) {
  return "(" + env.state(u).id + ", " + env.state(v).id + ")";
}

Position resolve(const Environment& env, const PlanStep& step,
                 const std::string& robot, int k, std::vector<Violation>& out) {
  Position p;
  p.on_edge = step.on_edge();
  auto lookup = [&](const std::string& id) {
    int q = env.find_state(id);
    if (q < 0)
      add(out, "monitor.unknown_state", robot, k,
          "timeline entry names the unknown state \"" + id + "\"");
    return q;
  };
  if (p.on_edge) {
    p.from = lookup(step.from);
    p.to = lookup(step.to);
    p.known = p.from >= 0 && p.to >= 0;
  } else {
    p.state = lookup(step.state);
    p.known = p.state >= 0;
  }
  return p;
}

// "takes N steps along (u, v) of weight W" and the durations the edge allows
// besides W.
std::string duration_text(const Environment& env, int e) {
  std::string text = " of weight " + std::to_string(env.edge(e).weight);
  const auto& durations = env.travel(e).durations;
  if (durations.empty()) return text;
  text += " (durations";
  for (const DurationOutcome& o : durations)
    text += " " + std::to_string(o.steps);
  return text + ")";
}

// Walks the timeline (helper-context "Timeline"): a robot at u at k taking
// (u, v) of weight w shows the edge at k+1..k+w-1 and is at v at k+w; w is
// W(e) or a duration of the edge's distribution. The last
// entries may show an edge the robot is still on at K (fewer steps than the
// edge's longest duration). A robot that broke down at `failed` (>= 0)
// stays where it was then, state or edge, and moves no more.
// `pos` holds the first min(size, K+1) entries of a timeline of `size`.
Trajectory read_timeline(const Environment& env, const Robot& robot,
                         const std::vector<Position>& pos, size_t size,
                         int horizon, int failed, std::vector<Violation>& out) {
  const std::string& id = robot.id;
  const int len = static_cast<int>(pos.size());
  if (static_cast<int>(size) != horizon + 1)
    add(out, "monitor.timeline_length", id, -1,
        "timeline has " + std::to_string(size) +
            " entries, expected K+1 = " + std::to_string(horizon + 1));

  Trajectory traj;
  traj.at.assign(horizon + 1, -1);
  for (int k = 0; k < len; ++k)
    if (pos[k].known && !pos[k].on_edge) traj.at[k] = pos[k].state;

  if (len > 0 &&
      !(pos[0].known && !pos[0].on_edge && pos[0].state == robot.start))
    add(out, "monitor.timeline_start", id, 0,
        "timeline must start at the robot's start state " +
            env.state(robot.start).id);
  // (The last entry may be an edge the robot is still on: see below.)
  // A breakdown: from `failed` on the robot stays where it was.
  int last = len - 1;  // the last entry the moves are read from
  if (failed >= 0) {
    if (failed > horizon) {
      add(out, "monitor.failed", id, failed,
          "breaks down at t=" + std::to_string(failed) +
              ", after the horizon K = " + std::to_string(horizon));
    } else if (failed < len) {
      traj.failed = failed;
      last = failed;
      for (int k = failed + 1; k < len; ++k) {
        const Position& a = pos[k];
        const Position& b = pos[failed];
        const bool same = a.known && b.known && a.on_edge == b.on_edge &&
                          a.state == b.state && a.from == b.from &&
                          a.to == b.to;
        if (!same) {
          add(out, "monitor.failed", id, k,
              "moves after its breakdown at t=" + std::to_string(failed) +
                  ": a robot that broke down stays where it was");
          break;
        }
      }
    }
  }

  bool in_transit = false;  // still on a valid move at K (or the breakdown)
  int k = 0;
  while (k < last) {
    const Position& here = pos[k];
    const Position& next = pos[k + 1];
    if (!here.known || here.on_edge || !next.known) {
      ++k;  // unusable entry (already reported): resynchronise
      continue;
    }
    const int u = here.state;
    if (!next.on_edge) {
      const int v = next.state;
      const int e = env.find_edge(u, v);
      if (e < 0 && u == v) {
        add(out, "monitor.no_self_loop", id, k,
            "waits at " + env.state(u).id + " from t=" + std::to_string(k) +
                " but the state has no self-loop");
      } else if (e < 0) {
        add(out, "monitor.no_edge", id, k,
            "moves from " + env.state(u).id + " to " + env.state(v).id +
                " but there is no edge " + edge_name(env, u, v));
      } else if (!env.allows_duration(e, 1)) {
        add(out, "monitor.travel_time", id, k,
            "takes 1 step along " + edge_name(env, u, v) +
                duration_text(env, e));
      } else {
        traj.moves.push_back(Move{k, u, v, 1});
      }
      ++k;
      continue;
    }
    if (next.from != u) {
      add(out, "monitor.edge_mismatch", id, k + 1,
          "is on edge " + edge_name(env, next.from, next.to) + " but was at " +
              env.state(u).id + " at t=" + std::to_string(k));
      ++k;
      continue;
    }
    const int v = next.to;
    const int e = env.find_edge(u, v);
    if (e < 0)
      add(out, "monitor.no_edge", id, k,
          "moves along the non-existent edge " + edge_name(env, u, v));
    int end = k + 1;
    while (end <= last && pos[end].same_edge(next)) ++end;
    if (end > last) {
      // Still on the edge at the last entry read: at K, or at the
      // breakdown. Possible while fewer steps have passed than the edge's
      // longest duration (then the move never arrives).
      const bool broke_down = traj.failed >= 0;
      if (e >= 0 && last - k < env.longest_duration(e)) {
        traj.moves.push_back(
            Move{k, u, v, env.longest_duration(e), /*arrives=*/false});
        in_transit = true;
      } else if (e >= 0 && broke_down) {
        add(out, "monitor.failed", id, traj.failed,
            "breaks down on " + edge_name(env, u, v) +
                " at t=" + std::to_string(traj.failed) +
                ", but the move from t=" + std::to_string(k) +
                " has arrived by then");
      }
      break;
    }
    const Position& arrival = pos[end];
    if (!arrival.known) {
      k = end;
      continue;
    }
    if (arrival.on_edge || arrival.state != v) {
      add(out, "monitor.edge_mismatch", id, end,
          "leaves edge " + edge_name(env, u, v) + " at t=" +
              std::to_string(end) + " without arriving at " + env.state(v).id);
    } else if (e >= 0 && !env.allows_duration(e, end - k)) {
      add(out, "monitor.travel_time", id, k,
          "takes " + std::to_string(end - k) + " steps along " +
              edge_name(env, u, v) + duration_text(env, e));
    } else if (e >= 0) {
      traj.moves.push_back(Move{k, u, v, end - k});
    }
    k = end;
  }
  if (len == horizon + 1 && pos[len - 1].on_edge && !in_transit &&
      traj.failed < 0)
    add(out, "monitor.timeline_end", id, len - 1,
        "the last timeline entry must be a state, not an edge");
  return traj;
}

// ---------------------------------------------------------------------------
// Carried resources

// An amount of an indivisible resource h must be whole.
void check_whole(const Scenario& sc, const std::string& robot, int t, int h,
                 double a, std::vector<Violation>& out) {
  if (!sc.resources[h].divisible &&
      std::abs(a - std::round(a)) > feasibility_slack(a))
    add(out, "monitor.indivisible", robot, t,
        "carries " + num(a) + " of the indivisible resource " +
            sc.resources[h].name + ": amounts must be integers");
}

// The move of `traj` departing at t (a timeline departs at most once at a
// time; its moves are in time order), or null.
const Move* departure(const Trajectory& traj, int t) {
  auto it = std::lower_bound(traj.moves.begin(), traj.moves.end(), t,
                             [](const Move& m, int k) { return m.t < k; });
  return it != traj.moves.end() && it->t == t ? &*it : nullptr;
}

// Places carry i of robot j (departing u at t towards v, amounts by resource
// index) on a departure of its trajectory: summed into the robot's shipment
// of that departure (`shipment_at`: the robot's shipment by departure time),
// or unplaced.
void place_carry(const Scenario& sc, int j, int i, int t, int u, int v,
                 const Eigen::VectorXd& amounts, const Trajectory& traj,
                 std::unordered_map<int, size_t>& shipment_at,
                 ResolvedPlan& plan, std::vector<Violation>& out) {
  const Environment& env = sc.env;
  const std::string& id = sc.robots[j].id;
  if (u == v) {
    add(out, "monitor.carry_self_loop", id, t,
        "carry along the self-loop at " + env.state(u).id +
            ": resources move only along edges between different states");
    plan.unplaced.push_back(UnplacedCarry{j, i});
    return;
  }
  const Move* move = departure(traj, t);
  if (!move || move->from != u || move->to != v) {
    add(out, "monitor.carry_departure", id, t,
        "carries along " + edge_name(env, u, v) +
            " from t=" + std::to_string(t) +
            " but its timeline does not depart along that edge then");
    plan.unplaced.push_back(UnplacedCarry{j, i});
    return;
  }
  auto [same, fresh] = shipment_at.emplace(t, plan.shipments.size());
  if (fresh) {
    plan.shipments.push_back(Shipment{j, *move, amounts, {i}});
  } else {
    plan.shipments[same->second].amounts += amounts;
    plan.shipments[same->second].carries.push_back(i);
  }
}

// Robot j's shipments from `first` on within its capacity.
void check_capacity(const Scenario& sc, int j, size_t first,
                    const ResolvedPlan& plan, std::vector<Violation>& out) {
  const Environment& env = sc.env;
  const Robot& robot = sc.robots[j];
  const Capacity& cap = sc.classes[robot.cls].capacity;
  for (size_t n = first; n < plan.shipments.size(); ++n) {
    const Shipment& s = plan.shipments[n];
    const std::string along =
        " along " + edge_name(env, s.move.from, s.move.to);
    if (cap.uniform) {
      const double total = s.amounts.sum();
      if (total > cap.total + feasibility_slack(cap.total))
        add(out, "monitor.capacity", robot.id, s.move.t,
            "carries " + num(total) + " in total" + along +
                ", above its capacity " + num(cap.total));
    } else {
      for (int h = 0; h < sc.num_resources(); ++h)
        if (s.amounts[h] > cap.of(h) + feasibility_slack(cap.of(h)))
          add(out, "monitor.capacity", robot.id, s.move.t,
              "carries " + num(s.amounts[h]) + " of " + sc.resources[h].name +
                  along + ", above its capacity " + num(cap.of(h)) +
                  " for that resource");
    }
  }
}

// Adds robot j's carries (names) to `plan.shipments` (its carries on the
// same departure summed), and those that name no departure to
// `plan.unplaced`.
void read_carries(const Scenario& sc, int j, const RobotPlan& rp,
                  const Trajectory& traj, ResolvedPlan& plan,
                  std::vector<Violation>& out) {
  const Environment& env = sc.env;
  const std::string& id = sc.robots[j].id;
  const size_t first = plan.shipments.size();
  std::unordered_map<int, size_t> shipment_at;  // departure time -> shipment
  for (int i = 0; i < static_cast<int>(rp.carry.size()); ++i) {
    const Carry& c = rp.carry[i];
    const int u = env.find_state(c.from);
    const int v = env.find_state(c.to);
    if (u < 0 || v < 0) {
      add(out, "monitor.unknown_state", id, c.t,
          "carry names the unknown state \"" + (u < 0 ? c.from : c.to) + "\"");
      plan.unplaced.push_back(UnplacedCarry{j, i});
      continue;
    }
    Eigen::VectorXd amounts = Eigen::VectorXd::Zero(sc.num_resources());
    const Move* move = departure(traj, c.t);
    // A self-loop or a missing departure is reported by place_carry.
    const bool usable = u != v && move && move->from == u && move->to == v;
    for (const auto& [name, a] : c.amounts) {
      const int h = sc.find_resource(name);
      if (!usable) break;  // the placement reports it first
      if (h < 0) {
        add(out, "monitor.unknown_resource", id, c.t,
            "carries the unknown resource \"" + name + "\"");
      } else if (!std::isfinite(a) || a < 0) {
        add(out, "monitor.carry_amount", id, c.t,
            "carries " + num(a) + " of " + name +
                ": amounts must be finite and non-negative");
      } else {
        check_whole(sc, id, c.t, h, a, out);
        amounts[h] += a;
      }
    }
    place_carry(sc, j, i, c.t, u, v, amounts, traj, shipment_at, plan, out);
  }
  check_capacity(sc, j, first, plan, out);
}

// ---------------------------------------------------------------------------
// Tasks, predicates and claims

std::map<int, TaskInfo> resolve_tasks(
    const Scenario& sc, std::map<std::string, int>& capability_index) {
  std::map<int, TaskInfo> info;
  for_each_task(sc.formula, [&](const Task& task) {
    TaskInfo ti;
    ti.task = &task;
    ti.region = sc.env.states_with_label(task.label);
    for (const auto& [name, count] : task.capabilities) {
      auto it = capability_index.emplace(name, capability_index.size()).first;
      ti.caps.emplace_back(it->second, count);
    }
    for (const auto& [name, amount] : task.resources)
      ti.needs.emplace_back(sc.find_resource(name), amount);
    info.emplace(task.id, std::move(ti));
  });
  return info;
}

Signals occupancy(const Scenario& sc, const ResolvedPlan& plan,
                  const std::map<int, TaskInfo>& tasks,
                  const std::map<std::string, int>& capability_index) {
  Signals sig;
  sig.horizon = sc.horizon;
  sig.num_states = sc.env.num_states();
  sig.watch.assign(sig.num_states, -1);
  for (const auto& [id, info] : tasks)
    for (int q : info.region)
      if (sig.watch[q] < 0) sig.watch[q] = sig.num_watched++;
  const size_t W = static_cast<size_t>(sig.num_watched);
  sig.counts.assign(capability_index.size(),
                    std::vector<int>((sc.horizon + 1) * W, 0));
  for (size_t j = 0; j < sc.robots.size(); ++j) {
    if (plan.plan_robot[j] < 0) continue;
    const Trajectory& traj = plan.trajectories[j];
    const RobotClass& cls = sc.classes[sc.robots[j].cls];
    for (const auto& [name, c] : capability_index) {
      if (!cls.has(name)) continue;
      for (int k = 0; k <= sc.horizon; ++k)
        if (traj.at[k] >= 0 && sig.watch[traj.at[k]] >= 0 && traj.working(k))
          ++sig.counts[c][k * W + sig.watch[traj.at[k]]];
    }
  }
  return sig;
}

// The claims to pay at each time, in task-id order (claim order among equal
// ids); the status of every claim in `status`.
std::vector<std::vector<int>> claims_by_time(
    const std::vector<Claim>& claims, int horizon,
    const std::map<int, TaskInfo>& info, PickupPolicy policy,
    std::vector<ClaimStatus>& status, std::vector<Violation>& out) {
  std::vector<std::vector<int>> by_time(horizon + 1);
  std::map<std::pair<int, int>, int> seen;
  for (int i = 0; i < static_cast<int>(claims.size()); ++i) {
    const Claim& c = claims[i];
    const std::string what = "claim " + std::to_string(i) + " (task " +
                             std::to_string(c.task) +
                             ", t=" + std::to_string(c.t) + ")";
    if (!info.count(c.task)) {
      add(out, "monitor.claim_task", "", c.t,
          what +
              " names no task of the formula (tasks are numbered from 0 "
              "in text order, " +
              std::to_string(info.size()) + " tasks)");
    } else if (const long long end =  // wide: t may be INT_MAX
               static_cast<long long>(c.t) + info.at(c.task).task->duration;
               c.t < 0 || end > horizon) {
      add(out, "monitor.claim_time", "", c.t,
          what + ": the instance [t, t+d] = [" + std::to_string(c.t) + ", " +
              std::to_string(end) + "] must lie within [0, K] = [0, " +
              std::to_string(horizon) + "]");
    } else if (std::isnan(c.credit) ||
               (policy == PickupPolicy::kStrict &&
                (!std::isfinite(c.credit) || c.credit < -kFeasibilityTol ||
                 c.credit > 1 + kFeasibilityTol))) {
      add(out, "monitor.claim_credit", "", c.t,
          what + " has credit " + num(c.credit) +
              ", expected a value in [0, 1]");
    } else if (!seen.emplace(std::make_pair(c.task, c.t), i).second) {
      add(out, "monitor.claim_duplicate", "", c.t,
          what + " repeats claim " + std::to_string(seen.at({c.task, c.t})) +
              " for the same instance");
      status[i] = ClaimStatus::kDuplicate;
    } else {
      by_time[c.t].push_back(i);
      status[i] = ClaimStatus::kCounted;
    }
  }
  for (auto& list : by_time)
    std::stable_sort(list.begin(), list.end(), [&](int a, int b) {
      return claims[a].task < claims[b].task;
    });
  return by_time;
}

struct Payment {
  double paid = 0;     ///< min(credit, predicates, payable)
  double counted = 0;  ///< what J_sat counts
};

// Pays one claim from the remaining stock `s`.
Payment pay_claim(const Scenario& sc, const Claim& claim, const TaskInfo& info,
                  const Signals& sig, PickupPolicy policy, Eigen::MatrixXd& s,
                  std::vector<Violation>& out) {
  const std::string what = "task " + std::to_string(claim.task) + " claims " +
                           num(claim.credit) +
                           " at t=" + std::to_string(claim.t);
  const double predicates = sig.task_predicates(info, claim.t);
  const double credit = std::clamp(claim.credit, 0.0, 1.0);
  if (credit > predicates + kFeasibilityTol)
    add(out, "monitor.claim", "", claim.t,
        what + " but its predicates give only " + num(predicates));
  if (info.needs.empty()) return {std::min(credit, predicates), predicates};

  double payable = 1;
  std::string binding;
  for (const auto& [h, required] : info.needs) {
    if (required <= 0) continue;
    for (int q : info.region) {
      const double left = h < 0 ? 0 : std::max(0.0, s(h, q));
      const double fraction =
          left >= required - feasibility_slack(required) ? 1 : left / required;
      if (fraction < payable) {
        payable = fraction;
        binding = (h < 0 ? std::string("?") : sc.resources[h].name) + " at " +
                  sc.env.state(q).id + ": " + num(left) + " left of " +
                  num(required) + " needed";
      }
    }
  }
  if (credit > payable + kFeasibilityTol)
    add(out, "monitor.claim", "", claim.t,
        what + " but the stock can pay only " + num(payable) + " (" + binding +
            ")");
  double counted = std::min({credit, predicates, payable});
  if (policy == PickupPolicy::kClamp) {
    // What the robots can pay in whole units of the indivisible resources.
    counted = whole_unit_credit(sc, *info.task, counted);
  } else {
    for (const auto& [h, required] : info.needs) {
      if (h < 0 || sc.resources[h].divisible || required <= 0) continue;
      const double units = counted * required;
      if (std::abs(units - std::round(units)) > kZeroTol * std::max(1.0, units))
        add(out, "monitor.claim_units", "", claim.t,
            what + ": it consumes " + num(units) + " of " +
                sc.resources[h].name +
                " at each state of its region, but that resource is "
                "indivisible: the credit times the request " +
                num(required) + " must be a whole number");
    }
  }
  for (const auto& [h, required] : info.needs)
    if (h >= 0 && counted * required > 0)
      for (int q : info.region)
        s(h, q) = std::max(0.0, s(h, q) - counted * required);
  return {counted, counted};
}

}  // namespace

ResolvedPlan resolve_plan(const Scenario& sc, const Plan& plan,
                          std::vector<Violation>& out) {
  ResolvedPlan resolved;
  resolved.plan = &plan;
  resolved.claims = &plan.claims;
  // Match plan robots to scenario robots by id.
  std::unordered_map<std::string, int> robot_index;
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j)
    robot_index.emplace(sc.robots[j].id, j);
  resolved.plan_robot.assign(sc.robots.size(), -1);
  for (int i = 0; i < static_cast<int>(plan.robots.size()); ++i) {
    const RobotPlan& rp = plan.robots[i];
    auto it = robot_index.find(rp.id);
    if (it == robot_index.end())
      add(out, "monitor.unknown_robot", rp.id, -1,
          "the plan names a robot the scenario does not have");
    else if (resolved.plan_robot[it->second] >= 0)
      add(out, "monitor.duplicate_robot", rp.id, -1,
          "the plan lists this robot more than once");
    else
      resolved.plan_robot[it->second] = i;
  }

  resolved.trajectories.resize(sc.robots.size());
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    const Robot& robot = sc.robots[j];
    if (resolved.plan_robot[j] < 0) {
      add(out, "monitor.missing_robot", robot.id, -1,
          "the plan has no timeline for this robot");
      continue;
    }
    const RobotPlan& rp = plan.robots[resolved.plan_robot[j]];
    const std::string& cls = sc.classes[robot.cls].name;
    if (rp.cls != cls)
      add(out, "monitor.robot_class", robot.id, -1,
          "plan gives class \"" + rp.cls + "\", the scenario " + cls);
    const std::string& start = sc.env.state(robot.start).id;
    if (rp.start != start)
      add(out, "monitor.robot_start", robot.id, -1,
          "plan gives start \"" + rp.start + "\", the scenario " + start);
    std::vector<Position> pos;
    const int len = std::min<int>(rp.timeline.size(), sc.horizon + 1);
    for (int k = 0; k < len; ++k)
      pos.push_back(resolve(sc.env, rp.timeline[k], robot.id, k, out));
    resolved.trajectories[j] =
        read_timeline(sc.env, robot, pos, rp.timeline.size(), sc.horizon,
                      rp.failed.value_or(-1), out);
    read_carries(sc, j, rp, resolved.trajectories[j], resolved, out);
  }
  return resolved;
}

ResolvedPlan resolve_schedule(const Scenario& sc, const Schedule& schedule,
                              std::vector<Violation>& out) {
  const Environment& env = sc.env;
  ResolvedPlan resolved;
  resolved.claims = &schedule.claims;
  resolved.plan_robot.assign(sc.robots.size(), -1);
  resolved.trajectories.resize(sc.robots.size());
  for (int i = 0; i < static_cast<int>(schedule.robots.size()); ++i) {
    const RobotRoute& route = schedule.robots[i];
    const int j = route.robot;
    CATLAS_CHECK(j >= 0 && j < static_cast<int>(sc.robots.size()) &&
                     resolved.plan_robot[j] < 0,
                 "resolve_schedule: a robot index out of range or twice");
    resolved.plan_robot[j] = i;
    std::vector<Position> pos;
    const int len = std::min<int>(route.steps.size(), sc.horizon + 1);
    for (int k = 0; k < len; ++k) {
      const Step& step = route.steps[k];
      Position p;
      p.known = true;
      p.on_edge = step.on_edge();
      if (p.on_edge) {
        p.from = env.edge(step.edge).from;
        p.to = env.edge(step.edge).to;
      } else {
        p.state = step.state;
      }
      pos.push_back(p);
    }
    const Robot& robot = sc.robots[j];
    resolved.trajectories[j] =
        read_timeline(env, robot, pos, route.steps.size(), sc.horizon, -1, out);
    const size_t first = resolved.shipments.size();
    std::unordered_map<int, size_t> shipment_at;
    for (int c = 0; c < static_cast<int>(route.shipments.size()); ++c) {
      const detail::Shipment& ship = route.shipments[c];
      const Edge& ed = env.edge(ship.edge);
      Eigen::VectorXd amounts = Eigen::VectorXd::Zero(sc.num_resources());
      for (int h = 0; h < sc.num_resources(); ++h) {
        const double a = ship.amounts.at(h);
        if (a == 0) continue;
        check_whole(sc, robot.id, ship.t, h, a, out);
        amounts[h] = a;
      }
      place_carry(sc, j, c, ship.t, ed.from, ed.to, amounts,
                  resolved.trajectories[j], shipment_at, resolved, out);
    }
    check_capacity(sc, j, first, resolved, out);
  }
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j)
    if (resolved.plan_robot[j] < 0)
      add(out, "monitor.missing_robot", sc.robots[j].id, -1,
          "the plan has no timeline for this robot");
  return resolved;
}

bool Signals::capability_holds(int c, int required,
                               const std::vector<int>& region, int t) const {
  if (required <= 0) return true;
  if (t > horizon) return false;
  for (int q : region)
    if (counts[c][static_cast<size_t>(t) * num_watched + watch[q]] < required)
      return false;
  return true;
}

bool Signals::resource_holds(int h, double required,
                             const std::vector<int>& region, int t) const {
  if (required <= 0) return true;
  if (h < 0) return false;
  const Eigen::MatrixXd& s = watched_stocks.at(std::min(t, horizon));
  for (int q : region)
    if (s(h, watch[q]) < required - feasibility_slack(required)) return false;
  return true;
}

double Signals::task_predicates(const TaskInfo& info, int t) const {
  double capability = 1;
  if (!info.caps.empty()) {
    const int d = info.task->duration;
    double sum = 0;
    for (int tau = t; tau <= t + d; ++tau)
      for (const auto& [c, required] : info.caps)
        sum += capability_holds(c, required, info.region, tau) ? 1 : 0;
    capability = sum / ((d + 1.0) * info.caps.size());
  }
  double total = capability;
  for (const auto& [h, required] : info.needs)
    total += resource_holds(h, required, info.region, t) ? 1 : 0;
  return total / (1.0 + info.needs.size());
}

// ---- exchange states ---------------------------------------------
namespace {

// What arrives at one step: by state, the amounts summed in the order of
// the shipments (a state nothing arrives at is not listed).
using Arrivals = std::map<int, Eigen::VectorXd>;

void add_arrival(Arrivals& arrivals, int q, const Eigen::VectorXd& amounts) {
  auto [it, fresh] = arrivals.emplace(q, Eigen::VectorXd());
  if (fresh) it->second = Eigen::VectorXd::Zero(amounts.size());
  it->second += amounts;
}

// A load on board of a robot at a state that is not an exchange state.
struct Load {
  int state = -1;
  Eigen::VectorXd amounts;
};
using OnBoard = std::vector<std::map<int, Load>>;  // [k] robot -> load

std::string amounts_text(const Scenario& sc, const Eigen::VectorXd& v) {
  std::string text;
  for (int h = 0; h < sc.num_resources(); ++h)
    if (v[h] > 0)
      text +=
          (text.empty() ? "" : ", ") + num(v[h]) + " " + sc.resources[h].name;
  return text.empty() ? "nothing" : text;
}

// A robot departing a state that is not an exchange state takes along what
// it brought there at k, no more: under kStrict, planning other amounts is a
// monitor.exchange_state violation; under kClamp it takes min(planned,
// brought) and the stock is never touched.
void take_on_board(const Scenario& sc, const Shipment& ship, int k,
                   PickupPolicy policy, OnBoard& on_board,
                   std::vector<Violation>& out, Eigen::VectorXd& taken) {
  const int H = sc.num_resources();
  auto it = on_board[k].find(ship.robot);
  Eigen::VectorXd brought =
      it == on_board[k].end() ? Eigen::VectorXd::Zero(H) : it->second.amounts;
  bool differs = false;
  for (int h = 0; h < H; ++h) {
    taken[h] = std::min(std::max(0.0, ship.amounts[h]), brought[h]);
    const double slack = feasibility_slack(brought[h]);
    differs = differs || std::abs(ship.amounts[h] - brought[h]) > slack;
  }
  if (policy == PickupPolicy::kStrict && differs)
    add(out, "monitor.exchange_state", sc.robots[ship.robot].id, k,
        "leaves " + sc.env.state(ship.move.from).id + " with " +
            amounts_text(sc, ship.amounts) + " but brought " +
            amounts_text(sc, brought) + "; " + sc.env.state(ship.move.from).id +
            " is not an exchange state, so the load cannot change there");
  if (it != on_board[k].end()) on_board[k].erase(it);
}

// What is still on board at k after the departures belongs to robots that
// stay at a state that is not an exchange state: under kStrict a load that
// stops there before K is a monitor.exchange_state violation (it can
// neither become stock nor wait on board). Under either policy it is lost to
// the replay.
void leave_on_board(const Scenario& sc, const ResolvedPlan& resolved, int k,
                    PickupPolicy policy, OnBoard& on_board,
                    std::vector<Violation>& out) {
  for (const auto& [robot, load] : on_board[k]) {
    // A robot that broke down keeps its load.
    if (!resolved.trajectories[robot].working(k)) continue;
    bool loaded = false;
    for (int h = 0; h < sc.num_resources(); ++h)
      loaded = loaded || load.amounts[h] > feasibility_slack(0);
    if (policy == PickupPolicy::kStrict && loaded && k < sc.horizon)
      add(out, "monitor.exchange_state", sc.robots[robot].id, k,
          "brings " + amounts_text(sc, load.amounts) + " to " +
              sc.env.state(load.state).id +
              " and does not carry it on at once; " +
              sc.env.state(load.state).id +
              " is not an exchange state, so the load cannot stay there");
  }
  on_board[k].clear();
}

// What a move takes arrives at k + W: into the stock at an exchange state,
// on board of its robot elsewhere.
void deliver(const Scenario& sc, const Shipment& ship,
             const Eigen::VectorXd& taken, std::vector<Arrivals>& arriving,
             OnBoard& on_board) {
  const int at = ship.move.t + ship.move.weight, v = ship.move.to;
  if (!ship.move.arrives || at >= static_cast<int>(arriving.size())) return;
  if (sc.exchanges_at(v)) {
    add_arrival(arriving[at], v, taken);
    return;
  }
  auto [it, fresh] = on_board[at].emplace(ship.robot, Load{v, taken});
  if (!fresh) it->second.amounts += taken;
}

}  // namespace
// ---- end exchange states ----------------------------------------------------

namespace {

// By shipment: the shipment of the same robot whose load it departs with,
// -1 if none: the robot's latest earlier move, when it ends where this one
// starts and the robot stayed there since it arrived.
std::vector<int> brought_by(const ResolvedPlan& resolved) {
  const std::vector<Shipment>& ships = resolved.shipments;
  std::vector<int> out(ships.size(), -1);
  std::unordered_map<int, std::vector<int>> by_robot;
  for (int i = 0; i < static_cast<int>(ships.size()); ++i)
    by_robot[ships[i].robot].push_back(i);
  for (auto& [robot, list] : by_robot) {
    std::sort(list.begin(), list.end(),
              [&](int a, int b) { return ships[a].move.t < ships[b].move.t; });
    const std::vector<int>& at = resolved.trajectories[robot].at;
    for (size_t n = 1; n < list.size(); ++n) {
      const Move& before = ships[list[n - 1]].move;
      const Move& move = ships[list[n]].move;
      const int arrival = before.t + before.weight;
      if (before.to != move.from || arrival > move.t) continue;
      bool stayed = true;
      for (int k = arrival; k <= move.t && stayed; ++k)
        stayed = k < static_cast<int>(at.size()) && at[k] == move.from;
      if (stayed) out[list[n]] = list[n - 1];
    }
  }
  return out;
}

}  // namespace

StockReplay replay_stocks(const Scenario& sc, const ResolvedPlan& resolved,
                          const Eigen::MatrixXd& initial, PickupPolicy policy,
                          std::vector<Violation>& out, bool record_after,
                          const PickupHook& pickup, bool record_stocks) {
  CATLAS_CHECK(resolved.claims != nullptr, "replay of an unresolved plan");
  CATLAS_CHECK(initial.rows() == sc.num_resources() &&
                   initial.cols() == sc.env.num_states(),
               "initial stocks must be H x Q");
  const std::vector<Claim>& plan_claims = *resolved.claims;
  const int horizon = sc.horizon;
  StockReplay rep;
  std::map<std::string, int> capability_index;
  rep.tasks = resolve_tasks(sc, capability_index);
  rep.signals = occupancy(sc, resolved, rep.tasks, capability_index);
  Signals& sig = rep.signals;
  rep.paid.assign(plan_claims.size(), 0.0);
  rep.counted.assign(plan_claims.size(), 0.0);
  rep.status.assign(plan_claims.size(), ClaimStatus::kInvalid);
  const auto claims =
      claims_by_time(plan_claims, horizon, rep.tasks, policy, rep.status, out);
  std::vector<std::vector<int>> departing(horizon + 1);
  for (int i = 0; i < static_cast<int>(resolved.shipments.size()); ++i)
    departing[resolved.shipments[i].move.t].push_back(i);
  rep.taken.assign(resolved.shipments.size(),
                   Eigen::VectorXd::Zero(sc.num_resources()));
  const bool hooked = pickup && policy == PickupPolicy::kClamp;
  const std::vector<int> brought =
      hooked ? brought_by(resolved) : std::vector<int>();

  std::vector<Arrivals> arriving(horizon + 1);
  // Exchange states (docs/formulation.md section 4, "Exchange states"): what
  // a robot brings to a state that is not one stays on board, by robot, and
  // can only leave with that robot at the same step.
  const bool restricted = sc.exchange_restricted();
  OnBoard on_board(restricted ? horizon + 1 : 0);
  Eigen::MatrixXd s = initial;
  s.array() += 0.0;  // no -0.0 in the replay's stocks
  if (record_stocks) sig.stocks.resize(horizon + 1);
  sig.watched_stocks.assign(
      horizon + 1, Eigen::MatrixXd::Zero(initial.rows(), sig.num_watched));
  std::vector<int> watched(sig.num_watched);
  for (int q = 0; q < sig.num_states; ++q)
    if (sig.watch[q] >= 0) watched[sig.watch[q]] = q;
  for (int k = 0; k <= horizon; ++k) {
    for (const auto& [q, amounts] : arriving[k]) s.col(q) += amounts;
    // (1) the predicates read s[., ., k]
    for (int w = 0; w < sig.num_watched; ++w)
      sig.watched_stocks[k].col(w) = s.col(watched[w]);
    if (record_stocks) sig.stocks[k] = s;
    for (int i : claims[k]) {  // (2) claims, in task-id order
      const Claim& c = plan_claims[i];
      const Payment pay =
          pay_claim(sc, c, rep.tasks.at(c.task), sig, policy, s, out);
      rep.paid[i] = pay.paid;
      rep.counted[i] = pay.counted;
      rep.credit[{c.task, k}] = pay.counted;
    }
    for (int i : departing[k]) {  // (3) pickups
      const Shipment& ship = resolved.shipments[i];
      const int u = ship.move.from;
      if (!sc.exchanges_at(u)) {
        take_on_board(sc, ship, k, policy, on_board, out, rep.taken[i]);
        continue;
      }
      for (int h = 0; h < sc.num_resources(); ++h) {
        const double want = ship.amounts[h];
        if (want <= 0) continue;
        const double left = std::max(0.0, s(h, u));
        double there = left;
        if (policy == PickupPolicy::kStrict) {
          if (want > left + feasibility_slack(left))
            add(out, "monitor.overdraw", sc.robots[ship.robot].id, k,
                "picks up " + num(want) + " of " + sc.resources[h].name +
                    " at " + sc.env.state(u).id + " but only " + num(left) +
                    " is left there");
        } else if (!sc.resources[h].divisible) {
          there = std::floor(left + feasibility_slack(left));
        }
        double asked = want;
        if (hooked) {
          // The robot takes its own load on (what it brought, at most what
          // it plans to), and from the pile what the hook says of what it
          // planned to take there.
          const int before = brought[i];
          const double own =
              before < 0 ? 0.0 : std::min(want, rep.taken[before][h]);
          const double planned_own =
              before < 0
                  ? 0.0
                  : std::min(want, resolved.shipments[before].amounts[h]);
          const double from_pile = want - planned_own;
          double got = 0;
          if (from_pile > feasibility_slack(want)) {
            got = pickup(ship.robot, k, u, h, from_pile,
                         std::max(0.0, left - own));
            got = std::isfinite(got) ? std::clamp(got, 0.0, from_pile) : 0.0;
            if (!sc.resources[h].divisible)
              got = std::floor(got + feasibility_slack(got));
          }
          asked = own + got;
        }
        const double taken = std::min(asked, there);
        s(h, u) = std::max(0.0, s(h, u) - taken);
        rep.taken[i][h] = taken;
      }
    }
    if (record_after) rep.after.push_back(s);
    if (restricted) {
      leave_on_board(sc, resolved, k, policy, on_board, out);
      for (int i : departing[k])  // (4) arrivals: stock or on board
        deliver(sc, resolved.shipments[i], rep.taken[i], arriving, on_board);
    } else {
      for (int i : departing[k]) {  // (4)
        const Shipment& ship = resolved.shipments[i];
        // (A move that never arrives, delivers nothing.)
        if (ship.move.arrives && k + ship.move.weight <= horizon)
          add_arrival(arriving[k + ship.move.weight], ship.move.to,
                      rep.taken[i]);
      }
    }
  }
  rep.final_stocks = s;
  return rep;
}

}  // namespace catlas::detail::check
