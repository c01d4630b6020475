// The plan file (docs/plan-format.md): one timeline per robot, the
// resources each robot carries, the task claims and the stocks the plan
// relies on. Names, not indices, so that a plan stands on its own.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace catlas {

/// Where a robot is at one time step: at a state, or on the edge from→to.
struct PlanStep {
  std::string state;  ///< non-empty when at a state
  std::string from;   ///< non-empty when on an edge
  std::string to;
  bool on_edge() const { return state.empty(); }
  static PlanStep at(std::string q) { return PlanStep{std::move(q), {}, {}}; }
  static PlanStep edge(std::string u, std::string v) {
    return PlanStep{{}, std::move(u), std::move(v)};
  }
  bool operator==(const PlanStep& o) const {
    return state == o.state && from == o.from && to == o.to;
  }
};

/// Resources a robot takes along the edge from→to, departing at time t.
struct Carry {
  int t = 0;
  std::string from;
  std::string to;
  std::map<std::string, double> amounts;
};

/// One robot's plan.
struct RobotPlan {
  std::string id;
  std::string cls;
  std::string start;
  std::vector<PlanStep> timeline;  ///< K+1 entries
  std::vector<Carry> carry;        ///< by departure time
  /// The step at which the robot broke down for good (an executed plan):
  /// from then on it stays where it was and counts nowhere.
  std::optional<int> failed = std::nullopt;
};

/// The credit a plan claims for the instance of task `task` started at `t`
/// (docs/formulation.md section 4, "Claims").
struct Claim {
  int task = 0;
  int t = 0;
  double credit = 0;
};

/// A plan for one round.
struct Plan {
  int horizon = 0;
  std::string status;  ///< solver status ("optimal", ...), may be empty
  std::optional<double> satisfaction;  ///< J_sat the planner reports
  std::optional<double> exploration;   ///< J_exp the planner reports
  std::optional<double> objective;
  std::vector<RobotPlan> robots;
  std::vector<Claim> claims;
  /// Initial stocks the plan relies on: resource -> state -> amount.
  std::map<std::string, std::map<std::string, double>> stocks;
  nlohmann::json statistics = nlohmann::json::object();  ///< solver figures
  std::string file;  ///< path it was read from ("" if built in code)
};

/// Serialises a plan (stable key order, amounts printed exactly).
nlohmann::json to_json(const Plan& plan);
/// Reads a plan; throws InputError (id "plan.*", JSON path) on a malformed
/// file. Names are not resolved here: the monitor checks them.
Plan plan_from_json(const nlohmann::json& j, const std::string& file);
/// Reads a plan file (InputError with line/column on malformed JSON).
Plan load_plan(const std::string& path);
/// Writes a plan file (to a temporary then renamed, so no half-written file).
void save_plan(const Plan& plan, const std::string& path);

}  // namespace catlas
