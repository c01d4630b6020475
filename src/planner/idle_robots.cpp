#include "planner/idle_robots.hpp"

#include <set>
#include <unordered_map>
#include <utility>

#include "catlas/error.hpp"
#include "catlas/formula.hpp"
#include "catlas/tolerance.hpp"

namespace catlas::detail {

std::vector<int> idle_robots(const Scenario& sc,
                             const EncoderOptions& options) {
  std::vector<int> idle;
  if (options.exploration_weight * options.alpha > 0) return idle;
  std::set<std::string> capabilities;
  std::set<int> resources;
  for_each_task(sc.formula, [&](const Task& task) {
    for (const auto& [c, n] : task.capabilities) capabilities.insert(c);
    for (const auto& [h, amount] : task.resources) {
      const int index = sc.find_resource(h);
      if (index >= 0) resources.insert(index);  // (else nobody carries it)
    }
  });
  std::vector<char> matters(sc.num_classes(), 0);
  for (int g = 0; g < sc.num_classes(); ++g) {
    const RobotClass& cls = sc.classes[g];
    bool counts = false;
    for (const std::string& c : cls.capabilities)
      counts = counts || capabilities.count(c) > 0;
    for (int h : resources) counts = counts || cls.capacity.of(h) > kZeroTol;
    matters[g] = counts;
  }
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    const Robot& r = sc.robots[j];
    if (!matters[r.cls] && sc.env.self_loop(r.start) >= 0) idle.push_back(j);
  }
  return idle;
}

Scenario without_robots(const Scenario& sc, const std::vector<int>& idle) {
  Scenario out = sc;
  out.robots.clear();
  size_t next = 0;
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    if (next < idle.size() && idle[next] == j) {
      ++next;
      continue;
    }
    out.robots.push_back(sc.robots[j]);
  }
  CATLAS_CHECK(next == idle.size(), "idle robots must be ascending indices");
  return out;
}

Plan with_waiting_robots(const Scenario& sc, Plan plan,
                         const std::vector<int>& idle) {
  if (plan.robots.empty()) return plan;
  std::unordered_map<std::string, RobotPlan> planned;
  for (RobotPlan& rp : plan.robots) planned.emplace(rp.id, std::move(rp));
  plan.robots.clear();
  size_t next = 0;
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    const Robot& r = sc.robots[j];
    if (next < idle.size() && idle[next] == j) {
      ++next;
      RobotPlan wait;
      wait.id = r.id;
      wait.cls = sc.classes[r.cls].name;
      wait.start = sc.env.state(r.start).id;
      wait.timeline.assign(plan.horizon + 1, PlanStep::at(wait.start));
      plan.robots.push_back(std::move(wait));
      continue;
    }
    auto it = planned.find(r.id);
    CATLAS_CHECK(it != planned.end(),
                 "the plan lacks a robot it was planned for");
    plan.robots.push_back(std::move(it->second));
  }
  return plan;
}

}  // namespace catlas::detail
