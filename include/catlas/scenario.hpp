// A planning problem as read from a scenario JSON file
// (docs/scenario-format.md). Everything is resolved to dense indices and
// validated.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "catlas/environment.hpp"
#include "catlas/formula.hpp"
#include "catlas/settings.hpp"

namespace catlas {

/// A resource type h; divisible resources take real amounts, indivisible ones
/// integer amounts.
struct Resource {
  std::string name;
  bool divisible = true;
};

/// Storage capacity of one robot of a class: either one uniform budget shared
/// by all resources (Σ_h carried ≤ uniform) or a per-resource bound.
struct Capacity {
  bool uniform = true;
  double total = 0;  ///< κ_g when uniform
  std::vector<double>
      per_resource;  ///< κ_{g,h} when !uniform, by resource index
  /// What one robot can carry of resource h alone.
  double of(int h) const { return uniform ? total : per_resource.at(h); }
};

/// A class's sensor: per-resource noise σ_{g,h} (0 = exact) and radius ρ_g in
/// hops (0 = only the state the robot stands on).
struct Sensor {
  std::vector<double> sigma;  ///< by resource index, default 0
  int radius = 0;
};

/// A robot class g ⊆ C.
struct RobotClass {
  std::string name;
  std::vector<std::string> capabilities;
  Capacity capacity;
  Sensor sensor;
  /// f_g: the probability that a working robot of the class breaks down
  /// during a time step, for good (docs/formulation.md section 14); 0 never.
  double failure = 0;
  bool has(const std::string& capability) const {
    for (const auto& c : capabilities)
      if (c == capability) return true;
    return false;
  }
};

/// One robot j (a scenario's `count` is expanded into several robots).
struct Robot {
  std::string id;  ///< "<class>.<n>", n counting from 1 within the class
  int cls = 0;     ///< class index
  int start = 0;   ///< initial state index
};

/// Prior of the per-(state, resource) Kalman filters and the weights α_h of
/// the uncertainty map (docs/formulation.md section 10).
struct BeliefSettings {
  double prior_mean = 0.0;
  double prior_variance = 3.0;
  std::vector<double> weights;  ///< α_h by resource index, default 1
  /// n0: the travel belief's prior counts are n0 times the probabilities of
  /// the edges' `durations`. > 0.
  double travel_prior_count = 1.0;
};

/// The iterative loop (docs/formulation.md section 11). The defaults are the
/// table's (settings.hpp).
struct LoopSettings {
  double alpha = setting_default(Setting::kAlpha);  ///< α0
  /// α *= decay after every iteration
  double decay = setting_default(Setting::kDecay);
  int max_iterations =
      static_cast<int>(setting_default(Setting::kMaxIterations));
  int patience = static_cast<int>(setting_default(Setting::kPatience));
  double tolerance = setting_default(Setting::kTolerance);  ///< ε
  unsigned long long seed =
      static_cast<unsigned long long>(setting_default(Setting::kSeed));
  /// w in J_sat + w·α·J_exp
  double exploration_weight = setting_default(Setting::kExplorationWeight);
  // --- risk-aware stocks ---
  /// ε: plan on the stock each state holds with probability >= 1 − ε under
  /// the belief (risk_stocks); 0 plans on the mean. 0 <= ε < 0.5.
  double risk = setting_default(Setting::kRisk);
  // --- end risk-aware stocks ---
  // --- travel risk ---
  /// EPS of the chance-constrained travel plans (plan_with_travel_risk): the
  /// round plans on durations under which its plan succeeds with
  /// probability >= 1 − EPS; negative (the default): on the nominal weights.
  /// 0 <= EPS < 1 when set.
  double travel_risk = -1;
  // --- end travel risk ---
};

/// MILP solver settings. The defaults are the table's (settings.hpp).
struct SolverSettings {
  double time_limit_s = setting_default(Setting::kTimeLimit);
  double mip_gap = setting_default(Setting::kGap);
  int threads = static_cast<int>(setting_default(Setting::kThreads));
  /// Each solve in a child process, so that a crash inside the solver fails
  /// that solve, not the run (SolverOptions::isolate).
  bool isolate = setting_default(Setting::kIsolate) != 0;
  /// The solver backend's id ("cbc", "cbc-program"; SolverOptions::backend).
  std::string backend = "cbc";
  /// The constructive MIP start (PlannerOptions::heuristic_start).
  bool heuristic = setting_default(Setting::kHeuristic) != 0;
  /// One round per switch time of an until at time 0
  /// (PlannerOptions::until_cases).
  bool until_cases = setting_default(Setting::kUntilCases) != 0;
  /// The whole search before a second until case
  /// (PlannerOptions::until_whole_search).
  bool until_search = setting_default(Setting::kUntilSearch) != 0;
};

// --- dynamics ---
/// How the world changes between iterations of the loop (docs/formulation.md
/// section 11, "Dynamics"; the scenario's `dynamics` key).
struct DynamicsSettings {
  /// true (default, the paper's Remark): every iteration starts from `truth`.
  /// false: the truth carries over, what an iteration consumed stays consumed
  /// and what it moved stays moved, and `production` is added.
  bool reset = true;
  /// Π[h, q], added to the truth after every iteration (only with reset
  /// false): H×Q, >= 0, whole numbers for indivisible resources; empty when
  /// nothing is produced.
  Eigen::MatrixXd production;
  /// Q_h, added to the belief's variance of resource h at every state after
  /// every iteration (the Kalman filter's predict step), by resource index,
  /// >= 0; empty for 0 everywhere (the filter without process noise).
  std::vector<double> process_variance;
  /// Whether anything differs from the defaults.
  bool given() const;
};
// --- end dynamics ---

/// A validated planning problem.
struct Scenario {
  std::string name;
  std::string description;  ///< the file's "description" ("" if none)
  std::string file;         ///< path it was read from ("" if built in code)
  std::string lomap_file;   ///< the LOMAP file of the environment, if any
  Environment env;
  std::vector<Resource> resources;
  std::vector<RobotClass> classes;
  std::vector<Robot> robots;
  Eigen::MatrixXd truth;      ///< R[h, q]: rows resources, cols states
  std::string specification;  ///< the formula text
  Formula formula;            ///< parsed specification
  int horizon = 0;            ///< K = bound(formula)
  BeliefSettings belief;
  LoopSettings loop;
  SolverSettings solver;
  /// The settings the file gives (loop and solver keys present), for
  /// settings_in_force to say where a value came from.
  std::vector<Setting> given_settings;
  DynamicsSettings dynamics;  ///< between iterations (default: none)
  // ---- exchange states ----
  /// The designated exchange states of the `exchange` key, by state index
  /// (docs/scenario-format.md, "exchange"); empty when the key is absent,
  /// which designates every state.
  std::vector<char> exchange_states;
  /// Robots may pick up, put down or hand over resources at q.
  bool exchanges_at(int q) const {
    return exchange_states.empty() || exchange_states[q] != 0;
  }
  /// Some state is not an exchange state (the key is given and does not
  /// name every state); set by the reader with exchange_states.
  bool exchange_limited = false;
  /// Exchanges are restricted somewhere: only then do the monitor, the
  /// model and the planner apply the rule (with every state named they do
  /// exactly what they do without the key).
  bool exchange_restricted() const { return exchange_limited; }
  // ---- end exchange states ----

  // ---- travel uncertainty ----
  /// Some edge has a duration distribution or may be blocked, or some class
  /// may fail: the simulator draws, and the plans report their success
  /// probability (docs/formulation.md section 14).
  bool has_travel_uncertainty() const {
    if (env.has_travel()) return true;
    for (const RobotClass& g : classes)
      if (g.failure > 0) return true;
    return false;
  }
  // ---- end travel uncertainty ----

  int find_resource(const std::string& resource) const {
    for (int h = 0; h < static_cast<int>(resources.size()); ++h)
      if (resources[h].name == resource) return h;
    return -1;
  }
  int find_class(const std::string& cls) const {
    for (int g = 0; g < static_cast<int>(classes.size()); ++g)
      if (classes[g].name == cls) return g;
    return -1;
  }
  int num_resources() const { return static_cast<int>(resources.size()); }
  int num_classes() const { return static_cast<int>(classes.size()); }
};

/// Reads and validates a scenario file. Throws InputError listing every
/// problem found (file, line/column or JSON path, what was expected).
Scenario load_scenario(const std::string& path);

/// Same, from JSON text; `file` names it in messages and anchors relative
/// paths (a "lomap" environment file is relative to the scenario file).
Scenario parse_scenario(const std::string& text, const std::string& file);

/// The scenario as a scenario file's JSON, which parse_scenario reads back
/// to an equal scenario (the same states, edges, resources, classes, robots,
/// truth, specification and settings): the environment written out as its
/// states (labels, `xy`, `shape`) and edges whatever form it was read from
/// (a LOMAP file or a grid), every setting given, the robots of one class at
/// one start in a row as one entry with `count`. Numbers read back exactly.
nlohmann::ordered_json scenario_to_json(const Scenario& scenario);
/// The JSON Schema (draft 2020-12) of scenario files (`catlas schema`),
/// generated from the tables the reader reads them with: every key, which
/// are required, the types and ranges, no other key. What it cannot say
/// (names declared elsewhere in the file, the formula) only the reader
/// checks.
nlohmann::ordered_json scenario_schema();

/// The settings `command` ("plan", "run", "sweep", ...) runs `scenario`
/// with: every setting of the table the command takes (SettingRecord::in),
/// each as `given` (a command-line option or a keyword, source kOption),
/// else the command's own default where the table gives one (kDefault),
/// else the scenario's value (kScenario when the file gives it, else the
/// table's default, kDefault). A given
/// setting whose value SettingRecord::check refuses is an InternalError:
/// front ends check values first.
SettingValues settings_in_force(const Scenario& scenario,
                                const std::string& command,
                                const SettingValues& given);

/// The scenario's value of a setting it holds (SettingRecord::scenario_key),
/// as JSON; null for one it does not hold.
nlohmann::json scenario_setting(const Scenario& scenario, Setting id);

/// Builds a scenario from parts (used by the sweep generator and tests);
/// validates like the file reader.
Scenario make_scenario(std::string name, Environment env,
                       std::vector<Resource> resources,
                       std::vector<RobotClass> classes,
                       std::vector<Robot> robots, Eigen::MatrixXd truth,
                       const std::string& specification);

/// The rule for claims on indivisible resources (docs/formulation.md section
/// 4, "Claims"): a claim with credit c consumes c·rs(h) of every requested h
/// at every state of its region, and for an indivisible h that amount must
/// be a whole number. Returns the largest credit c' ≤ `credit` (c' ≥ 0) for
/// which c'·rs(h) is whole, within 1e-9, for every indivisible resource the
/// task requests; `credit` itself when it requests none. Unknown resource
/// names are ignored.
double whole_unit_credit(const Scenario& scenario, const Task& task,
                         double credit);

/// The robots (indices, ascending) whose start has no walk that is at a state
/// at step K (at_a_state_at with its default work limit; a robot whose check
/// hits the limit is not listed). With one of them every round is infeasible
/// (docs/formulation.md section 3): `catlas validate` and `catlas run` (before
/// its loop) warn of them, `catlas plan` names them with an infeasible status.
std::vector<int> robots_without_walk(const Scenario& scenario);

}  // namespace catlas
