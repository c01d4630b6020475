// Solves in a child process (docs/cbc.md, "Faults are contained"): the
// child is a fork of the caller, so it has the model without copying it; it
// runs the inner backend and writes the result into a pipe. A child that
// dies (an assertion, abort, segfault), exits without a result or overruns
// its time limit makes a failed solve, never a dead caller.
#include <fcntl.h>
#include <poll.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "catlas/solver.hpp"

namespace catlas {
namespace {

using Clock = std::chrono::steady_clock;

// ---- the result on the wire -------------------------------------------------

void put_bytes(std::string& out, const void* data, size_t n) {
  out.append(static_cast<const char*>(data), n);
}
template <class T>
void put(std::string& out, const T& v) {
  put_bytes(out, &v, sizeof v);
}

std::string encode(const SolveResult& r) {
  std::string out;
  put(out, static_cast<int32_t>(r.status));
  put(out, r.objective);
  put(out, r.best_bound);
  put(out, r.gap);
  put(out, static_cast<int64_t>(r.nodes));
  put(out, r.seconds);
  put(out, static_cast<uint64_t>(r.message.size()));
  put_bytes(out, r.message.data(), r.message.size());
  put(out, static_cast<uint64_t>(r.values.size()));
  put_bytes(out, r.values.data(), r.values.size() * sizeof(double));
  return out;
}

class Cursor {
 public:
  explicit Cursor(const std::string& s) : s_(s) {}
  template <class T>
  bool get(T& v) {
    if (s_.size() - pos_ < sizeof v) return false;
    std::memcpy(&v, s_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return true;
  }
  bool get_bytes(void* data, uint64_t n) {
    if (s_.size() - pos_ < n) return false;
    std::memcpy(data, s_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool at_end() const { return pos_ == s_.size(); }

 private:
  const std::string& s_;
  size_t pos_ = 0;
};

bool decode(const std::string& bytes, int num_variables, SolveResult& r) {
  Cursor c(bytes);
  int32_t status = 0;
  int64_t nodes = 0;
  uint64_t length = 0;
  if (!c.get(status) || !c.get(r.objective) || !c.get(r.best_bound) ||
      !c.get(r.gap) || !c.get(nodes) || !c.get(r.seconds) || !c.get(length))
    return false;
  if (status < 0 || status > static_cast<int32_t>(SolveStatus::kSolverFailed))
    return false;
  r.status = static_cast<SolveStatus>(status);
  r.nodes = nodes;
  if (length > bytes.size()) return false;
  r.message.resize(length);
  if (!c.get_bytes(r.message.data(), length) || !c.get(length)) return false;
  if (length != 0 && length != static_cast<uint64_t>(num_variables))
    return false;
  r.values.resize(length);
  return c.get_bytes(r.values.data(), length * sizeof(double)) && c.at_end();
}

// ---- the child --------------------------------------------------------------

bool write_all(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

[[noreturn]] void run_child(MilpSolver& inner, const MilpModel& model,
                            const SolverOptions& options, int result_fd,
                            int output_fd) {
#ifdef __linux__
  // A caller killed outright (SIGKILL) takes its solve with it.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
  // The caller's handlers of fatal signals (a test framework's, Python's
  // faulthandler) are not the solver's: a crash here ends this process, and
  // the caller reports it. Ctrl-C is the caller's to act on.
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTERM, SIGPIPE})
    ::signal(sig, SIG_DFL);
  ::signal(SIGINT, SIG_IGN);
  // What the solver prints (both streams) goes to the parent, which shows
  // it with the solver's log on and keeps its end as the reason of a crash.
  ::dup2(output_fd, 1);
  ::dup2(output_fd, 2);
  ::close(output_fd);
  SolveResult r;
  try {
    r = inner.solve(model, options);
  } catch (const std::exception& e) {
    r = SolveResult{};
    r.status = SolveStatus::kSolverFailed;
    r.message = std::string("the solver threw: ") + e.what();
  } catch (...) {
    r = SolveResult{};
    r.status = SolveStatus::kSolverFailed;
    r.message = "the solver threw an unknown exception";
  }
  const bool sent = write_all(result_fd, encode(r));
  // No destructors, no atexit handlers, no buffered output of the parent's.
  ::_exit(sent ? 0 : 3);
}

// ---- the parent -------------------------------------------------------------

/// The last `kKeep` bytes of what the child printed.
constexpr size_t kKeep = 4096;

std::string last_line(const std::string& output) {
  std::string text = output;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r'))
    text.pop_back();
  const size_t cut = text.find_last_of('\n');
  if (cut != std::string::npos) text = text.substr(cut + 1);
  return text;
}

std::string signal_name(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) +
         (name ? std::string(" (") + name + ")" : "");
}

SolveResult failed(std::string message) {
  SolveResult r;
  r.status = SolveStatus::kSolverFailed;
  r.message = std::move(message);
  return r;
}

class IsolatedSolver : public MilpSolver {
 public:
  explicit IsolatedSolver(std::unique_ptr<MilpSolver> inner)
      : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }

  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    const Clock::time_point begin = Clock::now();
    SolveResult r = solve_in_child(model, options, begin);
    r.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
    return r;
  }

 private:
  SolveResult solve_in_child(const MilpModel& model,
                             const SolverOptions& options,
                             Clock::time_point begin) {
    int result_pipe[2];
    int output_pipe[2];
    if (::pipe2(result_pipe, O_CLOEXEC) != 0)
      return inner_->solve(model, options);  // no pipe: solve here
    if (::pipe2(output_pipe, O_CLOEXEC) != 0) {
      ::close(result_pipe[0]);
      ::close(result_pipe[1]);
      return inner_->solve(model, options);
    }
    std::fflush(nullptr);  // the child must not write the parent's buffers
    const pid_t pid = ::fork();
    if (pid < 0) {  // no child (out of processes or memory): solve here
      for (int fd :
           {result_pipe[0], result_pipe[1], output_pipe[0], output_pipe[1]})
        ::close(fd);
      return inner_->solve(model, options);
    }
    if (pid == 0) {
      ::close(result_pipe[0]);
      ::close(output_pipe[0]);
      run_child(*inner_, model, options, result_pipe[1], output_pipe[1]);
    }
    ::close(result_pipe[1]);
    ::close(output_pipe[1]);
    // The safety net: the solver stops at its time limit by itself; a child
    // still running well after it is stopped.
    const double limit = std::min(options.time_limit_s, 1e9);
    const Clock::time_point kill_at =
        begin +
        std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(limit + std::max(2.0, 0.05 * limit)));
    std::string result, output;
    bool killed = false, stopped = false;
    pollfd fds[2] = {{result_pipe[0], POLLIN, 0}, {output_pipe[0], POLLIN, 0}};
    int open = 2;
    char buf[65536];
    while (open > 0) {
      int wait_ms = 100;  // the stop request is looked at this often
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            kill_at - Clock::now())
                            .count();
      wait_ms = static_cast<int>(
          std::max<long long>(0, std::min<long long>(wait_ms, left)));
      const int ready = ::poll(fds, 2, wait_ms);
      if (ready < 0 && errno != EINTR) break;
      for (int k = 0; k < 2 && ready > 0; ++k) {
        if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR)))
          continue;
        const ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          ::close(fds[k].fd);
          fds[k].fd = -1;
          --open;
          continue;
        }
        if (k == 0) {
          result.append(buf, static_cast<size_t>(n));
        } else {
          if (options.log) {
            ssize_t off = 0;
            while (off < n) {
              const ssize_t w =
                  ::write(2, buf + off, static_cast<size_t>(n - off));
              if (w <= 0) break;
              off += w;
            }
          }
          output.append(buf, static_cast<size_t>(n));
          if (output.size() > 2 * kKeep) output.erase(0, output.size() - kKeep);
        }
      }
      if (open == 0) break;
      if (!killed && options.stop_requested && options.stop_requested()) {
        ::kill(pid, SIGKILL);
        killed = stopped = true;
      } else if (!killed && Clock::now() >= kill_at) {
        ::kill(pid, SIGKILL);
        killed = true;
      }
    }
    for (const pollfd& p : fds)
      if (p.fd >= 0) ::close(p.fd);
    int wstatus = 0;
    while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
    }
    if (killed) {
      SolveResult r;
      r.status = SolveStatus::kNoSolutionAtLimit;
      r.best_bound = model.sense() == Sense::kMaximize ? kInf : -kInf;
      r.gap = kInf;
      r.message = stopped
                      ? "the solve was stopped on request"
                      : "the solver ran past its time limit and was stopped";
      return r;
    }
    const std::string said = last_line(output);
    const std::string tail = said.empty() ? "" : ": " + said;
    if (WIFSIGNALED(wstatus))
      return failed("the solver crashed (" + signal_name(WTERMSIG(wstatus)) +
                    ")" + tail);
    if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0)
      return failed(
          "the solver's process exited with status " +
          std::to_string(WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1) +
          tail);
    SolveResult r;
    if (!decode(result, model.num_variables(), r))
      return failed("the solver's process sent a broken result" + tail);
    return r;
  }

  std::unique_ptr<MilpSolver> inner_;
};

}  // namespace

std::unique_ptr<MilpSolver> make_isolated_solver(
    std::unique_ptr<MilpSolver> inner) {
  return std::make_unique<IsolatedSolver>(std::move(inner));
}

}  // namespace catlas
