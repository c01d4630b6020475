// Input limits (docs/limits.md): how large an input catlas accepts. Each is
// checked before the work that would need the memory or the time starts, and
// a violation is an InputError "limit.*" that names the limit and the
// command-line option that raises it.
#pragma once

#include <cstdint>

#include "catlas/settings.hpp"

namespace catlas {

struct Scenario;

/// The largest magnitude of a real number catlas reads where it can reach
/// the solver (amounts, capacities, weights, penalties, settings; files and
/// command-line options alike). Not adjustable: beyond it CBC's coefficient
/// range breaks (Clp asserts on objective entries above 1e25, and products
/// of two such numbers must stay far below that).
inline constexpr double kMaxMagnitude = 1e9;

/// The longest travel time of an edge, in time steps (not adjustable; an edge
/// longer than every horizon is never travelled).
inline constexpr int kMaxEdgeWeight = 1000000;

/// Most solver threads a scenario or an option may ask for.
inline constexpr int kMaxThreads = 1024;

/// The largest value --max-horizon accepts: time arithmetic (t + d, k + W)
/// stays within int.
inline constexpr int kMaxHorizonCeiling = 100000000;

/// The adjustable limits. The defaults (the table of settings, settings.hpp)
/// serve every scenario of the paper with a wide margin.
struct InputLimits {
  /// Largest input file read, in bytes (--max-file-size, in MiB).
  std::int64_t max_file_bytes = static_cast<std::int64_t>(
      setting_default(Setting::kMaxFileSize) * (1 << 20));
  /// Deepest nesting of arrays and objects in a JSON file (--max-json-depth).
  int max_json_depth =
      static_cast<int>(setting_default(Setting::kMaxJsonDepth));
  /// Largest horizon K of a specification (--max-horizon).
  int max_horizon = static_cast<int>(setting_default(Setting::kMaxHorizon));
  /// Most states of an environment (--max-states).
  int max_states = static_cast<int>(setting_default(Setting::kMaxStates));
  /// Most robots of a scenario, counts expanded (--max-robots).
  int max_robots = static_cast<int>(setting_default(Setting::kMaxRobots));
  /// Most memory a model may be estimated to need, in bytes (--max-memory,
  /// in MiB); 0 means default_memory_limit().
  double max_memory_bytes = 0;
};

/// The limits in force in this process (the defaults until set).
const InputLimits& input_limits();

/// Sets the limits of this process (the command-line tool does so from its
/// options before it reads anything).
void set_input_limits(const InputLimits& limits);

/// Half of the physical memory (or of the cgroup's memory limit when lower),
/// 1 GiB if neither can be read.
double default_memory_limit();

/// input_limits().max_memory_bytes, or default_memory_limit() when 0.
double memory_limit();

/// An upper estimate of the planner's model for one round of `scenario`,
/// made from the scenario alone (before anything is built): columns, rows,
/// nonzeros, and the peak memory of building and solving it.
struct ModelSizeEstimate {
  double columns = 0;
  double rows = 0;
  double nonzeros = 0;
  double bytes = 0;
};
ModelSizeEstimate estimate_model_size(const Scenario& scenario);

/// Throws InputError "limit.memory" (located at the scenario file) when the
/// estimate exceeds memory_limit().
void check_model_size(const Scenario& scenario);

/// An upper estimate of the memory the monitor needs to check a plan of
/// `scenario` (occupancy and stock replay over the horizon), in bytes.
double estimate_monitor_bytes(const Scenario& scenario);

/// Throws InputError "limit.memory" when estimate_monitor_bytes exceeds
/// memory_limit().
void check_monitor_size(const Scenario& scenario);

/// An upper estimate of a round made on the graph without its model (the
/// start on the graph, planner.hpp): the monitor's replay
/// (estimate_monitor_bytes), the plan's copies, a step per robot and time
/// step in each, and the exploration improvers' distances and tables, in
/// bytes.
double estimate_graph_round_bytes(const Scenario& scenario);

}  // namespace catlas
