// `catlas sweep ...`: the loop on many scenarios, each cell in its own
// `catlas run` worker process, resumable and shardable; `catlas sweep merge`
// joins the folders of several shards (docs/sweep.md).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/scenario.hpp"
#include "catlas/sweep.hpp"
#include "cli.hpp"

extern char** environ;

namespace catlas::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Seconds a worker gets to exit after SIGTERM before it is killed.
constexpr double kTermGraceSeconds = 5;

struct SweepCommandOptions {
  std::vector<std::string> scenarios;
  std::string grid, robots, seeds, jobs, shard = "1/1", output;
  bool quiet = false;
  bool no_timings = false;
  bool restart = false;
};

struct MergeCommandOptions {
  std::vector<std::string> dirs;
  std::string output;
  bool no_timings = false;
};

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// SIGINT and SIGTERM set g_stop while it lives (no SA_RESTART, so sleeps end
// early); the previous handlers come back afterwards.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &previous_int_);
    ::sigaction(SIGTERM, &action, &previous_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &previous_int_, nullptr);
    ::sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// An exclusive lock on DIR/.lock for as long as it lives: one sweep per
// folder at a time.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) {
    const std::string path = (fs::path(dir) / ".lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
    throw InputError("cli.sweep_busy", SourceLocation{dir, 0, 0, {}},
                     errno == EWOULDBLOCK
                         ? "another catlas sweep is using this folder"
                         : "cannot lock " + path + ": " + std::strerror(errno));
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// "42s", "6m20s", "1h02m".
std::string duration_text(double seconds) {
  const long long s = std::llround(std::max(0.0, seconds));
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%llds", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, s / 60 % 60);
  return buf;
}

// "1 cell", "2 cells".
std::string count_text(size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string self_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InternalError("cannot find the catlas binary: " + ec.message());
  return self.string();
}

int core_count() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void make_folder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError("cli.sweep_output", SourceLocation{dir, 0, 0, {}},
                     "cannot create the folder" +
                         (ec ? ": " + ec.message() : std::string()));
}

// Starts `program args...` with stdout and stderr into `log` (appended to
// with `append`, else replaced) and stdin from /dev/null; returns the pid,
// or -1 with `error` set.
pid_t spawn(const std::string& program, const std::vector<std::string>& args,
            const std::string& log, std::string& error, bool append = false) {
  std::vector<std::string> words = {program};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(
      &files, 1, log.c_str(),
      O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &files, &attributes,
                             argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attributes);
  if (rc != 0) {
    error = "cannot start " + program + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

// The flags of the settings a sweep folder keeps (sweep.json), for messages.
std::string compared_flags() {
  std::string out;
  for (const SettingRecord& s : user_settings())
    if (s.changes_results && s.in("sweep"))
      out += (out.empty() ? "" : "/") + s.flag;
  return out;
}

// DIR/sweep.json: the run settings a folder was started with. A restart with
// other settings would mix results, so it is refused.
void check_settings(const std::string& dir, const SettingValues& given) {
  const nlohmann::json j = sweep_settings_json(given);
  const std::string path = (fs::path(dir) / "sweep.json").string();
  if (fs::exists(path)) {
    const nlohmann::json before =
        parse_json_text(read_text_file(path), path, "sweep");
    if (before != j)
      throw InputError("cli.sweep_settings", SourceLocation{path, 0, 0, {}},
                       "this folder was started with other settings (" +
                           before.dump() + ", now " + j.dump() +
                           "); give the same " + compared_flags() +
                           ", use a new folder, or --restart");
    return;
  }
  write_json_file(path, j);
}

// Prints the table to stdout and writes DIR/summary.csv and DIR/summary.svg.
void write_summary(const std::string& dir,
                   const std::vector<SweepRecord>& records, bool with_timings,
                   bool quiet) {
  const std::vector<SweepSummaryRow> rows = summarize(records);
  std::cout << summary_provenance(records) << summary_table(rows, with_timings);
  const std::string csv = (fs::path(dir) / "summary.csv").string();
  write_text_file(csv, summary_csv(rows));
  std::string written = csv;
  const std::string svg = summary_svg(rows);
  const std::string svg_path = (fs::path(dir) / "summary.svg").string();
  if (svg.empty()) {
    std::error_code ec;
    fs::remove(svg_path, ec);  // no (N, M) groups: no picture
  } else {
    write_text_file(svg_path, svg);
    written += " " + svg_path;
  }
  if (!quiet) std::cout << "summary: " << written << "\n";
}

// The cells of the command line, their user files checked first.
std::vector<SweepCell> command_cells(const SweepCommandOptions& o) {
  std::optional<int> seeds;
  if (!o.seeds.empty())
    seeds =
        parse_sweep_count(o.seeds, "--seeds", "cli.sweep_seeds", 1, 1000000);
  if (o.grid.empty() != o.robots.empty())
    throw InputError(
        o.grid.empty() ? "cli.sweep_grid" : "cli.sweep_robots",
        SourceLocation{o.grid.empty() ? "--grid" : "--robots", 0, 0, {}},
        "--grid and --robots go together (e.g. --grid "
        "N=5,6,7,8 --robots M=1,2,3,4,5)");
  if (o.grid.empty() && o.scenarios.empty())
    throw InputError("cli.sweep_cells", SourceLocation{"SCENARIO", 0, 0, {}},
                     "nothing to run: expected --grid N=... --robots M=... "
                     "and/or scenario files");
  std::vector<int> sizes, robots;
  if (!o.grid.empty()) {
    sizes = parse_grid_sizes(o.grid);
    robots = parse_robot_counts(o.robots);
  }
  // Counted before any cell is made (99 x 1000 x 10^6 cells ended in
  // std::bad_alloc).
  check_sweep_size(sizes.size(), robots.size(), o.scenarios.size(), seeds);
  std::vector<SweepCell> cells;
  if (!o.grid.empty())
    cells = scalability_cells(sizes, robots, seeds.value_or(1));
  std::vector<Diagnostic> problems;
  for (const std::string& file : o.scenarios) try {
      load_scenario(file);
    } catch (const InputError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(),
                      e.diagnostics().end());
    }
  if (!problems.empty()) throw InputError(std::move(problems));
  return join_cells(std::move(cells), file_cells(o.scenarios, seeds));
}

// A record's settings say where each came from for the sweep's user: what
// the sweep passed to the run on its own (its defaults: repair) is a
// default, not an option. The records keep only the settings that can
// change a result: the others (threads, isolation, the input limits, whose
// share of the machine's memory differs between machines and job counts)
// stay in each run's result file, so that the records of a sweep are the
// same on a laptop and on a cluster.
void mark_sweep_defaults(SweepRecord& record, const SettingValues& given,
                         const SweepCell& cell) {
  if (!record.settings.is_object()) return;
  for (auto it = record.settings.begin(); it != record.settings.end();) {
    const SettingRecord* s = find_setting(it.key());
    if (s && !s->changes_results)
      it = record.settings.erase(it);
    else
      ++it;
  }
  for (auto& [name, value] : record.settings.items()) {
    const SettingRecord* s = find_setting(name);
    if (!s || !value.is_object() || value.value("source", "") != "option")
      continue;
    const bool from_user =
        given.count(s->id) > 0 || (s->id == Setting::kSeed && cell.seed);
    if (!from_user) value["source"] = to_string(SettingSource::kDefault);
  }
}

struct Worker {
  SweepCell cell;
  pid_t pid = -1;
  Clock::time_point start;
  bool retried = false;  ///< resumed in isolation after a crash
};

// Whether a cell's result file is the journal of a run that did not end
// (catlas run writes a "resume" object until the run ends).
bool resumable(const std::string& result) {
  std::error_code ec;
  if (!std::filesystem::exists(result, ec)) return false;
  try {
    const nlohmann::json j =
        parse_json_text(read_text_file(result), result, "result");
    return j.is_object() && j.contains("resume");
  } catch (const InputError&) {
    return false;
  }
}

// Stops and reaps the workers still running when the sweep loop is left by
// an exception (e.g. a results line that cannot be written).
struct WorkerReaper {
  std::vector<Worker>& running;
  ~WorkerReaper() {
    for (const Worker& w : running) ::kill(w.pid, SIGTERM);
    for (const Worker& w : running) ::waitpid(w.pid, nullptr, 0);
  }
};

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int run_sweep(const SweepCommandOptions& o, const SettingOptions& options) {
  if (o.output.empty())
    throw InputError("cli.sweep_output", SourceLocation{"-o", 0, 0, {}},
                     "expected -o DIR, the sweep's folder");
  const std::vector<SweepCell> all = command_cells(o);
  const Shard shard = parse_shard(o.shard);
  const int cores = core_count();
  const int jobs =
      o.jobs.empty()
          ? cores
          : parse_sweep_count(o.jobs, "-j", "cli.sweep_jobs", 1, 1024);
  // The settings given go on to every run (run_arguments), with the
  // sweep's own defaults of the table (--repair off, --isolate off).
  // Isolation changes no result, only what a crash in the solver costs: by
  // default the workers solve in their own process (isolation costs each
  // run about 30 ms of CPU, a third of a small grid cell's) and a worker
  // that dies by a signal is resumed once, in isolation.
  const SettingValues given = options.given();
  SweepRunSettings settings;
  settings.given = given;
  const auto isolate = settings.given.find(Setting::kIsolate);
  const std::string isolation =
      isolate == settings.given.end()
          ? "default"
          : (isolate->second.value == true ? "on" : "off");
  settings.threads = settings.given.count(Setting::kThreads)
                         ? settings.given.at(Setting::kThreads).value.get<int>()
                         : std::max(1, cores / jobs);
  settings.given.erase(Setting::kThreads);
  // The limits go on to the workers; the memory limit is shared by them.
  std::vector<std::string> limit_args = options.limit_arguments();
  if (!options.is_given(Setting::kMaxMemory)) {
    char mib[32];
    std::snprintf(mib, sizeof mib, "%.0f",
                  std::max(1.0, memory_limit() / jobs / (1 << 20)));
    settings.extra_args = {"--max-memory", mib};
    limit_args.insert(limit_args.end(), {"--max-memory", mib});
  }
  const std::vector<SweepCell> cells = shard_cells(all, shard);

  const std::string dir = o.output;
  // A scenario file in the folder under a name the sweep writes (sweep.json,
  // summary.csv, ...; a cell's .json, .result.json or .log in cells/) would
  // be replaced or removed.
  guard_folder_output(
      "-o", dir,
      [](const std::string& name) {
        return name == "results.jsonl" || name == "sweep.json" ||
               name == "summary.csv" || name == "summary.svg" ||
               name == ".lock";
      },
      o.scenarios);
  guard_folder_output(
      "-o", (fs::path(dir) / "cells").string(),
      [&](const std::string& name) {
        for (const SweepCell& c : all)
          if ((c.generated() && name == c.id + ".json") ||
              name == c.id + ".result.json" || name == c.id + ".log")
            return true;
        return false;
      },
      o.scenarios);
  make_folder((fs::path(dir) / "cells").string());
  const FolderLock lock(dir);
  const std::string results = (fs::path(dir) / "results.jsonl").string();
  if (o.restart) {
    std::error_code ec;
    fs::remove(results, ec);
    fs::remove(fs::path(dir) / "sweep.json", ec);
  }
  check_settings(dir, settings.given);
  // A shard without cells (more shards than cells) still leaves an (empty)
  // results file, so that `sweep merge` of every shard's folder works.
  if (!fs::exists(results)) write_text_file(results, "");
  const std::vector<SweepRecord> earlier = read_results(results);
  check_records_match(all, earlier, results);
  const std::vector<SweepCell> to_run = remaining_cells(cells, earlier);
  const int done_before = static_cast<int>(cells.size() - to_run.size());
  if (!o.quiet)
    std::cerr << "sweep: " << count_text(cells.size(), "cell")
              << (shard.count > 1 ? " in shard " + std::to_string(shard.index) +
                                        "/" + std::to_string(shard.count)
                                  : std::string())
              << ", " << done_before << " done earlier, " << to_run.size()
              << " to run; " << count_text(jobs, "worker") << " x "
              << count_text(settings.threads, "solver thread") << "; folder "
              << dir << std::endl;

  const std::string program = self_executable();
  const StopSignals signals;
  std::vector<Worker> running;
  const WorkerReaper reaper{running};
  size_t next = 0;
  int done = done_before, failed = 0, finished_now = 0, unfinished = 0;
  double seconds_now = 0;
  std::optional<Clock::time_point> terminated;
  bool killed = false;

  auto report = [&](const SweepRecord& r) {
    append_result(results, r);
    r.ok ? ++done : ++failed;
    ++finished_now;
    seconds_now += r.seconds;
    if (o.quiet) return;
    std::string line = "[" + std::to_string(done + failed) + "/" +
                       std::to_string(cells.size()) + "] done " +
                       std::to_string(done) + " running " +
                       std::to_string(running.size()) + " failed " +
                       std::to_string(failed) + "  " + r.id + " ";
    line += r.ok ? fixed(r.seconds, 1) + "s" : "FAILED (" + r.error + ")";
    const size_t left = to_run.size() - finished_now;
    if (left > 0 && !g_stop)
      line +=
          "  eta " + duration_text(seconds_now / finished_now *
                                   std::ceil(static_cast<double>(left) / jobs));
    std::cerr << line << std::endl;
  };
  // A cell runs from its start, or goes on from the journal an earlier
  // attempt left (catlas run --resume); `retry`: after a crash, in
  // isolation.
  auto start = [&](const SweepCell& cell, bool retry) {
    const std::string result = cell_result_path(dir, cell);
    std::vector<std::string> args;
    if (resumable(result)) {
      args = {"run", "--resume", result, "--quiet"};
      args.insert(args.end(), limit_args.begin(), limit_args.end());
      args.insert(args.end(),
                  {"--isolate", retry || isolation == "on" ? "on" : "off"});
    } else {
      if (cell.generated())
        write_text_file(
            cell_scenario_path(dir, cell),
            scalability_scenario(cell.n, cell.m, *cell.seed).dump(2) + "\n");
      std::error_code ec;
      fs::remove(result, ec);
      args = run_arguments(dir, cell, settings);
      if (retry) {  // in isolation
        const auto flag = std::find(args.begin(), args.end(), "--isolate");
        if (flag != args.end() && flag + 1 != args.end()) *(flag + 1) = "on";
      }
    }
    std::string error;
    const pid_t pid =
        spawn(program, args, cell_log_path(dir, cell), error, retry);
    if (pid < 0)
      report(failed_record(cell, -1, error, 0));
    else
      running.push_back({cell, pid, Clock::now(), retry});
  };
  auto finish = [&](const Worker& w, int status) {
    const double seconds = seconds_since(w.start);
    const bool exited = WIFEXITED(status);
    const int code = exited ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (g_stop && !(exited && code == 0)) {
      ++unfinished;  // stopped by us: redone on the next start
      return;
    }
    const std::string log = cell_log_path(dir, w.cell);
    if (exited && code == 0) {
      try {
        const std::string path = cell_result_path(dir, w.cell);
        SweepRecord record = record_from_result(
            w.cell, parse_json_text(read_text_file(path), path, "result"),
            seconds);
        mark_sweep_defaults(record, given, w.cell);
        report(record);
      } catch (const InputError& e) {
        report(failed_record(w.cell, code, e.what(), seconds));
      }
      return;
    }
    // A crash (inside the solver, most likely): once more, in isolation,
    // from where the journal has the run.
    if (!exited && !w.retried && isolation != "off") {
      std::cerr << "sweep: " << w.cell.id << " killed by signal "
                << WTERMSIG(status) << "; resuming it in isolation (see " << log
                << ")" << std::endl;
      start(w.cell, true);
      return;
    }
    report(failed_record(
        w.cell, code,
        (exited ? "exit " + std::to_string(code)
                : "killed by signal " + std::to_string(WTERMSIG(status))) +
            ", see " + log,
        seconds));
  };

  while (true) {
    if (g_stop && !terminated) {
      for (const Worker& w : running) ::kill(w.pid, SIGTERM);
      terminated = Clock::now();
    }
    if (terminated && !killed &&
        seconds_since(*terminated) > kTermGraceSeconds) {
      for (const Worker& w : running) ::kill(w.pid, SIGKILL);
      killed = true;
    }
    while (!g_stop && running.size() < static_cast<size_t>(jobs) &&
           next < to_run.size())
      start(to_run[next++], false);
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      const timespec pause{0, 50 * 1000 * 1000};
      ::nanosleep(&pause, nullptr);
      continue;
    }
    if (pid < 0)
      throw InternalError(std::string("waitpid: ") + std::strerror(errno));
    auto it = std::find_if(running.begin(), running.end(),
                           [&](const Worker& w) { return w.pid == pid; });
    if (it == running.end()) continue;
    const Worker w = *it;
    running.erase(it);
    finish(w, status);
  }

  const std::vector<SweepRecord> records = read_results(results);
  const size_t left = remaining_cells(cells, records).size();
  if (g_stop)
    std::cerr << "sweep: interrupted (" << count_text(unfinished, "cell")
              << " stopped); " << left
              << " to run or retry; the same command resumes the sweep"
              << std::endl;
  write_summary(dir, records, !o.no_timings, o.quiet);
  if (g_stop) return kExitInterrupted;
  return left == 0 ? kExitOk : kExitNo;
}

// The settings the folders to merge were run with: each sweep folder's
// sweep.json, or a merged folder's merge.json "settings" (null, unknown, in
// a folder merged by an older catlas). Folders run with other settings than
// the first are refused, as `catlas sweep` refuses to mix them in one
// folder; the settings (null when none is known) go to the new merge.json.
nlohmann::json merged_settings(const std::vector<std::string>& dirs) {
  nlohmann::json first;
  std::string first_path;
  for (const std::string& dir : dirs) {
    const fs::path sweep = fs::path(dir) / "sweep.json";
    const fs::path merge = fs::path(dir) / "merge.json";
    nlohmann::json settings;
    std::string path;
    if (fs::exists(sweep)) {
      path = sweep.string();
      settings = parse_json_text(read_text_file(path), path, "sweep");
    } else if (fs::exists(merge)) {
      path = merge.string();
      const nlohmann::json j =
          parse_json_text(read_text_file(path), path, "sweep");
      if (j.is_object() && j.contains("settings")) settings = j["settings"];
    }
    if (settings.is_null()) continue;
    if (first.is_null()) {
      first = settings;
      first_path = path;
    } else if (settings != first) {
      throw InputError("cli.sweep_settings", SourceLocation{path, 0, 0, {}},
                       "this folder was run with other settings (" +
                           settings.dump() + ") than " + first_path + " (" +
                           first.dump() +
                           "); merge only the shards of one sweep, run with "
                           "the same " +
                           compared_flags());
    }
  }
  return first;
}

int run_merge(const MergeCommandOptions& o) {
  if (o.output.empty())
    throw InputError("cli.sweep_output", SourceLocation{"-o", 0, 0, {}},
                     "expected -o OUT, a new folder for the merged results");
  for (const std::string& dir : o.dirs) {
    std::error_code ec;
    if (fs::exists(o.output) && fs::equivalent(dir, o.output, ec))
      throw InputError("cli.overwrite_input",
                       SourceLocation{o.output, 0, 0, {}},
                       "refusing to merge into one of the merged folders; "
                       "give a new folder");
  }
  const fs::path out(o.output);
  if (fs::exists(out / "results.jsonl") && !fs::exists(out / "merge.json"))
    throw InputError("cli.overwrite_input", SourceLocation{o.output, 0, 0, {}},
                     "this folder holds a sweep's results; merge into a new "
                     "folder (or one an earlier merge wrote)");
  const std::vector<SweepRecord> records = merge_results(o.dirs);
  const nlohmann::json settings = merged_settings(o.dirs);
  make_folder(o.output);
  std::string lines;
  for (const SweepRecord& r : records) lines += record_to_json(r).dump() + "\n";
  write_text_file((out / "results.jsonl").string(), lines);
  write_json_file((out / "merge.json").string(),
                  {{"merged_from", o.dirs}, {"settings", settings}});
  write_summary(o.output, records, !o.no_timings, false);
  return kExitOk;
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "sweep",
      "Run the loop on many scenarios (the paper's scalability grid or "
      "scenario files) in parallel worker processes; resumable, shardable");
  auto o = std::make_shared<SweepCommandOptions>();
  app->add_option("SCENARIO", o->scenarios,
                  "Scenario files to run (with or instead of --grid)")
      ->check(CLI::ExistingFile);
  app->add_option("--grid", o->grid,
                  "Grid sides N of the scalability study: N=5,6,7,8 or N=5-8")
      ->type_name("N=LIST");
  app->add_option("--robots", o->robots,
                  "Robots per class M: M=1,2,3,4,5 or M=1-5")
      ->type_name("M=LIST");
  app->add_option("--seeds", o->seeds,
                  "Resource placements per (N, M), seeds 0..S-1 (default 1); "
                  "scenario files run with --seed 0..S-1 (default: their own)")
      ->type_name("S");
  app->add_option("-j,--jobs", o->jobs,
                  "Worker processes (default: the number of cores)")
      ->type_name("JOBS");
  app->add_option("--shard", o->shard,
                  "Run shard I of N: the cells whose index modulo N is I-1 "
                  "(default 1/1)")
      ->type_name("I/N");
  // Required, but not marked so for CLI11, which would then ask for it in
  // `sweep merge` too: run_sweep checks it.
  app->add_option("-o,--output", o->output,
                  "REQUIRED: the sweep's folder: results.jsonl, cells/, "
                  "summary.csv, summary.svg")
      ->check(file_name())
      ->type_name("DIR");
  // The settings (the table, catlas/settings.hpp) and the input limits.
  auto settings = add_setting_options(*app, "sweep");
  app->add_flag("--quiet", o->quiet, "No progress lines; only the table");
  app->add_flag("--no-timings", o->no_timings,
                "Leave the run times out of the table (for comparisons)");
  app->add_flag("--restart", o->restart,
                "Forget the folder's results and run every cell again");

  auto* merge = app->add_subcommand(
      "merge",
      "Join the folders of several shards into a new folder: results.jsonl "
      "(one line per cell), summary.csv, summary.svg");
  auto m = std::make_shared<MergeCommandOptions>();
  merge->add_option("DIR", m->dirs, "Sweep folders to join")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge
      ->add_option("-o,--output", m->output,
                   "The new folder for the merged results")
      ->type_name("DIR")
      ->required()
      ->check(file_name());
  merge->add_flag("--no-timings", m->no_timings,
                  "Leave the run times out of the table");
  // merge reads files too: its own Limits options (sweep merge DIR
  // --max-json-depth N was "Directory does not exist: N"), or the sweep's
  // given before `merge`.
  auto merge_limits = add_setting_options(*merge, "sweep merge");
  return {app, [o, m, merge, settings, merge_limits] {
            if (merge->parsed()) {
              apply_limits(settings->with(*merge_limits));
              return run_merge(*m);
            }
            settings->apply_limits();
            return run_sweep(*o, *settings);
          }};
}

}  // namespace catlas::cli
