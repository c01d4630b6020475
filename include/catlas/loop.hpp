// The iterative loop of the paper's Algorithm 1 (docs/formulation.md section
// 11): plan on the belief, execute, observe, update the belief, decay α.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "catlas/belief.hpp"
#include "catlas/execution.hpp"
#include "catlas/planner.hpp"
#include "catlas/travel.hpp"

namespace catlas {

// --- repair during execution ---
/// One repair (docs/formulation.md section 11, "Repair"): a pickup found less
/// than the plan expected, and the robots replanned the rest of the horizon
/// from where they stood.
struct RepairRecord {
  int time = 0;  ///< k: the robots replanned [k, K] from their states at k
  /// What departed from the plan: "shortfall" (a pickup found less than
  /// the plan expected), "late" (a robot still on an edge when the plan has
  /// it arrive), "closed" (a robot found its edge closed) or "breakdown".
  std::string cause = "shortfall";
  /// The trigger: its time and robot; for a shortfall the pickup (departure
  /// time, robot, state, resource) and the amounts; for the others the
  /// state the robot was at or left (resource empty, amounts 0).
  int trigger_time = 0;
  std::string robot;
  std::string state;
  std::string resource;
  double expected = 0;  ///< what the plan took there
  double found = 0;     ///< what the robot really took
  /// J_sat on the truth of finishing the plan without this repair, and of
  /// the plan repaired (prefix executed + replanned suffix, monitor-scored).
  double satisfaction_before = 0;
  double satisfaction_after = 0;
  /// J_sat the repair round planned for the rest of the mission (its
  /// formula over [k, K], on the stocks it planned on).
  double satisfaction_planned = 0;
  std::string status;  ///< the repair round's solver status
  /// What stopped the repair round's search short of a proof: "work" (its
  /// node budget, the same on every machine), "time_limit" (it may differ
  /// between machines), empty when none did.
  std::string stopped_by;
  double solve_seconds = 0;
  /// J_sat the robots expect (on what they know at k) from going on with the
  /// plan and from the repaired plan; the repair is taken only when the
  /// second is higher (`accepted`), else the plan goes on unchanged.
  double expected_before = 0;
  double expected_after = 0;
  bool accepted = false;
};

/// A plan executed with repairs.
struct RepairedPlan {
  Plan plan;  ///< the plan the robots finally followed (planned amounts)
  std::vector<RepairRecord> repairs;
};

/// How repairs are made: the planner options of the round (α and w as the
/// round had them), its risk level ε and at most `max_repairs` repairs.
struct RepairOptions {
  PlannerOptions planner;
  double risk = 0;
  int max_repairs = 5;
  /// Solves the repair rounds (not owned); null: make_solver(planner.solver)
  /// for each.
  MilpSolver* solver = nullptr;
};

/// Executes `plan` against world.truth and repairs it (docs/formulation.md
/// section 11, "Repair"). The iteration's travel is drawn as the simulator
/// draws it from the same state of `rng` (draw_travel; nothing without
/// travel uncertainty), so that every plan tried meets the same closed
/// edges, breakdowns and durations. A repair is triggered by the first
/// departure from the plan at a time t (after the previous trigger): a
/// pickup that takes less than the plan expected (t its departure; not a
/// robot leaving short by no more than it arrived, which only carries on a
/// deficit found earlier), or a
/// robot not where the plan has it (late, stopped at a closed edge, broken
/// down; t the first such step). What the robots know then: `belief`
/// updated (on a copy) with the observations of the executed prefix (drawn
/// from a copy of `rng`), its risk stocks (ε), the piles found short as they
/// are, the closed edges found, the breakdowns, and the robots on an edge
/// arriving at the shortest duration still possible.
///
/// For a top-level ∧ / ∨ of `F[a,b] T` operands, travel without
/// uncertainty, no exchange states and stocks that reset, a shortfall is
/// repaired as it always was: at the first k >= t at which every robot
/// stands at a state and no claimed instance runs, the rest of the mission
/// (the operands still open and not fully paid, windows shifted by k) is
/// planned from the robots' states (plan_round). Otherwise (any formula,
/// robots on edges, exchange states, stocks that carry over) the repair is
/// made at k = t on the whole horizon with the executed prefix pinned: one
/// class per robot, every departure before k, the robots on an edge until
/// they arrive, the broken-down robots (without their capabilities) to the
/// end, the loads taken and the claims of instances ended by k fixed, the
/// edges found closed left out, the edges the prefix took planned on the
/// shortest duration seen; the formula's own encoding then counts what the
/// prefix satisfied or violated. The repaired plan is the realised prefix
/// with the new rest, scored by the monitor on the whole horizon (the
/// round starts from going on with the plan: its remaining moves in order,
/// late ones late); it is taken only when its J_sat on what the robots know
/// at k is higher than that of going on (the syntactic repair: no lower).
/// Repeats at most options.max_repairs times. Deterministic for a given rng
/// state.
RepairedPlan repair_plan(const Scenario& world, const Plan& plan,
                         const Belief& belief, const RepairOptions& options,
                         const std::mt19937_64& rng);

/// The same with the iteration's travel given (`draw`, e.g. a test's own);
/// `rng` then serves the observations only.
RepairedPlan repair_plan(const Scenario& world, const Plan& plan,
                         const Belief& belief, const RepairOptions& options,
                         const std::mt19937_64& rng, const TravelDraw& draw);

/// Kept for callers that ask: repair_plan repairs every scenario, so this
/// is always nullopt.
std::optional<std::string> repair_unsupported(const Scenario& world);
// --- end repair during execution ---

/// What came back from executing one plan.
struct ExecutionOutcome {
  Plan executed;                          ///< what really happened
  double satisfaction = 0;                ///< J_sat achieved (on the truth)
  std::vector<Observation> observations;  ///< for the belief update
  int states_observed = 0;
  /// What the executed plan left after step K (H×Q, Execution::left); empty
  /// when the executor does not know. The loop without reset
  /// (scenario.dynamics.reset false) carries it over as the next truth.
  Eigen::MatrixXd left;
  /// The repairs made during execution (empty without repair).
  std::vector<RepairRecord> repairs;
  /// What happened on the way (travel uncertainty): the
  /// traversals and their durations (the travel belief learns from them),
  /// closed edges found, breakdowns. Empty from an executor that does not
  /// sample travel.
  TravelEvents travel;
};

/// Executes a plan and reports observations. The simulator is one; a real
/// robot team is another.
using Executor =
    std::function<ExecutionOutcome(const Plan& plan, int iteration)>;
/// An Executor that also sees the belief the round planned on (before this
/// round's observations are applied), e.g. to hand it to a user's simulator.
using BeliefExecutor = std::function<ExecutionOutcome(
    const Plan& plan, int iteration, const Belief& belief)>;

/// An executor that is also given the world the round runs in: the scenario
/// with this iteration's truth, which changes between iterations when
/// scenario.dynamics.reset is false (docs/formulation.md section 11).
using WorldExecutor = std::function<ExecutionOutcome(
    const Plan& plan, int iteration, const Belief& belief,
    const Scenario& world)>;

/// The simulator of docs/formulation.md sections 9-10 as an Executor: executes
/// against scenario.truth and draws observations from `rng` (which must
/// outlive the executor). It does not report ExecutionOutcome::left, so it
/// serves only scenarios whose truth resets; world_simulator serves all.
Executor simulator_executor(const Scenario& scenario, std::mt19937_64& rng);

/// The simulator as a WorldExecutor: executes against world.truth, reports
/// what the plan left (ExecutionOutcome::left) and observes, with noise from
/// `rng` (which must outlive it), world.truth when world.dynamics.reset is
/// true (exactly simulator_executor) and what the plan left when it is false;
/// then a reading of 0, which is exact (presence is perfect), is reported
/// with σ = 0, so the filter knows a pile it saw consumed is gone.
WorldExecutor world_simulator(std::mt19937_64& rng);
/// The same, executing with a user's model of the world (execute_plan with
/// `hooks`, which is copied).
WorldExecutor world_simulator(std::mt19937_64& rng, ExecutionHooks hooks);

/// One iteration's figures.
struct IterationRecord {
  int iteration = 0;
  double alpha = 0;
  std::string status;
  /// The solver's best bound on the round's objective and the relative gap
  /// to the plan's objective (gap ≤ the MIP gap when proven; infinite when
  /// the round found no plan).
  double best_bound = 0;
  double gap = 0;
  double satisfaction_planned = 0;
  double satisfaction_executed = 0;
  double exploration = 0;
  std::map<std::string, double> estimation_error;  ///< after the update
  double uncertainty_total = 0;                    ///< after the update
  int states_observed = 0;
  double solve_seconds = 0;
  double build_seconds = 0;
  int variables = 0;
  int constraints = 0;
  /// Per resource name: Σ_q R[h, q], the true amount before this iteration.
  std::map<std::string, double> truth_total;
  Eigen::MatrixXd stocks;  ///< the stocks this round planned on
  Eigen::VectorXd omega;   ///< the uncertainty map this round planned with
  Plan plan;               ///< the plan of this round
  Plan executed;           ///< what the executor reported
  // --- risk-aware stocks and repair ---
  /// ε of the round, and J_sat of the plan on the belief mean
  /// (planning_stocks; satisfaction_planned is on the risk stocks).
  double risk = 0;
  double satisfaction_planned_mean = 0;
  std::vector<RepairRecord> repairs;  ///< made while executing this plan
  // --- end risk-aware stocks and repair ---
  // --- travel uncertainty: recorded in scenarios with it ---
  /// plan_success_probability of the plan (on the travel law it planned on).
  double success_probability = 1;
  int travel_rounds = 0;  ///< planning rounds of the travel-risk search
  /// travel_error of the belief after this iteration's update.
  double travel_error = 0;
  /// What happened on the way (travel_events_json of the executor's
  /// TravelEvents: as_planned, late, closed, breakdowns); null when the
  /// executor reported none.
  nlohmann::json travel;
  // --- end travel uncertainty ---
};

struct LoopResult;

/// How to run the loop.
struct LoopOptions {
  /// α0 (`alpha`), `decay`, `max_iterations`, `patience`, `tolerance` ε and
  /// the exploration weight w, as a scenario's `loop` settings give them.
  /// `seed` is not read by run_loop (the executor holds the random source);
  /// the CLI seeds the simulator with it.
  LoopSettings settings;
  /// How each round is planned; run_loop sets encoder.alpha (the α of the
  /// round) and encoder.exploration_weight (settings.exploration_weight)
  /// every round.
  PlannerOptions planner;
  bool oracle = false;  ///< finish with a round planned on the truth, α = 0
  /// Polled between iterations; true stops the loop (Ctrl-C).
  std::function<bool()> stop_requested;
  /// Whether the result records repairs (the executor makes them, e.g.
  /// repairing_simulator): to_json then writes every iteration's `repairs`.
  bool repair = false;
  /// Go on from this result of a loop that stopped before its end (as
  /// `on_progress` reported it, or read_loop_state read it back): its
  /// iterations stay, and the loop continues with its belief, truth and
  /// count of stable iterations. With the executor's random source where it
  /// was then (read_loop_state), the result is the one of a loop that never
  /// stopped. Not owned; may be null.
  const LoopResult* resume = nullptr;
  /// Called after every iteration with the result so far (for a journal:
  /// write_loop_state).
  std::function<void(const LoopResult&)> on_progress;
};

/// world_simulator with repair during execution: the plan is first repaired
/// against world.truth (repair_plan with the belief the round planned on,
/// the planner options of `loop` with the iteration's α = α0·decay^i and w,
/// and its risk level), then executed and observed as world_simulator does;
/// ExecutionOutcome::repairs lists the repairs. `loop` is copied.
WorldExecutor repairing_simulator(std::mt19937_64& rng, const LoopOptions& loop,
                                  int max_repairs = 5);

/// The scenario's settings as planner options: the exploration weight
/// `loop.exploration_weight` and the solver's `time_limit_s`, `mip_gap` and
/// `threads` (the rest at PlannerOptions' defaults, α = 1).
PlannerOptions planner_options(const Scenario& scenario);

/// The planner options of the loop's round `iteration` (from 0): the loop's
/// planner options with α = settings.alpha·decay^iteration and the loop's
/// exploration weight. run_loop plans each round with them; an executor that
/// replans (repairing_simulator) uses the same.
PlannerOptions round_planner_options(const LoopOptions& loop, int iteration);

/// The scenario's settings as loop options: settings = scenario.loop,
/// planner = planner_options(scenario).
LoopOptions loop_options(const Scenario& scenario);

/// Where a setting lives in loop options: the loop's settings, the solver's
/// (planner.solver), the travel penalty (planner.encoder), repair and
/// oracle; empty for the input limits.
SettingField loop_field(LoopOptions& options, Setting id);
/// Where a setting lives in the options of one round (catlas plan): α, w,
/// λ (encoder) and the solver's time limit, gap, threads and isolation;
/// empty for the others.
SettingField planner_field(PlannerOptions& options, Setting id);
/// Sets every setting of `values` that the options hold.
void apply_settings(const SettingValues& values, LoopOptions& options);
void apply_settings(const SettingValues& values, PlannerOptions& options);

/// loop_options(scenario) with the settings in force of `command` on top:
/// settings_in_force(scenario, command, given), which `in_force` (when not
/// null) receives, for the result file's provenance.
LoopOptions loop_options(const Scenario& scenario, const std::string& command,
                         const SettingValues& given,
                         SettingValues* in_force = nullptr);

/// "time_limit" when a round's search was cut by time: its plan statistics
/// say `margin_skipped` (the improvers were left out past the limit) or
/// `stopped_by` "time_limit" (a search or the exact solve was cut by the
/// safety net); "work" when the statistics say `stopped_by` "work" (a
/// search stopped at its work budget, the same on every machine; also the
/// exact solve of a round with a node limit, as a repair round's);
/// "memory_limit" when the statistics say so (the model would pass the
/// memory limit, a share of the machine's memory by default, and the
/// round's plan is its start on the graph);
/// otherwise "time_limit" when the status is "feasible" or "no_solution"
/// (a plan whose statistics do not say), else "". Result files, plan files
/// and sweep records call this `stopped_by`.
std::string round_stopped_by(const std::string& status,
                             const nlohmann::json& statistics);

/// The provenance of a command's work on a scenario file (settings.hpp):
/// the version, `command`, the file, the hash of its bytes (content_hash;
/// none when `file` is empty) and the settings in force.
Provenance make_provenance(const std::string& command, const std::string& file,
                           const SettingValues& in_force);

struct LoopResult {
  std::vector<IterationRecord> iterations;
  bool converged = false;
  bool interrupted = false;
  std::optional<double> oracle_satisfaction;
  std::optional<Plan> oracle_plan;
  Belief belief;        ///< final belief
  bool repair = false;  ///< LoopOptions::repair: the records list repairs
  /// Why the loop stopped: "converged", "max_iterations", "interrupted"
  /// (stop_requested), "no_plan" (a round found none); empty while it runs.
  std::string stop_reason;
  /// The truth the next iteration would face (the scenario's with reset).
  Eigen::MatrixXd truth;
  /// Consecutive iterations whose planned J_sat changed by less than the
  /// tolerance (the convergence test's count).
  int stable = 0;
};

/// Runs the loop. `observer` (may be empty) is called after every iteration.
/// Stops at max_iterations, when stop_requested() is true, or when the
/// planned satisfaction changed by less than `tolerance` for `patience`
/// consecutive iterations and the executed satisfaction is no lower than the
/// planned one (equal when planned on the mean without repair).
/// Without reset (scenario.dynamics.reset false) the world changes between
/// iterations: the truth carries over (ExecutionOutcome::left plus
/// dynamics.production; an executor that does not report `left` is an
/// InputError `loop.dynamics`), and the loop never converges: it stops at
/// max_iterations (or a stop request, or a round without a plan). After every
/// iteration the belief gets the predict step with dynamics.process_variance.
LoopResult run_loop(
    const Scenario& scenario, const LoopOptions& options,
    const WorldExecutor& execute,
    const std::function<void(const IterationRecord&)>& observer = {});
/// Same, with an executor that is not given the world.
LoopResult run_loop(
    const Scenario& scenario, const LoopOptions& options,
    const Executor& execute,
    const std::function<void(const IterationRecord&)>& observer = {});
/// Same, with an executor that is also given the current belief.
LoopResult run_loop(
    const Scenario& scenario, const LoopOptions& options,
    const BeliefExecutor& execute,
    const std::function<void(const IterationRecord&)>& observer = {});

/// The progress line of one iteration, as `catlas run` prints it (and
/// Python's run(progress=True)): `iter 2  alpha 0.640  planned 0.667
/// executed 0.667  explored 0.25  error h1 1.67 h2 1.50  solve 20.2s`, with
/// the repairs, the mean's satisfaction under a risk level and the status
/// when not optimal. The iteration is numbered as in the result file (from
/// 0).
std::string progress_line(const IterationRecord& record);
/// The result file (docs/result-format.md); timings included unless
/// `with_timings` is false (for byte-comparisons). Each iteration whose
/// round was cut by time says so (`stopped_by`, round_stopped_by). The
/// command-line tool adds the run's `provenance` (provenance_to_json).
nlohmann::json to_json(const Scenario& scenario, unsigned long long seed,
                       const LoopResult& result, bool with_timings = true);

/// Every setting of a run (the settings of the table that catlas run takes
/// and LoopOptions holds: the loop's settings, the solver's time limit, gap,
/// threads and isolation, repair and oracle) as the journal of catlas run
/// keeps it: {name: value}.
nlohmann::json loop_settings_to_json(const LoopOptions& options);
/// Sets those settings back from that JSON; InputError `resume.settings`
/// (in `file`, at /resume/settings/NAME) when one is missing or outside the
/// table's range.
void apply_loop_settings(const nlohmann::json& settings,
                         const std::string& file, LoopOptions& options);

/// A loop that has not ended, as a journal can keep it: the result so far
/// and the random source of its executor.
struct LoopState {
  LoopResult result;
  std::mt19937_64 rng;
};

/// The `resume` object of a result file written while the loop runs
/// (docs/result-format.md): what run_loop needs to go on
/// besides the result file's iterations (every round's plans, stocks and
/// Ω, the belief, the truth, the count of stable iterations, the random
/// source's state), plus `settings` (the caller's, kept as given, for a
/// resume to compare). Numbers are written so that they read back exactly.
nlohmann::json loop_state_to_json(const Scenario& scenario,
                                  const LoopResult& so_far,
                                  const std::mt19937_64& rng,
                                  nlohmann::json settings);

/// Reads a result file with a `resume` object back into the loop's state:
/// to_json(scenario, seed, state.result) gives the file's iterations again.
/// InputError `resume.*` (located in `file`) when the file is not such a
/// result of this scenario.
LoopState read_loop_state(const Scenario& scenario, const nlohmann::json& file,
                          const std::string& file_name);

}  // namespace catlas
