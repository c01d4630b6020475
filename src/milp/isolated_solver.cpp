// Solves in a child process (docs/cbc.md, "Faults are contained"). The
// child, a fork of the caller made at the first solve, stays and serves the
// solver's later solves: each model and its options go to it through a
// socket, the result comes back through it, and what the solver prints
// through a pipe. A child that dies (an assertion, abort, segfault), exits
// without a result or overruns its time limit makes that solve a failed
// one, never a dead caller; the next solve starts a new child.
#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "catlas/solver.hpp"

namespace catlas {
namespace {

using Clock = std::chrono::steady_clock;

// ---- bytes on the wire ------------------------------------------------------

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_string(const std::string& s) {
    put(static_cast<uint64_t>(s.size()));
    bytes_.append(s);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<uint64_t>(v.size()));
    bytes_.append(reinterpret_cast<const char*>(v.data()),
                  v.size() * sizeof(T));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  template <class T>
  bool get(T& v) {
    if (s_.size() - pos_ < sizeof v) return false;
    std::memcpy(&v, s_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return true;
  }
  bool get_string(std::string& out) {
    uint64_t n = 0;
    if (!get(n) || s_.size() - pos_ < n) return false;
    out.assign(s_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  template <class T>
  bool get_vector(std::vector<T>& out) {
    uint64_t n = 0;
    if (!get(n) || (s_.size() - pos_) / sizeof(T) < n) return false;
    out.resize(n);
    // An empty vector's data() may be null, which memcpy must not get.
    if (n > 0) std::memcpy(out.data(), s_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  bool at_end() const { return pos_ == s_.size(); }

 private:
  const std::string& s_;
  size_t pos_ = 0;
};

/// A message: its length, then its bytes.
std::string framed(std::string body) {
  const uint64_t n = body.size();
  std::string out(reinterpret_cast<const char*>(&n), sizeof n);
  out += body;
  return out;
}

// The request: when it was sent (the steady clock is the machine's, shared by
// the two processes), the options, the model.
std::string encode_request(const MilpModel& model, const SolverOptions& o) {
  Writer w;
  w.put(static_cast<int64_t>(Clock::now().time_since_epoch().count()));
  w.put(o.time_limit_s);
  w.put(static_cast<int64_t>(o.node_limit));
  w.put(o.mip_gap);
  w.put(static_cast<int32_t>(o.threads));
  w.put(static_cast<uint8_t>(o.log));
  w.put(static_cast<uint8_t>(o.deterministic));
  w.put(static_cast<int32_t>(o.presolve));
  w.put_vector(o.mip_start);
  w.put(static_cast<int32_t>(model.sense()));
  w.put(model.objective_offset());
  w.put(static_cast<uint64_t>(model.num_variables()));
  for (const Variable& v : model.variables()) {
    w.put_string(v.name);
    w.put(static_cast<int32_t>(v.type));
    w.put(v.lb);
    w.put(v.ub);
    w.put(v.obj);
    w.put(static_cast<int32_t>(v.priority));
  }
  w.put(static_cast<uint64_t>(model.num_rows()));
  for (const Row& r : model.rows()) {
    w.put_string(r.name);
    w.put(r.lo);
    w.put(r.hi);
    w.put_vector(r.index);
    w.put_vector(r.coef);
  }
  return framed(std::move(w.bytes()));
}

bool decode_request(const std::string& bytes, MilpModel& model,
                    SolverOptions& o, Clock::time_point& sent_at) {
  Reader r(bytes);
  int32_t threads = 0, presolve = 0, sense = 0;
  uint8_t log = 0, deterministic = 0;
  double offset = 0;
  uint64_t n = 0;
  int64_t sent = 0, node_limit = 0;
  if (!r.get(sent) || !r.get(o.time_limit_s) || !r.get(node_limit) ||
      !r.get(o.mip_gap) || !r.get(threads) || !r.get(log) ||
      !r.get(deterministic) || !r.get(presolve) || !r.get_vector(o.mip_start) ||
      !r.get(sense) || !r.get(offset) || !r.get(n))
    return false;
  sent_at = Clock::time_point(Clock::duration(sent));
  o.node_limit = node_limit;
  o.threads = threads;
  o.log = log != 0;
  o.deterministic = deterministic != 0;
  o.presolve = static_cast<Presolve>(presolve);
  o.isolate = false;
  model.set_sense(static_cast<Sense>(sense));
  model.set_objective_offset(offset);
  for (uint64_t j = 0; j < n; ++j) {
    Variable v;
    int32_t type = 0, priority = 0;
    if (!r.get_string(v.name) || !r.get(type) || !r.get(v.lb) || !r.get(v.ub) ||
        !r.get(v.obj) || !r.get(priority) || priority < 0 ||
        priority > MilpModel::kMaxPriority)
      return false;
    const int col = model.add_variable(
        std::move(v.name), static_cast<VarType>(type), v.lb, v.ub, v.obj);
    if (priority > 0) model.set_priority(col, priority);
  }
  if (!r.get(n)) return false;
  for (uint64_t i = 0; i < n; ++i) {
    std::string name;
    double lo = 0, hi = 0;
    std::vector<int> index;
    std::vector<double> coef;
    if (!r.get_string(name) || !r.get(lo) || !r.get(hi) ||
        !r.get_vector(index) || !r.get_vector(coef) ||
        index.size() != coef.size())
      return false;
    LinExpr e;
    e.terms.reserve(index.size());
    for (size_t k = 0; k < index.size(); ++k)
      e.terms.emplace_back(index[k], coef[k]);
    model.add_row(std::move(name), e, lo, hi);
  }
  return r.at_end();
}

std::string encode_result(const SolveResult& s) {
  Writer w;
  w.put(static_cast<int32_t>(s.status));
  w.put(s.objective);
  w.put(s.best_bound);
  w.put(s.gap);
  w.put(static_cast<int64_t>(s.nodes));
  w.put(s.seconds);
  w.put(static_cast<uint8_t>(s.time_cut));
  w.put_string(s.message);
  w.put_vector(s.values);
  return framed(std::move(w.bytes()));
}

bool decode_result(const std::string& bytes, int num_variables,
                   SolveResult& s) {
  Reader r(bytes);
  int32_t status = 0;
  int64_t nodes = 0;
  uint8_t time_cut = 0;
  if (!r.get(status) || !r.get(s.objective) || !r.get(s.best_bound) ||
      !r.get(s.gap) || !r.get(nodes) || !r.get(s.seconds) || !r.get(time_cut) ||
      !r.get_string(s.message) || !r.get_vector(s.values) || !r.at_end())
    return false;
  if (status < 0 || status > static_cast<int32_t>(SolveStatus::kSolverFailed))
    return false;
  if (!s.values.empty() &&
      s.values.size() != static_cast<size_t>(num_variables))
    return false;
  s.status = static_cast<SolveStatus>(status);
  s.nodes = nodes;
  s.time_cut = time_cut != 0;
  return true;
}

bool write_all(int fd, const char* data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

/// Reads one framed message; false at the end of the stream or on an error.
bool read_message(int fd, std::string& body) {
  uint64_t n = 0;
  size_t got = 0;
  char* p = reinterpret_cast<char*>(&n);
  while (got < sizeof n) {
    const ssize_t k = ::read(fd, p + got, sizeof n - got);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    got += static_cast<size_t>(k);
  }
  body.resize(n);
  got = 0;
  while (got < n) {
    const ssize_t k = ::read(fd, body.data() + got, n - got);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    got += static_cast<size_t>(k);
  }
  return true;
}

// ---- the child --------------------------------------------------------------

SolveResult solve_catching(MilpSolver& inner, const MilpModel& model,
                           const SolverOptions& options) {
  try {
    return inner.solve(model, options);
  } catch (const std::exception& e) {
    SolveResult r;
    r.status = SolveStatus::kSolverFailed;
    r.message = std::string("the solver threw: ") + e.what();
    return r;
  } catch (...) {
    SolveResult r;
    r.status = SolveStatus::kSolverFailed;
    r.message = "the solver threw an unknown exception";
    return r;
  }
}

/// The child's first steps: it dies with its caller, takes the default
/// action on fatal signals, ignores Ctrl-C, prints into `output_fd` and
/// keeps no other descriptor of the caller's but `channel_fd`.
void enter_child(int channel_fd, int output_fd) {
#ifdef __linux__
  // A caller killed outright (SIGKILL) takes its solver with it.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
  // The caller's handlers of fatal signals (a test framework's, Python's
  // faulthandler) are not the solver's: a crash here ends this process, and
  // the caller reports it. Ctrl-C is the caller's to act on.
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTERM, SIGPIPE})
    ::signal(sig, SIG_DFL);
  ::signal(SIGINT, SIG_IGN);
  // What the solver prints (both streams) goes to the caller, which shows
  // it with the solver's log on and quotes its end as a crash's reason.
  ::dup2(output_fd, 1);
  ::dup2(output_fd, 2);
  ::close(output_fd);
  // Nothing else of the caller's stays open here: a socket of another
  // solver's child kept open by this one would never end for that child.
  if (DIR* dir = ::opendir("/proc/self/fd")) {
    std::vector<int> open;
    while (const dirent* e = ::readdir(dir)) {
      const int fd = std::atoi(e->d_name);
      if (fd > 2 && fd != channel_fd && fd != ::dirfd(dir)) open.push_back(fd);
    }
    ::closedir(dir);
    for (int fd : open) ::close(fd);
  }
}

/// The serving child: one request after the other until the caller closes
/// the socket (or dies).
[[noreturn]] void serve(MilpSolver& inner, int channel_fd) {
  std::string request;
  while (read_message(channel_fd, request)) {
    MilpModel model;
    SolverOptions options;
    Clock::time_point sent;
    SolveResult r;
    if (decode_request(request, model, options, sent)) {
      // The time the model took to come here counts against its limit.
      const double transfer =
          std::chrono::duration<double>(Clock::now() - sent).count();
      options.time_limit_s =
          std::max(1e-3, options.time_limit_s - std::max(0.0, transfer));
      r = solve_catching(inner, model, options);
    } else {
      r.status = SolveStatus::kSolverFailed;
      r.message = "the solver's process received a broken request";
    }
    std::fflush(nullptr);
    const std::string reply = encode_result(r);
    if (!write_all(channel_fd, reply.data(), reply.size())) break;
  }
  // No destructors, no atexit handlers, no buffered output of the caller's.
  ::_exit(0);
}

/// A child made for one piece of work on what it already has (a fork
/// shares the caller's memory until either writes to it): a solve, or LP
/// bounds (sent as a result's values).
[[noreturn]] void work_once(const std::function<SolveResult()>& work,
                            int channel_fd) {
  SolveResult r;
  try {
    r = work();
  } catch (const std::exception& e) {
    r = SolveResult{};
    r.message = std::string("the solver threw: ") + e.what();
  } catch (...) {
    r = SolveResult{};
    r.message = "the solver threw an unknown exception";
  }
  std::fflush(nullptr);
  const std::string reply = encode_result(r);
  write_all(channel_fd, reply.data(), reply.size());
  ::_exit(0);
}

// ---- the caller -------------------------------------------------------------

/// What is kept of the solver's output: its last `kKeep` bytes.
constexpr size_t kKeep = 4096;

std::string last_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r'))
    text.pop_back();
  const size_t cut = text.find_last_of('\n');
  return cut == std::string::npos ? text : text.substr(cut + 1);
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

/// A child process and the caller's ends of its socket and output pipe.
struct Child {
  pid_t pid = -1;
  int channel = -1, output = -1;
};

/// Models with at least this many nonzeros go to a child forked for the
/// solve, which has the model (shared with the caller until written to)
/// without a copy through the socket: sending a model of 2·10⁷ nonzeros and
/// building it again took seconds and doubled its memory.
constexpr size_t kOneShotNonzeros = 1000000;

size_t nonzeros(const MilpModel& model) {
  size_t n = 0;
  for (const Row& r : model.rows()) n += r.index.size();
  return n;
}

class IsolatedSolver : public MilpSolver {
 public:
  // The serving child is made at once: a fork of a small process is
  // cheaper, and so is every later write of the caller's to memory the two
  // then share (copied on write).
  explicit IsolatedSolver(std::unique_ptr<MilpSolver> inner)
      : inner_(std::move(inner)) {
    start_child(server_, {});
  }
  // The child is idle between solves: it is killed, not asked to stop (a
  // child that another fork kept from seeing its socket close would be
  // waited for forever).
  ~IsolatedSolver() override {
    stop_child(server_, true);
    reap(true);
  }
  IsolatedSolver(const IsolatedSolver&) = delete;
  IsolatedSolver& operator=(const IsolatedSolver&) = delete;

  std::string name() const override { return inner_->name(); }

  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    std::lock_guard<std::mutex> lock(mutex_);
    reap(false);
    const Clock::time_point begin = Clock::now();
    SolveResult r;
    if (nonzeros(model) >= kOneShotNonzeros) {
      auto work = [&] { return solve_catching(*inner_, model, options); };
      std::optional<SolveResult> got = in_one_shot_child(
          work, model.num_variables(), model.sense(), options, begin);
      r = got ? std::move(*got) : work();
    } else if (server_.pid > 0 || start_child(server_, {})) {
      r = talk(server_, encode_request(model, options), model.num_variables(),
               model.sense(), options, begin);
    } else {
      r = solve_catching(*inner_, model, options);
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
    return r;
  }

  // In a child of its own, as a large model's solve: a crash there gives no
  // bounds (nullopt), not the caller's end.
  std::optional<std::vector<double>> relaxation_bounds(
      const MilpModel& model, const std::vector<BoundChanges>& changes,
      const SolverOptions& options) override {
    std::lock_guard<std::mutex> lock(mutex_);
    reap(false);
    const Clock::time_point begin = Clock::now();
    auto work = [&] {
      SolveResult r;
      if (auto b = inner_->relaxation_bounds(model, changes, options)) {
        r.status = SolveStatus::kOptimal;
        r.values = std::move(*b);
      }
      return r;
    };
    const std::optional<SolveResult> got = in_one_shot_child(
        work, static_cast<int>(changes.size()), model.sense(), options, begin);
    if (!got) return inner_->relaxation_bounds(model, changes, options);
    const SolveResult& r = *got;
    if (r.status != SolveStatus::kOptimal || r.values.size() != changes.size())
      return std::nullopt;
    return r.values;
  }

 private:
  /// `work` in a child made for it (its result has `num_values` values, or
  /// none); nullopt when no child can be made (the caller then does the
  /// work here).
  std::optional<SolveResult> in_one_shot_child(
      const std::function<SolveResult()>& work, int num_values, Sense sense,
      const SolverOptions& options, Clock::time_point begin) {
    Child once;
    if (!start_child(once, work)) return std::nullopt;
    SolveResult r = talk(once, {}, num_values, sense, options, begin);
    // A large child takes a while to hand its memory back: it is reaped
    // later, not waited for here. (A child talk() ended already has pid -1,
    // and kill(-1) would signal every process there is.)
    if (once.pid > 0) {
      ::kill(once.pid, SIGKILL);
      close_all({once.channel, once.output});
      exited_.push_back(once.pid);
    }
    return r;
  }

  /// Forks a child: with `once`, one that does it, sends its result and
  /// exits, else the serving child. false (the work then runs here) when the
  /// socket, the pipe or the child cannot be made.
  bool start_child(Child& c, const std::function<SolveResult()>& once) {
    int channel[2], output[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, channel) != 0)
      return false;
    if (::pipe2(output, O_CLOEXEC) != 0) {
      close_all({channel[0], channel[1]});
      return false;
    }
    std::fflush(nullptr);  // the child must not write the caller's buffers
    const pid_t pid = ::fork();
    if (pid < 0) {
      close_all({channel[0], channel[1], output[0], output[1]});
      return false;
    }
    if (pid == 0) {
      close_all({channel[0], output[0]});
      enter_child(channel[1], output[1]);
      if (once) work_once(once, channel[1]);
      serve(*inner_, channel[1]);
    }
    close_all({channel[1], output[1]});
    // The caller never blocks on the child: it polls both with a deadline.
    ::fcntl(channel[0], F_SETFL, ::fcntl(channel[0], F_GETFL) | O_NONBLOCK);
    ::fcntl(output[0], F_SETFL, ::fcntl(output[0], F_GETFL) | O_NONBLOCK);
    c.pid = pid;
    c.channel = channel[0];
    c.output = output[0];
    return true;
  }

  static void close_all(std::initializer_list<int> fds) {
    for (int fd : fds)
      if (fd >= 0) ::close(fd);
  }

  /// Ends the child (killed when `kill`, else told to stop by closing its
  /// socket) and returns how it ended (waitpid's status).
  static int stop_child(Child& c, bool kill) {
    if (c.pid <= 0) return 0;
    if (kill) ::kill(c.pid, SIGKILL);
    close_all({c.channel, c.output});
    c.channel = c.output = -1;
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    c.pid = -1;
    return status;
  }

  /// Reaps the one-shot children killed after their solve (waiting for
  /// them when `wait`).
  void reap(bool wait) {
    std::vector<pid_t> left;
    for (pid_t pid : exited_) {
      int status = 0;
      pid_t r;
      while ((r = ::waitpid(pid, &status, wait ? 0 : WNOHANG)) < 0 &&
             errno == EINTR) {
      }
      if (r == 0) left.push_back(pid);
    }
    exited_ = std::move(left);
  }

  void keep_output(const char* data, size_t n, bool show) {
    if (show) write_all(2, data, n);
    output_.append(data, n);
    if (output_.size() > 2 * kKeep) output_.erase(0, output_.size() - kKeep);
  }

  /// Sends `request` (nothing for a one-shot child), reads the result and
  /// what the child prints; a child that dies, overruns or is stopped on
  /// request is ended and its solve reported as failed or stopped.
  /// `num_values`: how many values a result with values has (the model's
  /// columns); `sense`: the model's, for the bound of a stopped solve.
  SolveResult talk(Child& c, const std::string& request, int num_values,
                   Sense sense, const SolverOptions& options,
                   Clock::time_point begin) {
    output_.clear();
    // The safety net: the solver stops at its time limit by itself; a child
    // still running well after it is stopped.
    const double limit = std::min(options.time_limit_s, 1e9);
    const Clock::time_point kill_at =
        begin +
        std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(limit + std::max(2.0, 0.05 * limit)));
    std::string reply;
    uint64_t expected = 0;
    bool have_length = false, stopped = false, timed_out = false;
    size_t sent = 0;
    char buf[65536];
    for (;;) {
      if (have_length && reply.size() == sizeof expected + expected) break;
      const bool sending = sent < request.size();
      pollfd fds[2] = {
          {c.channel, static_cast<short>(POLLIN | (sending ? POLLOUT : 0)), 0},
          {c.output, POLLIN, 0}};
      const long long left =
          std::chrono::duration_cast<std::chrono::milliseconds>(kill_at -
                                                                Clock::now())
              .count();
      // The stop request is looked at every 0.1 s.
      const int wait_ms = static_cast<int>(std::clamp<long long>(left, 0, 100));
      const int ready = ::poll(fds, 2, wait_ms);
      if (ready < 0 && errno != EINTR) break;
      bool ended = false;
      if (ready > 0 && sending && (fds[0].revents & POLLOUT)) {
        // MSG_NOSIGNAL: a child gone is an error here, not a SIGPIPE.
        const ssize_t n = ::send(c.channel, request.data() + sent,
                                 request.size() - sent, MSG_NOSIGNAL);
        if (n > 0)
          sent += static_cast<size_t>(n);
        else if (n < 0 && errno != EINTR && errno != EAGAIN)
          ended = true;
      }
      if (ready > 0 && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) {
        const ssize_t n = ::read(c.output, buf, sizeof buf);
        if (n > 0) keep_output(buf, static_cast<size_t>(n), options.log);
      }
      if (ready > 0 && (fds[0].revents & (POLLIN | POLLHUP | POLLERR))) {
        const ssize_t n = ::read(c.channel, buf, sizeof buf);
        if (n > 0) {
          reply.append(buf, static_cast<size_t>(n));
          if (!have_length && reply.size() >= sizeof expected) {
            std::memcpy(&expected, reply.data(), sizeof expected);
            have_length = true;
          }
        } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
          ended = true;  // the child is gone
        }
      }
      if (ended) break;
      if (options.stop_requested && options.stop_requested()) {
        stopped = true;
        break;
      }
      if (Clock::now() >= kill_at) {
        timed_out = true;
        break;
      }
    }
    const bool complete =
        have_length && reply.size() == sizeof expected + expected;
    if (complete && !stopped && !timed_out) {
      SolveResult r;
      if (decode_result(reply.substr(sizeof expected), num_values, r)) return r;
      stop_child(c, true);
      return failed("the solver's process sent a broken result");
    }
    if (stopped || timed_out) {
      stop_child(c, true);
      SolveResult r;
      r.status = SolveStatus::kNoSolutionAtLimit;
      r.best_bound = sense == Sense::kMaximize ? kInf : -kInf;
      r.gap = kInf;
      r.time_cut = true;
      r.message = stopped
                      ? "the solve was stopped on request"
                      : "the solver ran past its time limit and was stopped";
      return r;
    }
    // The child died (or its socket broke): drain what it printed (its end
    // of the pipe is closed, so this ends), reap it.
    for (;;) {
      pollfd out = {c.output, POLLIN, 0};
      if (::poll(&out, 1, 2000) <= 0) break;
      const ssize_t n = ::read(c.output, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      keep_output(buf, static_cast<size_t>(n), options.log);
    }
    const std::string said = last_line(output_);
    const std::string tail = said.empty() ? "" : ": " + said;
    const int status = stop_child(c, true);
    if (WIFSIGNALED(status) && WTERMSIG(status) != SIGKILL)
      return failed("the solver crashed (" + signal_name(WTERMSIG(status)) +
                    ")" + tail);
    if (WIFEXITED(status))
      return failed("the solver's process exited with status " +
                    std::to_string(WEXITSTATUS(status)) + tail);
    return failed("the solver's process ended without a result" + tail);
  }

  std::unique_ptr<MilpSolver> inner_;
  std::mutex mutex_;
  Child server_;
  std::vector<pid_t> exited_;  ///< one-shot children not yet reaped
  std::string output_;
};

}  // namespace

std::unique_ptr<MilpSolver> make_isolated_solver(
    std::unique_ptr<MilpSolver> inner) {
  return std::make_unique<IsolatedSolver>(std::move(inner));
}

}  // namespace catlas
