// Tiny scenarios and plan pieces shared by the planner's scenario tests
// (test_planner.cpp) and its unit tests (test_routing.cpp, test_margin.cpp,
// ...): a store - b - depot line with one carrier, the two-carrier relay
// line, and a hand-written timeline.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "catlas/plan.hpp"
#include "plan/schedule.hpp"
#include "planner/brute_force.hpp"
#include "planner/candidates.hpp"

namespace catlas::testing {

// The line without the self-loop at b (robots pass b without waiting
// there): fewer trajectories for the brute force.
inline const char* const kPassEdges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "b", "weight": 1}])";

// store a - b - depot c (no waiting at b); one carrier at a.
inline Setup carry_setup(const std::string& capacity,
                         const std::string& resources, const std::string& truth,
                         const std::string& spec) {
  Setup s;
  s.states = R"([{"id": "a", "labels": ["store"]}, {"id": "b"},
                 {"id": "c", "labels": ["depot"]}])";
  s.edges = kPassEdges;
  s.resources = resources;
  s.classes = R"([{"name": "C", "capabilities": ["carry"], "capacity": )" +
              capacity + "}]";
  s.robots = R"([{"class": "C", "start": "a"}])";
  s.truth = truth;
  s.spec = spec;
  return s;
}

// The robot "C.1" of class C, standing at `states` in turn (the first is its
// start), carrying nothing.
inline RobotPlan robot_at(const std::vector<std::string>& states) {
  RobotPlan rp;
  rp.id = "C.1";
  rp.cls = "C";
  rp.start = states.front();
  for (const std::string& q : states) rp.timeline.push_back(PlanStep::at(q));
  return rp;
}

inline const char* const kBox = R"([{"name": "box", "divisible": false}])";
inline const char* const kFuelWater = R"([{"name": "fuel", "divisible": true},
                             {"name": "water", "divisible": true}])";

// a - b - c (labels left, mid, right); two carriers at a; 7 fuel at a; mid
// and right each want 4 by t = 4. At one time both cannot have 4: the best
// with both tasks at t = 4 is 1 + 1/2 (3 fuel: the predicate fails, the claim
// is at most 1/2). Staggered: 7 at b at t = 3, mid claims 3/4 (3 fuel) and
// the other 4 go on to c by 4: (3/4 + 1)/2 = 7/8, the resource bound
// (4·z1 + 4·z2 ≤ 7).
inline Setup relay_setup() {
  Setup s;
  s.resources = R"([{"name": "fuel", "divisible": true}])";
  s.classes = R"([{"name": "X", "capabilities": ["x"], "capacity": 10}])";
  s.robots = R"([{"class": "X", "start": "a", "count": 2}])";
  s.truth = R"({"fuel": {"a": 7}})";
  s.spec =
      "F[0,4] T(0, mid, {(x,1)}, {(fuel,4)}) && "
      "F[0,4] T(0, right, {(x,1)}, {(fuel,4)})";
  return s;
}

// A timeline as state names, "-" for a step on an edge.
inline std::vector<std::string> states_of(const RobotPlan& rp) {
  std::vector<std::string> at;
  for (const auto& step : rp.timeline)
    at.push_back(step.on_edge() ? "-" : step.state);
  return at;
}

// The delivery routes of `starts` as plans (the candidate generators work on
// schedules; the tests read and write plan files' plans).
inline std::vector<Plan> route_plans(const Scenario& sc,
                                     const Eigen::MatrixXd& stocks,
                                     const std::map<int, int>& starts) {
  std::vector<Plan> out;
  for (const detail::Schedule& s : detail::delivery_routes(sc, stocks, starts))
    out.push_back(detail::to_plan(sc, s));
  return out;
}

}  // namespace catlas::testing
