// A backend that solves through model files and a command-line solver
// (CBC's `cbc` program): the seam a solver without a C++ interface here
// plugs into (docs/cbc.md, "Backends").
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "catlas/solver.hpp"

extern char** environ;

namespace catlas {
namespace {

namespace fs = std::filesystem;

/// A fresh folder for one solve's files, removed with everything in it.
class Scratch {
 public:
  Scratch() {
    std::string pattern =
        (fs::temp_directory_path() / "catlas-solve-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error(std::string("cannot make a folder for the "
                                           "model files: ") +
                               std::strerror(errno));
    path_ = pattern;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::string file(const std::string& name) const {
    return (fs::path(path_) / name).string();
  }

 private:
  std::string path_;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Runs `argv` with its output into `log`; its exit status, or -1 when it
/// was stopped at `kill_at`.
int run_program(const std::vector<std::string>& argv, const std::string& log,
                std::chrono::steady_clock::time_point kill_at) {
  std::vector<char*> args;
  std::vector<std::string> words = argv;
  for (std::string& w : words) args.push_back(w.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = -1;
  const int rc =
      posix_spawnp(&pid, args[0], &files, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0)
    throw std::runtime_error("cannot start " + argv[0] + ": " +
                             std::strerror(rc));
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR)
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (std::chrono::steady_clock::now() >= kill_at) {
      ::kill(pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFSIGNALED(status))
    throw std::runtime_error(argv[0] + " died of signal " +
                             std::to_string(WTERMSIG(status)));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What the program's solution file says: the first line names the outcome
/// ("Optimal - objective value ...", "Infeasible - ...", "Stopped on time
/// - ...", "Stopped on time (no integer solution - continuous used) - ...",
/// "Unbounded - ..."), each further line a column: index, name, value,
/// reduced cost (prefixed "**" when it breaks a bound).
struct SolutionFile {
  std::string outcome;
  std::vector<double> values;
};

SolutionFile read_solution(const std::string& path, int num_columns) {
  std::ifstream in(path);
  SolutionFile out;
  if (!in || !std::getline(in, out.outcome)) return out;
  out.values.assign(static_cast<size_t>(num_columns), 0.0);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (first == "**" && !(words >> first)) continue;
    char* end = nullptr;
    const long j = std::strtol(first.c_str(), &end, 10);
    std::string name;
    double value = 0;
    if (*end != '\0' || !(words >> name >> value)) continue;
    if (j >= 0 && j < num_columns) out.values[static_cast<size_t>(j)] = value;
  }
  return out;
}

bool starts_with(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

class CbcProgramSolver : public SolverBackend {
 public:
  explicit CbcProgramSolver(std::string program)
      : program_(std::move(program)) {}
  std::string name() const override { return "cbc-program"; }

 protected:
  SolveResult do_solve(const MilpModel& model, const SolverOptions& options,
                       Clock::time_point end) override {
    SolveResult result;
    const int n = model.num_variables();
    const bool maximise = model.sense() == Sense::kMaximize;
    // A row without terms holds when 0 lies within its bounds (the program
    // would drop it).
    for (const Row& r : model.rows())
      if (r.index.empty() && (r.lo > 1e-9 || r.hi < -1e-9)) {
        result.status = SolveStatus::kInfeasible;
        return result;
      }
    if (n == 0) {  // nothing to choose
      result.status = SolveStatus::kOptimal;
      result.objective = result.best_bound = model.objective_offset();
      return result;
    }
    const Scratch scratch;
    const std::string mps = scratch.file("model.mps");
    const std::string solution = scratch.file("solution.txt");
    write_mps(model, mps);
    const double seconds = std::max(
        0.01, std::chrono::duration<double>(end - Clock::now()).count());
    std::vector<std::string> argv = {program_, mps};
    // The MPS reader ignores OBJSENSE (docs/cbc.md, "Model files").
    if (maximise) argv.push_back("-max");
    argv.insert(argv.end(), {"-log", options.log ? "1" : "0", "-timeMode",
                             "elapsed", "-sec", number(seconds), "-ratioGap",
                             number(options.mip_gap)});
    if (options.threads > 1)
      argv.insert(
          argv.end(),
          {"-threads", std::to_string(options.threads +
                                      (options.deterministic ? 100 : 0))});
    if (options.presolve == Presolve::kOff)
      argv.insert(argv.end(), {"-preprocess", "off"});
    argv.insert(argv.end(), {"-randomSeed", "1234567"});
    if (options.node_limit >= 0)
      argv.insert(argv.end(),
                  {"-maxNodes", std::to_string(std::min<long long>(
                                    options.node_limit, 2147483647LL))});
    argv.insert(argv.end(), {"-solve", "-solution", solution, "-quit"});
    // Past the limit and a grace the program is stopped.
    const auto kill_at =
        end + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(std::max(2.0, 0.05 * seconds)));
    const int code = run_program(argv, scratch.file("log.txt"), kill_at);
    if (code == -1) {
      result.status = SolveStatus::kNoSolutionAtLimit;
      result.time_cut = true;
      result.message = program_ + " ran past its time limit and was stopped";
    } else {
      const SolutionFile file = read_solution(solution, n);
      if (file.outcome.empty()) {
        std::ifstream log(scratch.file("log.txt"));
        std::string text((std::istreambuf_iterator<char>(log)),
                         std::istreambuf_iterator<char>());
        result.message = program_ + " exited " + std::to_string(code) +
                         " without a solution file: " +
                         text.substr(text.size() > 300 ? text.size() - 300 : 0);
        return result;
      }
      const std::string& o = file.outcome;
      if (starts_with(o, "Optimal")) {
        result.status = SolveStatus::kOptimal;
      } else if (starts_with(o, "Infeasible") ||
                 starts_with(o, "Integer infeasible")) {
        result.status = SolveStatus::kInfeasible;
      } else if (starts_with(o, "Unbounded")) {
        result.status = SolveStatus::kUnbounded;
      } else if (o.find("no integer solution") != std::string::npos) {
        result.status = SolveStatus::kNoSolutionAtLimit;
      } else if (starts_with(o, "Stopped")) {
        result.status = SolveStatus::kFeasible;
      } else {
        result.message = program_ + ": " + o;
        return result;
      }
      // "Stopped on nodes": the node limit; any other stop is by time.
      result.time_cut = (result.status == SolveStatus::kFeasible ||
                         result.status == SolveStatus::kNoSolutionAtLimit) &&
                        o.find("on nodes") == std::string::npos;
      if (has_solution(result.status)) result.values = file.values;
    }
    // The program states no bound: an optimum's is its objective, any other
    // is unknown.
    const double unknown = maximise ? kInf : -kInf;
    if (result.status == SolveStatus::kUnbounded) {
      result.objective = result.best_bound = unknown;
      result.gap = kInf;
      return result;
    }
    if (!has_solution(result.status)) {
      result.best_bound = unknown;
      result.gap = kInf;
      return result;
    }
    snap_and_score(model, result);
    result.best_bound =
        result.status == SolveStatus::kOptimal ? result.objective : unknown;
    result.gap = result.status == SolveStatus::kOptimal ? 0 : kInf;
    return result;
  }

 private:
  std::string program_;
};

}  // namespace

std::unique_ptr<MilpSolver> make_cbc_program_solver(std::string program) {
  return std::make_unique<CbcProgramSolver>(std::move(program));
}

}  // namespace catlas
