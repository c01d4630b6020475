// The one reader of catlas' result files (catlas run -o, a sweep's cell
// results): what the pictures, the report, the viewer and the sweep's records
// read of them, every problem collected at its JSON path before one
// InputError is thrown.
//
// Users (besides result_file.cpp, which defines it): report (render.cpp);
// sweep (sweep.cpp); the CLI through render.hpp's result_iterations.
#pragma once

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace catlas::detail {

/// One iteration of a result file.
struct ResultIteration {
  double iteration = 0;
  std::optional<double> alpha, exploration, solve_seconds, build_seconds;
  std::string status;      ///< empty if absent
  std::string stopped_by;  ///< "time_limit" when the round was cut by time
  double planned = 0, executed = 0;
  /// The round's relative gap; null or absent (no bound) is infinite.
  double gap = std::numeric_limits<double>::infinity();
  std::map<std::string, double> errors;       ///< estimation_error
  std::map<std::string, double> truth_total;  ///< optional (dynamics)
};

/// What catlas reads of a result file.
struct ResultFile {
  std::string scenario;
  std::optional<unsigned long long> seed;
  std::optional<bool> converged;
  bool interrupted = false;
  std::vector<ResultIteration> iterations;
  std::optional<double> oracle;  ///< oracle.satisfaction
  std::string stop_reason;       ///< empty if absent
  nlohmann::json provenance;     ///< null if absent (an older result file)
};

/// Reads `root` as a result file: an object with `iterations`, an array of
/// objects each with the numbers `iteration`, `satisfaction_planned`,
/// `satisfaction_executed` and the object `estimation_error` {resource:
/// number}, and optionally the numbers `alpha`, `exploration`,
/// `solve_seconds`, `build_seconds`, `gap` (or null), the strings `status`,
/// `stopped_by` and the object `truth_total`; at the top the optional
/// `scenario`, `seed` (a non-negative integer), `converged` and
/// `interrupted` (booleans), `oracle` ({satisfaction: number}),
/// `stop_reason` and `provenance`. Every problem is a diagnostic `id` at
/// `file` and its JSON path; they are thrown together as one InputError.
ResultFile read_result_file(const nlohmann::json& root, const std::string& file,
                            const std::string& id);

}  // namespace catlas::detail
