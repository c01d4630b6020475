// A plan step by step (report/frames.hpp), by the monitor's replay.
#include "report/frames.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "catlas/error.hpp"
#include "catlas/tolerance.hpp"
#include "check/replay.hpp"

namespace catlas::detail::report {

void check_plan_states(const Environment& env, const Plan& plan,
                       const std::string& file) {
  std::vector<Diagnostic> problems;
  for (size_t j = 0; j < plan.robots.size(); ++j) {
    const RobotPlan& rp = plan.robots[j];
    const std::string path = "/robots/" + std::to_string(j);
    auto resolve = [&](const std::string& id, const std::string& where) {
      if (env.find_state(id) < 0)
        problems.push_back({"render.plan",
                            SourceLocation{file, 0, 0, path + where},
                            "unknown state \"" + id + "\" in robot " + rp.id,
                            {}});
    };
    for (size_t k = 0; k < rp.timeline.size(); ++k) {
      const PlanStep& step = rp.timeline[k];
      const std::string where = "/timeline/" + std::to_string(k);
      if (step.on_edge()) {
        resolve(step.from, where);
        resolve(step.to, where);
      } else {
        resolve(step.state, where);
      }
    }
    if (rp.timeline.empty()) resolve(rp.start, "/start");
  }
  if (!problems.empty()) throw InputError(std::move(problems));
}

PlanFrames plan_frames(const Scenario& sc, const Plan& plan,
                       const Eigen::MatrixXd& initial,
                       const std::string& file) {
  check_plan_states(sc.env, plan, file);
  const Environment& env = sc.env;
  const int horizon = sc.horizon;
  const int nh = sc.num_resources();
  PlanFrames out;
  out.horizon = horizon;
  out.report = monitor_plan(sc, plan, initial);

  std::vector<Violation> ignored;  // the report has them
  const check::ResolvedPlan resolved = check::resolve_plan(sc, plan, ignored);
  const check::StockReplay rep =
      check::replay_stocks(sc, resolved, initial, check::PickupPolicy::kStrict,
                           ignored, /*record_after=*/true, {},
                           /*record_stocks=*/false);
  out.stocks = rep.after;

  std::vector<int> frame_of(sc.robots.size(), -1);
  for (size_t j = 0; j < sc.robots.size(); ++j) {
    const int i = resolved.plan_robot[j];
    if (i < 0) continue;
    const RobotPlan& rp = plan.robots[i];
    const check::Trajectory& traj = resolved.trajectories[j];
    RobotFrames rf;
    rf.robot = static_cast<int>(j);
    rf.plan_robot = i;
    rf.at.assign(horizon + 1, FramePosition{});
    rf.load.assign(horizon + 1, Eigen::VectorXd::Zero(nh));
    for (int k = 0; k <= horizon; ++k) rf.at[k].state = traj.at[k];
    // On an edge: the moves give the fraction; an edge entry outside any
    // valid move (an infeasible timeline) is drawn halfway.
    for (const check::Move& m : traj.moves)
      for (int k = m.t + 1; k < m.t + m.weight && k <= horizon; ++k)
        rf.at[k] = {-1, m.from, m.to, static_cast<double>(k - m.t) / m.weight};
    // A robot that broke down stays where it was.
    if (traj.failed >= 0)
      for (int k = traj.failed + 1; k <= horizon; ++k)
        rf.at[k] = rf.at[traj.failed];
    const int entries = std::min<int>(rp.timeline.size(), horizon + 1);
    for (int k = 0; k < entries; ++k) {
      const PlanStep& step = rp.timeline[k];
      if (rf.at[k].known() || !step.on_edge()) continue;
      rf.at[k] = {-1, env.find_state(step.from), env.find_state(step.to), 0.5};
    }
    frame_of[j] = static_cast<int>(out.robots.size());
    out.robots.push_back(std::move(rf));
  }
  for (size_t i = 0; i < resolved.shipments.size(); ++i) {
    const check::Shipment& ship = resolved.shipments[i];
    const int f = frame_of[ship.robot];
    if (f < 0) continue;
    const int end = std::min(ship.move.t + ship.move.weight, horizon + 1);
    for (int k = std::max(ship.move.t, 0); k < end; ++k)
      out.robots[f].load[k] += rep.taken[i];
  }

  for (size_t i = 0; i < plan.claims.size(); ++i) {
    const Claim& c = plan.claims[i];
    ClaimFrames cf;
    cf.claim = static_cast<int>(i);
    cf.task = c.task;
    cf.t = c.t;
    cf.claimed = c.credit;
    cf.counted = rep.counted[i];
    cf.valid = rep.status[i] == check::ClaimStatus::kCounted;
    auto it = rep.tasks.find(c.task);
    if (it != rep.tasks.end()) {
      cf.duration = it->second.task->duration;
      cf.label = it->second.task->label;
      cf.region = it->second.region;
    }
    out.claims.push_back(std::move(cf));
  }
  return out;
}

double robot_radius(const MapGeometry& geo) {
  return std::clamp(0.18 * geo.cell_px, 2.8, 7.0);
}

std::vector<std::vector<Point>> robot_pixels(const MapGeometry& geo,
                                             const PlanFrames& frames) {
  const double r = robot_radius(geo);
  const size_t n = frames.robots.size();
  std::vector<std::vector<Point>> out(
      n, std::vector<Point>(frames.horizon + 1, Point{}));
  for (int k = 0; k <= frames.horizon; ++k) {
    // Robots by state, and by point of an edge, in robot order.
    std::map<int, std::vector<size_t>> at_state;
    std::map<std::tuple<int, int, long long>, std::vector<size_t>> on_edge;
    for (size_t f = 0; f < n; ++f) {
      const FramePosition& p = frames.robots[f].at[k];
      if (p.state >= 0)
        at_state[p.state].push_back(f);
      else if (p.from >= 0)
        on_edge[{p.from, p.to, std::llround(p.fraction * 1e6)}].push_back(f);
    }
    for (const auto& [q, robots] : at_state) {
      const Point c = geo.center(q);
      const Box b = geo.box(q);
      const int count = static_cast<int>(robots.size());
      const int cols = static_cast<int>(std::ceil(std::sqrt(count)));
      const int rows = (count + cols - 1) / cols;
      const double gap =
          std::min(2.4 * r, 0.8 * std::min(b.w(), b.h()) / std::max(cols, 1));
      for (int i = 0; i < count; ++i)
        out[robots[i]][k] = {c.x + ((i % cols) - (cols - 1) / 2.0) * gap,
                             c.y + ((i / cols) - (rows - 1) / 2.0) * gap};
    }
    for (const auto& [where, robots] : on_edge) {
      const auto& [u, v, unused] = where;
      const double t = frames.robots[robots[0]].at[k].fraction;
      const Point a = geo.center(u), b = geo.center(v);
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double len = std::max(std::hypot(dx, dy), kZeroTol);
      const Point normal{-dy / len, dx / len};
      const double count = static_cast<double>(robots.size());
      for (size_t i = 0; i < robots.size(); ++i) {
        const double off = (static_cast<double>(i) - (count - 1) / 2) * 2.4 * r;
        out[robots[i]][k] = {a.x + t * dx + off * normal.x,
                             a.y + t * dy + off * normal.y};
      }
    }
  }
  return out;
}

std::string amounts_text(const Scenario& sc, const Eigen::VectorXd& v) {
  std::string text;
  for (int h = 0; h < sc.num_resources() && h < v.size(); ++h)
    if (std::fabs(v[h]) > kZeroTol)
      text += (text.empty() ? "" : ", ") + check::num(v[h]) + " " +
              sc.resources[h].name;
  return text.empty() ? "nothing" : text;
}

namespace {

std::string position_text(const Environment& env, const FramePosition& p) {
  if (p.state >= 0) return "at " + env.state(p.state).id;
  if (p.from >= 0)
    return "on " + env.state(p.from).id + "->" + env.state(p.to).id;
  return "nowhere";
}

bool same_load(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (int h = 0; h < a.size(); ++h)
    if (std::fabs(a[h] - b[h]) >
        feasibility_slack(std::max(std::fabs(a[h]), std::fabs(b[h]))))
      return false;
  return true;
}

}  // namespace

std::vector<Parting> partings(const Scenario& sc, const PlanFrames& planned,
                              const PlanFrames& executed) {
  std::vector<Parting> out;
  for (const RobotFrames& e : executed.robots) {
    auto it =
        std::find_if(planned.robots.begin(), planned.robots.end(),
                     [&](const RobotFrames& p) { return p.robot == e.robot; });
    if (it == planned.robots.end()) continue;
    const RobotFrames& p = *it;
    const int steps = static_cast<int>(std::min(p.at.size(), e.at.size()));
    for (int k = 0; k < steps; ++k) {
      std::string what;
      if (!(p.at[k] == e.at[k])) {
        what = position_text(sc.env, e.at[k]) + ", planned " +
               position_text(sc.env, p.at[k]);
      } else if (!same_load(p.load[k], e.load[k])) {
        what = "carries " + amounts_text(sc, e.load[k]) + ", planned " +
               amounts_text(sc, p.load[k]);
      }
      if (what.empty()) continue;
      out.push_back({e.robot, k, what});
      break;
    }
  }
  return out;
}

}  // namespace catlas::detail::report
