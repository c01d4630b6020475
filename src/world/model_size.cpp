// Size estimates made before anything is built (docs/limits.md): the
// planner's model for one round and the monitor's replay.
#include <algorithm>
#include <cstdio>
#include <string>
#include <type_traits>
#include <variant>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"
#include "catlas/scenario.hpp"

namespace catlas {
namespace {

// Bytes per column, row and nonzero of a model through build, start and
// solve: the model (about three copies: the encoding, the fixed-flow model
// of the start, the copy without fixed columns handed to CBC, each column
// and row with its name) and CBC's copies (Clp's row and column matrices,
// the solvers CbcModel keeps). Fitted from above to the peak memory of the
// benchmark's oracle rounds (20 k to 1.2 M columns; the estimate is 1.8-2.0
// times the measured peak there, as it counts every column the
// reachability pruning may remove).
constexpr double kBytesPerColumn = 420;
constexpr double kBytesPerRow = 420;
constexpr double kBytesPerNonzero = 60;
// The encoder's index arrays, per (state, resource, time) and per (edge,
// class, time).
constexpr double kBytesPerStock = 70;
constexpr double kBytesPerFlowIndex = 6;
// The process itself (CBC's tables, the scenario).
constexpr double kBaseBytes = 32.0 * (1 << 20);

// "300 MiB", "12.5 GiB".
std::string mib(double bytes) {
  char buf[48];
  const double m = bytes / (1 << 20);
  if (m < 10240)
    std::snprintf(buf, sizeof buf, "%.0f MiB", m);
  else
    std::snprintf(buf, sizeof buf, "%.4g GiB", m / 1024);
  return buf;
}

// What the formula adds: per node, the evaluation times (an interval of
// [0, K]) times its columns, rows and nonzeros per evaluation.
struct FormulaSize {
  const Scenario& sc;
  double columns = 0, rows = 0, nonzeros = 0;
  double region_degree = 0;  // mean out-degree times classes, per state

  void walk(const Formula& f, long long lo, long long hi) {
    const long long K = sc.horizon;
    lo = std::min(lo, K);
    hi = std::min(hi, K);
    const double times = static_cast<double>(hi - lo + 1);
    std::visit(
        [&](const auto& n) {
          using N = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<N, Task>) {
            const double region =
                static_cast<double>(sc.env.states_with_label(n.label).size());
            const double steps = n.duration + 1.0;
            const double caps = static_cast<double>(n.capabilities.size());
            const double res = static_cast<double>(n.resources.size());
            columns += times * (1 + steps * caps + res);
            rows += times * (1 + region * (steps * caps + res));
            nonzeros += times * (2 + steps * caps + res +
                                 region * steps * caps * (1 + region_degree) +
                                 region * res * 3);
          } else if constexpr (std::is_same_v<N, And> ||
                               std::is_same_v<N, Or>) {
            const double w = static_cast<double>(n.operands.size());
            columns += times * (1 + 2 * w);
            rows += times * (2 + w);
            nonzeros += times * (1 + 5 * w);
            for (const Formula& o : n.operands) walk(o, lo, hi);
          } else if constexpr (std::is_same_v<N, Eventually> ||
                               std::is_same_v<N, Always>) {
            const double w = n.interval.b - n.interval.a + 1.0;
            columns += times * (1 + 2 * w);
            rows += times * (2 + w);
            nonzeros += times * (1 + 5 * w);
            walk(n.operand, lo + n.interval.a, hi + n.interval.b);
          } else if constexpr (std::is_same_v<N, Until>) {
            const double w = n.interval.b + 1.0;
            columns += times * (1 + 3 * w);
            rows += times * (2 + 3 * w);
            nonzeros += times * (1 + 5 * w + w * w / 2);
            walk(n.left, lo, hi + n.interval.b);
            walk(n.right, lo + n.interval.a, hi + n.interval.b);
          } else if constexpr (!std::is_same_v<N, TrueFormula>) {
            static_assert(kUnhandledNode<N>,
                          "a formula node kind this visitor does not handle");
          }
        },
        f->value);
  }
};

}  // namespace

ModelSizeEstimate estimate_model_size(const Scenario& sc) {
  const double K = sc.horizon + 1.0;
  const double Q = sc.env.num_states();
  const double E = sc.env.num_edges();
  const double H = sc.num_resources();
  const double G = sc.num_classes();
  double moving = 0;  // edges between different states
  for (const Edge& e : sc.env.edges()) moving += e.from != e.to;
  std::vector<char> has_robots(sc.classes.size(), 0);
  for (const Robot& r : sc.robots) has_robots[r.cls] = 1;
  double classes = 0;  // classes with robots
  bool uniform = false, per_resource = false;
  for (size_t g = 0; g < sc.classes.size(); ++g) {
    if (!has_robots[g]) continue;
    ++classes;
    (sc.classes[g].capacity.uniform ? uniform : per_resource) = true;
  }
  // With exchange states in force the flows are per class (and so are the
  // pass rows, one per closed state, resource, class and step).
  const double groups = sc.exchange_restricted()
                            ? classes
                            : (uniform ? 1 : 0) + (per_resource ? 1 : 0);
  double closed = 0;
  for (int q = 0; q < sc.env.num_states(); ++q) closed += !sc.exchanges_at(q);
  const double degree = Q > 0 ? E / Q : 0;
  // Carrier slots (exchange states): N_g per class of two robots or more on
  // each moving edge next to a closed state, a binary and a load per
  // resource each; per closed state, step and slot two rows and one per
  // resource.
  double slots = 0, touching = 0;
  if (sc.exchange_restricted()) {
    std::vector<double> count(sc.classes.size(), 0);
    for (const Robot& r : sc.robots) ++count[r.cls];
    for (double n : count) slots += n >= 2 ? n : 0;
    for (const Edge& e : sc.env.edges())
      touching += e.from != e.to &&
                  (!sc.exchanges_at(e.from) || !sc.exchanges_at(e.to));
  }

  ModelSizeEstimate m;
  const double x = E * classes * K;             // robot flows
  const double s = Q * H * K;                   // stocks
  const double r = moving * H * K * groups;     // resource flows
  const double capacity = moving * K * groups;  // capacity rows (per group)
  m.columns = x + s + r + Q;                    // + exploration y[q]
  m.rows = Q * classes * K + 2 * s + capacity * (per_resource ? H : 1) + Q +
           closed * H * classes * K;
  m.nonzeros = 2 * x + 3 * s + 4 * r + capacity * classes * (1 + H) +
               Q * degree * classes * K;  // exploration rows
  m.columns += touching * K * slots * (1 + H);
  m.rows += touching * K * (classes * (1 + H) + slots * H) +
            closed * K * slots * (2 + H);
  m.nonzeros += touching * K * slots * (1 + H) * 6;
  if (sc.formula) {
    FormulaSize f{sc, 0, 0, 0, degree * classes};
    f.walk(sc.formula, 0, 0);
    m.columns += f.columns;
    m.rows += f.rows;
    m.nonzeros += f.nonzeros;
  }
  m.bytes = kBaseBytes + kBytesPerColumn * m.columns + kBytesPerRow * m.rows +
            kBytesPerNonzero * m.nonzeros + kBytesPerStock * s +
            kBytesPerFlowIndex * E * G * K;
  return m;
}

void check_model_size(const Scenario& scenario) {
  const ModelSizeEstimate m = estimate_model_size(scenario);
  const double limit = memory_limit();
  if (m.bytes <= limit) return;
  char size[160];
  std::snprintf(size, sizeof size, "%.3g columns, %.3g rows and %.3g nonzeros",
                m.columns, m.rows, m.nonzeros);
  throw InputError("limit.memory", SourceLocation{scenario.file, 0, 0, {}},
                   std::string("the model of a round is estimated at ") + size +
                       " needing about " + mib(m.bytes) +
                       ", above the memory limit of " + mib(limit) +
                       " (raise it with --max-memory MiB)");
}

double estimate_monitor_bytes(const Scenario& sc) {
  const double K = sc.horizon + 1.0;
  const double Q = sc.env.num_states();
  const double H = sc.num_resources();
  double capabilities = 0, nodes = 0;
  std::vector<std::string> seen;
  for (const Task* t : tasks(sc.formula))
    for (const auto& [c, n] : t->capabilities)
      if (std::find(seen.begin(), seen.end(), c) == seen.end()) {
        seen.push_back(c);
        ++capabilities;
      }
  // Formula nodes, for the evaluator's memo (one value per node and time).
  std::vector<const FormulaNode*> stack;
  if (sc.formula) stack.push_back(sc.formula.get());
  while (!stack.empty()) {
    const FormulaNode* n = stack.back();
    stack.pop_back();
    ++nodes;
    std::visit(
        [&](const auto& v) {
          using N = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<N, And> || std::is_same_v<N, Or>) {
            for (const Formula& o : v.operands) stack.push_back(o.get());
          } else if constexpr (std::is_same_v<N, Eventually> ||
                               std::is_same_v<N, Always>) {
            stack.push_back(v.operand.get());
          } else if constexpr (std::is_same_v<N, Until>) {
            stack.push_back(v.left.get());
            stack.push_back(v.right.get());
          } else if constexpr (!std::is_same_v<N, TrueFormula> &&
                               !std::is_same_v<N, Task>) {
            static_assert(kUnhandledNode<N>,
                          "a formula node kind this visitor does not handle");
          }
        },
        n->value);
  }
  // Robot counts per capability (by step only for the tasks' regions: fewer
  // than Q states), two stock matrices per step (the report's record, and the
  // viewer's stocks after each step or a copy of the record), the memo; per
  // robot a position per step. (The arrivals are kept by state, only where
  // something arrives.)
  return kBaseBytes + K * (Q * (4 * capabilities + 16 * H) + 16 * nodes +
                           8.0 * sc.robots.size());
}

double estimate_graph_round_bytes(const Scenario& sc) {
  // Per robot and step, in the plan's copies (the start, its completion,
  // the top-ups, the named plan with a string per step, the replay's
  // trajectory): fitted from above to a horizon of 5·10⁶ steps (190 bytes
  // measured).
  constexpr double kBytesPerRobotStep = 256;
  // The exploration improvers on a start that is the round's result: their
  // distances on demand (at most min(64 MiB, a sixteenth of the memory
  // limit) kept: Distances::kCacheBytes, ExploreContext) and, by state, the
  // sight table per class and the searches' arrays.
  const double kExploreCacheBytes =
      std::min(64.0 * (1 << 20), memory_limit() / 16);
  constexpr double kExploreBytesPerStateClass = 64;
  constexpr double kExploreBytesPerState = 96;
  const double Q = sc.env.num_states();
  const double explore =
      kExploreCacheBytes + Q * (kExploreBytesPerState +
                                kExploreBytesPerStateClass * sc.num_classes());
  return estimate_monitor_bytes(sc) + explore +
         kBytesPerRobotStep * (sc.horizon + 1.0) *
             static_cast<double>(sc.robots.size());
}

void check_monitor_size(const Scenario& scenario) {
  const double bytes = estimate_monitor_bytes(scenario);
  const double limit = memory_limit();
  if (bytes <= limit) return;
  throw InputError("limit.memory", SourceLocation{scenario.file, 0, 0, {}},
                   "checking a plan of this scenario is estimated to need "
                   "about " +
                       mib(bytes) + ", above the memory limit of " +
                       mib(limit) + " (raise it with --max-memory MiB)");
}

}  // namespace catlas
