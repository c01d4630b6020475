// Sweeps of many loop runs (docs/sweep.md): the paper's scalability
// scenarios, the list of cells a sweep runs and its shards, the results file
// DIR/results.jsonl, and the summary by (N, M). Running the cells (worker
// processes) is the command-line tool's part (`catlas sweep`).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "catlas/error.hpp"
#include "catlas/settings.hpp"

namespace catlas {

/// The paper's scalability scenario as scenario JSON: an n x n grid, m robots
/// of each class a, b, c, 15·m units of h1 and of h2 at cells drawn by one
/// std::mt19937_64 seeded with `seed` (docs/sweep.md, "Generated scenarios").
/// Deterministic: the same arguments give the same JSON on every platform.
/// Requires n >= 2 and m >= 1.
nlohmann::json scalability_scenario(int n, int m, unsigned long long seed);

/// One unit of work of a sweep: a generated scalability scenario or one of
/// the user's scenario files.
struct SweepCell {
  std::string id;     ///< "n5-m3-s2", or the file's stem ("<stem>-s2")
  std::string group;  ///< summary row: "n5-m3", or the file's stem
  int n = 0;          ///< grid side; 0 for a user file
  int m = 0;          ///< robots per class; 0 for a user file
  /// Loop seed; a user file without --seeds keeps its own loop.seed.
  std::optional<unsigned long long> seed;
  std::string file;  ///< the user's scenario; empty for a generated one
  bool generated() const { return file.empty(); }
};

/// Parses `--grid` ("N=5,6,7,8", "5-8", "N=5,7-8"): distinct grid sides in
/// 2..100, in the order given. InputError "cli.sweep_grid" otherwise.
std::vector<int> parse_grid_sizes(const std::string& text);

/// Parses `--robots` ("M=1,2,3", "1-5"): distinct robot counts per class in
/// 1..1000. InputError "cli.sweep_robots" otherwise.
std::vector<int> parse_robot_counts(const std::string& text);

/// Parses a whole number in [min, max] given to `option` (e.g. --seeds, -j);
/// InputError `id` naming the option otherwise.
int parse_sweep_count(const std::string& text, const std::string& option,
                      const std::string& id, int min, int max);

/// `--shard I/N`: this process runs the cells whose index modulo `count` is
/// `index - 1`.
struct Shard {
  int index = 1;  ///< 1-based
  int count = 1;
};

/// Parses "I/N" with 1 <= I <= N; InputError "cli.sweep_shard" otherwise.
Shard parse_shard(const std::string& text);

/// Most cells one sweep may have, generated and files together: each is a
/// worker process and a line of results.jsonl, and the list of cells is made
/// before the first one runs.
inline constexpr long long kMaxSweepCells = 1000000;

/// Throws InputError "limit.sweep_cells" (at the options that multiply) when
/// grid_sizes × robot_counts × seeds grid cells plus files × seeds file cells
/// (× 1 without seeds; the grid's seeds default to 1) exceed
/// kMaxSweepCells. Counted before anything is made.
void check_sweep_size(size_t grid_sizes, size_t robot_counts, size_t files,
                      std::optional<int> seeds);

/// The cells of a grid sweep in their fixed order: for each N (as given),
/// each M (as given), seeds 0..seeds-1. check_sweep_size first.
std::vector<SweepCell> scalability_cells(const std::vector<int>& sizes,
                                         const std::vector<int>& robots,
                                         int seeds);

/// The cells of user scenario files, in the order given: one per file (its
/// own loop.seed, id = stem), or with `seeds` one per file and seed
/// 0..seeds-1 (id "<stem>-s<k>"). check_sweep_size first; InputError
/// "cli.sweep_duplicate_id" when two files have the same stem.
std::vector<SweepCell> file_cells(const std::vector<std::string>& files,
                                  std::optional<int> seeds);

/// The cells of a sweep: the generated ones, then the files'. InputError
/// "cli.sweep_duplicate_id" at the file when a file's cell has the id or
/// the group of a generated cell (n5-m1-s0.json next to --grid N=5
/// --robots M=1): the two would share their files and summary row.
std::vector<SweepCell> join_cells(std::vector<SweepCell> generated,
                                  const std::vector<SweepCell>& files);

/// The cells of one shard: cells[i] with i % shard.count == shard.index - 1.
std::vector<SweepCell> shard_cells(const std::vector<SweepCell>& cells,
                                   const Shard& shard);

/// Settings passed to every `catlas run` of a sweep.
struct SweepRunSettings {
  int threads = 1;  ///< --threads
  /// The settings given to the sweep (its options; the table's records,
  /// settings.hpp), passed on to every run by their flags. A setting the
  /// table gives the sweep a default of its own for (--repair off,
  /// --isolate off) is passed with that default when not given.
  SettingValues given;
  /// Passed on to every run as they are, last (e.g. the sweep's share of
  /// the memory limit, --max-memory).
  std::vector<std::string> extra_args;
};

/// The settings a sweep's folder keeps (DIR/sweep.json), to refuse a start
/// or a merge that would mix results of other settings: those the sweep
/// takes that can change results (SettingRecord::changes_results), by
/// their option's name ("time_limit" for --time-limit). `time_limit`,
/// `max_iterations` (null when not given) and `oracle` always, `repair`
/// when on, the others when given: what catlas wrote before the table.
nlohmann::json sweep_settings_json(const SettingValues& given);

/// The scenario a cell runs: DIR/cells/<id>.json when generated, else the
/// user's file.
std::string cell_scenario_path(const std::string& dir, const SweepCell& cell);
/// Where the cell's `catlas run` writes its result: DIR/cells/<id>.result.json.
std::string cell_result_path(const std::string& dir, const SweepCell& cell);
/// Where the cell's output goes: DIR/cells/<id>.log.
std::string cell_log_path(const std::string& dir, const SweepCell& cell);

/// The arguments (after the program name) of the cell's process:
/// run SCENARIO -o RESULT --quiet --threads T [--seed S], then every
/// setting of `settings.given` (and each sweep default of the table) by
/// its flag, in the table's order, then `settings.extra_args`.
std::vector<std::string> run_arguments(const std::string& dir,
                                       const SweepCell& cell,
                                       const SweepRunSettings& settings);

/// One line of DIR/results.jsonl: how one cell's run ended.
struct SweepRecord {
  std::string id;
  std::string group;
  int n = 0;  ///< 0 for a user file
  int m = 0;
  std::optional<unsigned long long> seed;  ///< the loop seed, when known
  std::string file;                        ///< the user's scenario, if any
  bool ok = false;     ///< status "ok" (the run finished) or "failed"
  int exit_code = 0;   ///< of `catlas run`; 128 + signal when killed
  std::string error;   ///< why it failed
  double seconds = 0;  ///< wall time of the run process
  std::optional<double> solve_seconds;  ///< Σ build + solve over iterations
  int iterations = 0;
  bool converged = false;
  double satisfaction_planned = 0;   ///< of the last iteration
  double satisfaction_executed = 0;  ///< of the last iteration
  std::optional<double> oracle;      ///< oracle satisfaction (--oracle)
  /// Rounds of the run whose status is not "optimal" (absent in records
  /// written before the field existed).
  std::optional<int> unproven_rounds;
  /// The largest relative gap over the run's rounds, +infinity when a round
  /// has no bound (JSON null); absent with unproven_rounds.
  std::optional<double> max_gap;
  // What the run says of itself (its result file's provenance and
  // stop_reason; empty or null in records of runs that did not).
  std::string catlas;         ///< the catlas version of the run
  std::string scenario_hash;  ///< the hash of the scenario's bytes
  std::string stop_reason;    ///< why the loop stopped
  /// "time_limit" when a round of the run was cut by time
  /// (round_stopped_by), else empty.
  std::string stopped_by;
  /// The settings in force, as the result file's provenance has them
  /// ({name: {value, source}}, the sources from the sweep's point of view);
  /// null when unknown.
  nlohmann::json settings;
};

/// The ok record of a cell from its result file's JSON (docs/result-format.md),
/// with what its provenance says. InputError "sweep.result" when
/// the JSON lacks a field or the run was interrupted.
SweepRecord record_from_result(const SweepCell& cell,
                               const nlohmann::json& result, double seconds);

/// The failed record of a cell.
SweepRecord failed_record(const SweepCell& cell, int exit_code,
                          std::string error, double seconds);

/// A record as one JSON object (one line of results.jsonl) and back;
/// record_from_json throws InputError "sweep.results_record" at `where`.
nlohmann::json record_to_json(const SweepRecord& record);
SweepRecord record_from_json(const nlohmann::json& j,
                             const SourceLocation& where);

/// Reads a results file, every line in file order; a missing file has no
/// records. A last line without its newline is an unfinished write and is
/// ignored. InputError "sweep.results_syntax" / "sweep.results_record" at
/// path:line for any other bad line (all of them reported).
std::vector<SweepRecord> read_results(const std::string& path);

/// Appends one record as one line with a single write, then fsync. Drops an
/// unfinished last line first. InputError "io.write" if it cannot.
void append_result(const std::string& path, const SweepRecord& record);

/// One record per cell id, in order of first appearance: the last ok
/// record, else the last failed one.
std::vector<SweepRecord> latest_records(
    const std::vector<SweepRecord>& records);

/// Throws InputError "cli.sweep_duplicate_id" at `results` when a record
/// has the id of one of `cells` but not its kind (a generated cell's record
/// from a scenario file of that name, or the reverse): resuming would take
/// the one for the other.
void check_records_match(const std::vector<SweepCell>& cells,
                         const std::vector<SweepRecord>& records,
                         const std::string& results);

/// The cells still to run: those without an ok record (failed ones are
/// retried).
std::vector<SweepCell> remaining_cells(const std::vector<SweepCell>& cells,
                                       const std::vector<SweepRecord>& records);

/// The results of several sweep folders (shards) joined: DIR/results.jsonl
/// of each, deduplicated by cell id as latest_records does (later folders
/// win between two ok records). InputError "sweep.no_results" when a folder
/// has no results.jsonl.
std::vector<SweepRecord> merge_results(const std::vector<std::string>& dirs);

/// One row of the summary: the cells of one (N, M), or of one user file.
struct SweepSummaryRow {
  std::string group;
  int n = 0;  ///< 0 for a user file
  int m = 0;
  int cells = 0;     ///< ok + failed
  int failures = 0;  ///< failed cells
  // Over the ok cells; NaN when there is none.
  double mean_seconds = 0;
  double max_seconds = 0;
  double mean_iterations = 0;
  double mean_planned = 0;   ///< final planned satisfaction
  double mean_executed = 0;  ///< final executed satisfaction
  /// Σ unproven_rounds over the ok cells that report it; NaN when none does.
  double unproven_rounds = 0;
  /// Largest max_gap over those cells (+infinity when a round had no bound);
  /// NaN when none reports it.
  double max_gap = 0;
  /// The ok cells whose run had a round cut by time (stopped_by); NaN when
  /// no ok cell's record says why its run stopped (records written before
  /// they did).
  double time_limited = 0;
};

/// Groups latest_records(records) by group: generated groups by (N, M)
/// ascending, then user files in order of first appearance.
std::vector<SweepSummaryRow> summarize(const std::vector<SweepRecord>& records);

/// What the newest record of every cell says of its run, for the summary's
/// head: the catlas versions, and the settings that change results
/// (SettingRecord::changes_results) that every ok cell ran with ("name
/// value (source)"), then the names of those that differ between cells.
/// Empty when no record has settings.
std::string summary_provenance(const std::vector<SweepRecord>& records);

/// The summary as CSV (header line, one line per row; NaN as an empty field).
std::string summary_csv(const std::vector<SweepSummaryRow>& rows);

/// The summary as an aligned text table; without run times when
/// `with_timings` is false (for byte-comparisons).
std::string summary_table(const std::vector<SweepSummaryRow>& rows,
                          bool with_timings = true);

/// The sweep's picture: mean run time against M (one line per N) and mean
/// iterations against M. Empty when no row is a generated (N, M) group.
std::string summary_svg(const std::vector<SweepSummaryRow>& rows);

}  // namespace catlas
