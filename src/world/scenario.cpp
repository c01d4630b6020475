// Scenario files: JSON reading, validation (collecting every problem) and
// robot expansion. The format is documented in docs/scenario-format.md.
#include "catlas/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/lomap.hpp"
#include "io/json_reader.hpp"

namespace catlas {
namespace {

namespace json_reader = detail::json_reader;

using Json = nlohmann::ordered_json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long long kMaxInt = std::numeric_limits<int>::max();
constexpr long long kMaxGridCells = 1000000;
constexpr long long kMaxCount = 100000;

using json_reader::Bound;
using json_reader::Dialect;
using json_reader::Field;
using json_reader::integral;
using json_reader::key_path;
using json_reader::NameSet;
using json_reader::quote;
using json_reader::read_array;
using json_reader::read_bool;
using json_reader::read_integer;
using json_reader::read_name;
using json_reader::read_name_list;
using json_reader::read_number;
using json_reader::read_object;
using json_reader::read_string;
using json_reader::Reader;
using json_reader::resolve;
using json_reader::resolve_json;
using json_reader::UniqueNames;

std::optional<Point> read_xy(Reader& r, const Json& j,
                             const std::string& path) {
  auto p = json_reader::read_point(r, j, path);
  if (!p) return std::nullopt;
  return Point{p->first, p->second};
}

// ---------------------------------------------------------------------------
// Environment.

// An edge's travel time: an integer in 1..kMaxEdgeWeight.
std::optional<int> read_weight(Reader& r, const Json& j,
                               const std::string& path) {
  auto w = read_integer(r, j, path, 1, kMaxInt, "scenario.weight",
                        "an integer weight");
  if (w && *w > kMaxEdgeWeight) {
    r.error("scenario.weight", path,
            "an edge takes at most " + std::to_string(kMaxEdgeWeight) +
                " time steps, got " + std::to_string(*w));
    return std::nullopt;
  }
  return w;
}

// "limit.memory" when per-resource arrays of `bytes` would not fit in the
// memory limit (a short file can ask for many resources at many states).
bool fits_memory(Reader& r, const std::string& path, const std::string& what,
                 double bytes) {
  if (bytes <= memory_limit()) return true;
  r.error("limit.memory", path,
          what + " would need " +
              std::to_string(std::llround(bytes / (1 << 20))) +
              " MiB, above the memory limit of " +
              std::to_string(std::llround(memory_limit() / (1 << 20))) +
              " MiB (raise it with --max-memory)");
  return false;
}

// "limit.states" when an environment has more states than the limit.
bool check_state_count(Reader& r, size_t count, const std::string& path) {
  const int limit = input_limits().max_states;
  if (count <= static_cast<size_t>(limit)) return true;
  r.error("limit.states", path,
          "the environment has " + std::to_string(count) +
              " states, above the limit of " + std::to_string(limit) +
              " (raise it with --max-states)");
  return false;
}

// The JSON Schema of the object that `fields(r, entry)` reads: the table of
// the reader itself, built on a throwaway entry whose readers are never
// called.
template <typename Entry>
Json table_schema(std::vector<Field> (*fields)(Reader&, Entry&),
                  const std::string& description) {
  Reader r("", "scenario", Dialect::kScenario);
  Entry entry{};
  return json_reader::object_schema(fields(r, entry), description);
}

// A state entry of the explicit form.
struct StateEntry {
  State s;
  std::optional<std::string> id;
  bool fresh = false;  // its id is new
  UniqueNames* unique = nullptr;
};

std::vector<Field> state_fields(Reader& r, StateEntry& e) {
  return {{"id", true,
           [&r, &e](const Json& v, const std::string& p) {
             e.id = read_name(r, v, p);
             e.fresh = e.id && e.unique->add(r, *e.id, p);
           },
           [] { return json_reader::name_schema("state id, unique"); }},
          {"labels", false,
           [&r, &e](const Json& v, const std::string& p) {
             e.s.labels = read_name_list(r, v, p, "label");
           },
           [] {
             return json_reader::name_list_schema(
                 "L(q): the labels of the state (regions of the formula)");
           }},
          {"xy", false,
           [&r, &e](const Json& v, const std::string& p) {
             e.s.xy = read_xy(r, v, p);
           },
           [] { return json_reader::point_schema("position for drawing"); }},
          {"shape", false,
           [&r, &e](const Json& v, const std::string& p) {
             read_array(r, v, p, [&](const Json& pt, const std::string& pp) {
               if (auto point = read_xy(r, pt, pp)) e.s.shape.push_back(*point);
             });
           },
           [] {
             return json_reader::array_schema(json_reader::point_schema(),
                                              "polygon for drawing");
           }}};
}

// An edge entry of the explicit form; `ids` are the states' ids.
struct EdgeEntry {
  Edge e{-1, -1, 0};
  const NameSet* ids = nullptr;
  // Travel uncertainty, checked against the edge once read.
  EdgeTravel travel;
  std::optional<std::vector<DurationOutcome>> true_durations;
};

Json weight_schema(const std::string& description) {
  return json_reader::integer_schema(1, kMaxEdgeWeight, description);
}

// ---- travel uncertainty ------------------------------------------
// A probability: a number in [0, 1] ("scenario.probability" otherwise).
const Bound kProbability{0, 1};

std::optional<double> read_probability(Reader& r, const Json& v,
                                       const std::string& p) {
  return read_number(r, v, p, kProbability, "scenario.probability");
}

Json probability_schema(const std::string& description) {
  return json_reader::number_schema(kProbability, description);
}

// One {"steps": s, "p": p} of a duration distribution.
struct OutcomeEntry {
  std::optional<int> steps;
  std::optional<double> p;
};

std::vector<Field> outcome_fields(Reader& r, OutcomeEntry& o) {
  return {{"steps", true,
           [&r, &o](const Json& v, const std::string& p) {
             o.steps =
                 read_integer(r, v, p, 1, kMaxEdgeWeight, "scenario.durations",
                              "an integer number of steps");
           },
           [] {
             return json_reader::integer_schema(
                 1, kMaxEdgeWeight, "a traversal time in steps (>= 1)");
           }},
          {"p", true,
           [&r, &o](const Json& v, const std::string& p) {
             o.p = read_probability(r, v, p);
           },
           [] {
             return probability_schema(
                 "its probability; the probabilities of a distribution sum "
                 "to 1");
           }}};
}

Json durations_schema(const std::string& description) {
  Json s = json_reader::array_schema(
      table_schema(&outcome_fields, "one traversal time and its probability"),
      description);
  s["minItems"] = 1;
  return s;
}

// A duration distribution [{"steps": s, "p": p}, ...]: at least one
// outcome, distinct steps, probabilities in [0, 1] summing to 1 (within
// kProbabilityTol). Sorted by steps; nullopt after a problem.
std::optional<std::vector<DurationOutcome>> read_durations(
    Reader& r, const Json& j, const std::string& path) {
  const size_t before = r.count();
  std::vector<DurationOutcome> out;
  std::map<int, std::string> first;  // steps -> path of its entry
  read_array(r, j, path, [&](const Json& item, const std::string& p) {
    OutcomeEntry o;
    read_object(r, item, p, outcome_fields(r, o));
    if (!o.steps || !o.p) return;
    auto [it, fresh] = first.emplace(*o.steps, p);
    if (!fresh) {
      r.error("scenario.durations", key_path(p, "steps"),
              "the duration " + std::to_string(*o.steps) +
                  " is given twice (first at " + it->second + ")");
      return;
    }
    out.push_back(DurationOutcome{*o.steps, *o.p});
  });
  if (r.count() != before) return std::nullopt;
  if (out.empty()) {
    r.error("scenario.durations", path,
            "expected at least one duration {\"steps\": s, \"p\": p}");
    return std::nullopt;
  }
  double sum = 0;
  for (const DurationOutcome& o : out) sum += o.p;
  if (!(std::abs(sum - 1) <= kProbabilityTol)) {
    std::ostringstream text;
    text.precision(12);
    text << sum;
    r.error("scenario.distribution", path,
            "the probabilities sum to " + text.str() + ", expected 1");
    return std::nullopt;
  }
  std::sort(out.begin(), out.end(),
            [](const DurationOutcome& a, const DurationOutcome& b) {
              return a.steps < b.steps;
            });
  return out;
}

// The edge's travel fields, read into x.travel; checked in check_travel.
std::vector<Field> travel_fields(Reader& r, EdgeEntry& x) {
  return {{"durations", false,
           [&r, &x](const Json& v, const std::string& p) {
             if (auto d = read_durations(r, v, p)) x.travel.durations = *d;
           },
           [] {
             return durations_schema(
                 "the distribution of the traversal time, [{\"steps\": s, "
                 "\"p\": p}, ...] (weight stays the nominal time)");
           }},
          {"true_durations", false,
           [&r, &x](const Json& v, const std::string& p) {
             x.true_durations = read_durations(r, v, p);
           },
           [] {
             return durations_schema(
                 "the true distribution the simulator draws from, over "
                 "steps of 'durations' (default: 'durations')");
           }},
          {"blocked", false,
           [&r, &x](const Json& v, const std::string& p) {
             x.travel.blocked = read_probability(r, v, p).value_or(0);
           },
           [] {
             return probability_schema(
                 "probability that the edge is closed for an iteration (0)");
           }}};
}

// The cross-checks of an edge's travel uncertainty (the edge read): none on
// a self-loop, true_durations over the support of durations.
void check_travel(Reader& r, EdgeEntry& x, const std::string& path) {
  const bool self = x.e.from == x.e.to;
  const bool given = x.travel.given() || x.true_durations.has_value();
  if (self && given) {
    r.error("scenario.self_loop", path,
            "a self-loop (waiting) has no duration distribution and is never "
            "blocked");
    return;
  }
  if (!x.true_durations) return;
  if (x.travel.durations.empty()) {
    r.error("scenario.durations", key_path(path, "true_durations"),
            "true_durations needs the edge's durations (their support)");
    return;
  }
  std::vector<double> truth(x.travel.durations.size(), 0.0);
  for (const DurationOutcome& o : *x.true_durations) {
    size_t i = 0;
    while (i < truth.size() && x.travel.durations[i].steps != o.steps) ++i;
    if (i == truth.size()) {
      r.error("scenario.durations", key_path(path, "true_durations"),
              "the true duration " + std::to_string(o.steps) +
                  " is not among the edge's durations");
      return;
    }
    truth[i] = o.p;
  }
  x.travel.truth = std::move(truth);
}
// ---- end travel uncertainty -------------------------------------------------

std::vector<Field> edge_fields(Reader& r, EdgeEntry& x) {
  std::vector<Field> out = {
      {"from", true,
       [&r, &x](const Json& v, const std::string& p) {
         x.e.from = resolve_json(r, v, p, *x.ids, "state");
       },
       [] { return json_reader::name_schema("a state id"); }},
      {"to", true,
       [&r, &x](const Json& v, const std::string& p) {
         x.e.to = resolve_json(r, v, p, *x.ids, "state");
       },
       [] { return json_reader::name_schema("a state id"); }},
      {"weight", true,
       [&r, &x](const Json& v, const std::string& p) {
         x.e.weight = read_weight(r, v, p).value_or(0);
       },
       [] {
         return weight_schema("travel time W(e) in steps; 1 for a self-loop");
       }}};
  for (Field& f : travel_fields(r, x)) out.push_back(std::move(f));
  return out;
}

// States and edges given one by one; `ids` gets the state ids.
std::optional<Environment> read_explicit(Reader& r, const Json& states_json,
                                         const std::string& states_path,
                                         const Json& edges_json,
                                         const std::string& edges_path,
                                         NameSet& ids) {
  size_t before = r.count();
  std::vector<State> states;
  ids = NameSet(true);
  if (states_json.is_array() &&
      !check_state_count(r, states_json.size(), states_path)) {
    ids.known = false;
    return std::nullopt;
  }
  UniqueNames unique_states("state");
  read_array(r, states_json, states_path,
             [&](const Json& j, const std::string& path) {
               StateEntry e;
               e.unique = &unique_states;
               read_object(r, j, path, state_fields(r, e));
               if (!e.id) ids.known = false;
               if (!e.fresh) return;
               e.s.id = *e.id;
               states.push_back(e.s);
               ids.add(e.s.id);
             });

  std::vector<Edge> edges;
  std::vector<EdgeTravel> travel;
  std::vector<std::string> travel_path;  // of the edges that may be blocked
  std::map<std::pair<int, int>, std::string> first_edge;
  read_array(
      r, edges_json, edges_path, [&](const Json& j, const std::string& path) {
        EdgeEntry x;
        x.ids = &ids;
        read_object(r, j, path, edge_fields(r, x));
        const Edge& e = x.e;
        if (e.from < 0 || e.to < 0 || e.weight < 1) return;
        check_travel(r, x, path);
        if (e.from == e.to && e.weight != 1)
          r.error("scenario.self_loop", key_path(path, "weight"),
                  "a self-loop (waiting at " + quote(ids[e.from]) +
                      ") must have weight 1, got " + std::to_string(e.weight));
        auto [it, fresh] =
            first_edge.emplace(std::make_pair(e.from, e.to), path);
        if (!fresh)
          r.error("scenario.duplicate_edge", path,
                  "duplicate edge " + quote(ids[e.from]) + " -> " +
                      quote(ids[e.to]) + " (first at " + it->second + ")");
        edges.push_back(e);
        travel.push_back(x.travel);
        travel_path.push_back(path);
      });
  if (r.count() != before) return std::nullopt;
  Environment env(std::move(states), std::move(edges));
  // A robot that finds an edge closed waits at its start.
  for (int e = 0; e < env.num_edges(); ++e)
    if (travel[e].blocked > 0 && env.self_loop(env.edge(e).from) < 0)
      r.error("scenario.blocked", key_path(travel_path[e], "blocked"),
              "an edge that may be blocked must leave a state with a "
              "self-loop: a robot that finds it closed waits at " +
                  quote(ids[env.edge(e).from]));
  if (r.count() != before) return std::nullopt;
  env.set_travel(std::move(travel));
  return env;
}

struct Cell {
  int row = 0;
  int col = 0;
};

// The grid form's members as read.
struct GridEntry {
  std::optional<int> rows, cols;
  int weight = 1;
  bool wait = true;
  std::vector<std::optional<Cell>> blocked;  // nullopt: malformed
  std::vector<std::pair<std::string, std::vector<Cell>>> labels;
  std::set<std::pair<int, int>> blocked_set;
};

// A cell [row, column] inside the grid (checked when the size is valid).
std::optional<Cell> read_cell(Reader& r, const GridEntry& g, const Json& v,
                              const std::string& p) {
  std::optional<long long> row, col;
  if (v.is_array() && v.size() == 2) {
    row = integral(v[0]);
    col = integral(v[1]);
  }
  if (!row || !col) {
    r.type_error(p, "a cell [row, column] of integers", v);
    return std::nullopt;
  }
  if (g.rows && g.cols &&
      (*row < 0 || *row >= *g.rows || *col < 0 || *col >= *g.cols)) {
    r.error("scenario.grid_cell", p,
            "cell " + v.dump() + " is outside the " + std::to_string(*g.rows) +
                " x " + std::to_string(*g.cols) + " grid (rows 0.." +
                std::to_string(*g.rows - 1) + ", columns 0.." +
                std::to_string(*g.cols - 1) + ")");
    return std::nullopt;
  }
  return Cell{static_cast<int>(*row), static_cast<int>(*col)};
}

Json cell_schema() {
  const Json index = json_reader::integer_schema(0, kMaxGridCells - 1);
  return {{"type", "array"},
          {"prefixItems", Json::array({index, index})},
          {"minItems", 2},
          {"maxItems", 2},
          {"description", "a cell [row, column], row 0 at the bottom"}};
}

std::vector<Field> grid_fields(Reader& r, GridEntry& g) {
  auto size_field = [&r](const char* key, std::optional<int>& target) {
    return Field{
        key, true,
        [&r, &target](const Json& v, const std::string& p) {
          target =
              read_integer(r, v, p, 1, kMaxGridCells, "scenario.grid_size");
        },
        [] {
          return json_reader::integer_schema(
              1, kMaxGridCells, "grid size (at most 1 000 000 cells in all)");
        }};
  };
  return {
      size_field("rows", g.rows),
      size_field("cols", g.cols),
      {"weight", false,
       [&r, &g](const Json& v, const std::string& p) {
         g.weight = read_weight(r, v, p).value_or(1);
       },
       [] {
         return weight_schema("travel time of every move between neighbours");
       }},
      {"wait", false,
       [&r, &g](const Json& v, const std::string& p) {
         g.wait = read_bool(r, v, p).value_or(true);
       },
       [] {
         return json_reader::boolean_schema(
             "add a weight-1 self-loop at every cell (default true)");
       }},
      {"blocked", false,
       [&r, &g](const Json& v, const std::string& p) {
         read_array(r, v, p, [&](const Json& c, const std::string& cp) {
           g.blocked.push_back(read_cell(r, g, c, cp));
           if (g.blocked.back())
             g.blocked_set.emplace(g.blocked.back()->row,
                                   g.blocked.back()->col);
         });
       },
       [] {
         return json_reader::array_schema(cell_schema(),
                                          "cells that are not states");
       }},
      {"labels", false,
       [&r, &g](const Json& v, const std::string& p) {
         if (!v.is_object()) return r.type_error(p, "an object", v);
         for (const auto& item : v.items()) {
           std::string lp = key_path(p, item.key());
           if (item.key().empty())
             r.error("scenario.empty_name", lp, "expected a non-empty label");
           std::vector<Cell> cells;
           read_array(r, item.value(), lp,
                      [&](const Json& c, const std::string& cp) {
                        if (auto cell = read_cell(r, g, c, cp)) {
                          if (g.blocked_set.count({cell->row, cell->col}))
                            r.error("scenario.grid_cell", cp,
                                    "cell " + c.dump() +
                                        " is blocked, so it is not a state "
                                        "and cannot carry a label");
                          else
                            cells.push_back(*cell);
                        }
                      });
           g.labels.emplace_back(item.key(), cells);
         }
       },
       [] {
         return json_reader::map_schema(
             json_reader::array_schema(cell_schema()),
             "labelled cells: {label: [[row, column], ...]}");
       }}};
}

std::optional<Environment> read_grid(Reader& r, const Json& j,
                                     const std::string& path) {
  size_t before = r.count();
  GridEntry g;
  if (!read_object(r, j, path, grid_fields(r, g))) return std::nullopt;
  const std::optional<int>& rows = g.rows;
  const std::optional<int>& cols = g.cols;
  const int weight = g.weight;
  const bool wait = g.wait;
  const auto& blocked = g.blocked;
  const auto& labels = g.labels;
  const auto& blocked_set = g.blocked_set;
  if (rows && cols && static_cast<long long>(*rows) * *cols > kMaxGridCells)
    r.error("scenario.grid_size", path,
            "a grid has at most " + std::to_string(kMaxGridCells) +
                " cells, got " + std::to_string(*rows) + " x " +
                std::to_string(*cols));
  if (r.count() != before) return std::nullopt;

  const int R = *rows, C = *cols;
  if (!check_state_count(r, static_cast<size_t>(R) * C - blocked_set.size(),
                         path))
    return std::nullopt;
  std::vector<int> index(static_cast<size_t>(R) * C, 0);
  for (const auto& b : blocked) index[b->row * C + b->col] = -1;
  // The labels of each cell, in the order they are given.
  std::vector<std::vector<int>> cell_labels(static_cast<size_t>(R) * C);
  for (size_t l = 0; l < labels.size(); ++l)
    for (const auto& c : labels[l].second) {
      auto& list = cell_labels[c.row * C + c.col];
      if (list.empty() || list.back() != static_cast<int>(l))
        list.push_back(static_cast<int>(l));
    }
  std::vector<State> states;
  for (int row = 0; row < R; ++row)
    for (int col = 0; col < C; ++col) {
      if (index[row * C + col] < 0) continue;
      index[row * C + col] = static_cast<int>(states.size());
      State s;
      s.id = "r" + std::to_string(row) + "c" + std::to_string(col);
      s.xy = Point{static_cast<double>(col), static_cast<double>(row)};
      for (int l : cell_labels[row * C + col])
        if (std::find(s.labels.begin(), s.labels.end(), labels[l].first) ==
            s.labels.end())
          s.labels.push_back(labels[l].first);
      states.push_back(std::move(s));
    }
  // Out-edges of each state in increasing order of the target: below, left,
  // the self-loop, right, above.
  std::vector<Edge> edges;
  for (int row = 0; row < R; ++row)
    for (int col = 0; col < C; ++col) {
      int from = index[row * C + col];
      if (from < 0) continue;
      const int dr[] = {-1, 0, 0, 0, 1}, dc[] = {0, -1, 0, 1, 0};
      for (int k = 0; k < 5; ++k) {
        int r2 = row + dr[k], c2 = col + dc[k];
        bool self = k == 2;
        if (r2 < 0 || r2 >= R || c2 < 0 || c2 >= C || (self && !wait)) continue;
        int to = index[r2 * C + c2];
        if (to >= 0) edges.push_back(Edge{from, to, self ? 1 : weight});
      }
    }
  return Environment(std::move(states), std::move(edges));
}

std::optional<Environment> read_lomap_reference(Reader& r, const Json& j,
                                                const std::string& path,
                                                std::string& lomap_file) {
  auto given = read_name(r, j, path);
  if (!given) return std::nullopt;
  std::filesystem::path resolved(*given);
  if (resolved.is_relative())
    resolved = std::filesystem::path(r.file()).parent_path() / resolved;
  lomap_file = resolved.string();
  try {
    return load_lomap(resolved.string());
  } catch (const InputError& e) {
    for (Diagnostic d : e.diagnostics()) {
      if (d.id == "io.read")
        d = Diagnostic{"io.read",
                       SourceLocation{r.file(), 0, 0, path},
                       "cannot read LOMAP file " + quote(*given) +
                           " (looked for " + resolved.string() + ")",
                       {}};
      r.diagnostics().push_back(std::move(d));
    }
    return std::nullopt;
  }
}

// The environment's members, kept to be read once the form is known.
struct EnvironmentEntry {
  const Json *states = nullptr, *edges = nullptr, *lomap = nullptr,
             *grid = nullptr;
};

std::vector<Field> environment_fields(Reader&, EnvironmentEntry& e) {
  auto keep = [](const Json*& target) {
    return [&target](const Json& v, const std::string&) { target = &v; };
  };
  return {{"states", false, keep(e.states),
           [] {
             return json_reader::array_schema(
                 table_schema(&state_fields, "a state"),
                 "the states, numbered in the order given (with 'edges')");
           }},
          {"edges", false, keep(e.edges),
           [] {
             return json_reader::array_schema(
                 table_schema(&edge_fields, "a directed edge"),
                 "the directed edges (with 'states'); a robot waits only on a "
                 "self-loop");
           }},
          {"lomap", false, keep(e.lomap),
           [] {
             return json_reader::name_schema(
                 "a LOMAP Ts YAML file, relative to the scenario's folder");
           }},
          {"grid", false, keep(e.grid), [] {
             return table_schema(&grid_fields,
                                 "a grid of cells, each connected to its four "
                                 "neighbours");
           }}};
}

Json environment_schema() {
  Json s = table_schema(&environment_fields,
                        "the transition system: states and edges, a LOMAP "
                        "file or a grid (exactly one)");
  // Exactly one form (scenario.environment).
  s["oneOf"] = Json::array({{{"required", {"states", "edges"}}},
                            {{"required", {"lomap"}}},
                            {{"required", {"grid"}}}});
  return s;
}

// The environment, and in `names` its state ids (also when only the edges
// are wrong, so that references to states can still be checked).
std::optional<Environment> read_environment(Reader& r, const Json& j,
                                            const std::string& path,
                                            NameSet& names,
                                            std::string& lomap_file) {
  EnvironmentEntry e;
  size_t before = r.count();
  if (!read_object(r, j, path, environment_fields(r, e))) return std::nullopt;
  const Json *states = e.states, *edges = e.edges, *lomap = e.lomap,
             *grid = e.grid;
  int kinds = (states || edges) + (lomap != nullptr) + (grid != nullptr);
  if (kinds != 1) {
    r.error("scenario.environment", path,
            "expected exactly one of 'states' with 'edges', 'lomap' or 'grid'");
    return std::nullopt;
  }
  if (r.count() != before) return std::nullopt;
  if (!states != !edges) {
    r.error("scenario.missing_key", path,
            std::string("missing required key ") +
                (states ? "'edges'" : "'states'"));
    return std::nullopt;
  }
  if (states)
    return read_explicit(r, *states, key_path(path, "states"), *edges,
                         key_path(path, "edges"), names);
  auto env = lomap ? read_lomap_reference(r, *lomap, key_path(path, "lomap"),
                                          lomap_file)
                   : read_grid(r, *grid, key_path(path, "grid"));
  if (env) {
    names = NameSet(true);
    for (const auto& st : env->states()) names.add(st.id);
  }
  return env;
}

// ---------------------------------------------------------------------------
// The rest of the document.

// A number for every resource: one uniform number, or an object
// {resource: value} where missing resources get `missing`.
std::optional<std::vector<double>> read_per_resource(Reader& r, const Json& j,
                                                     const std::string& path,
                                                     const NameSet& res,
                                                     double missing,
                                                     Bound bound) {
  size_t n = res.size();
  if (j.is_number()) {
    auto v = read_number(r, j, path, bound);
    return v ? std::optional(std::vector<double>(n, *v)) : std::nullopt;
  }
  if (!j.is_object()) {
    r.type_error(path, "a number or an object {resource: number}", j);
    return std::nullopt;
  }
  std::vector<double> out(n, missing);
  for (const auto& item : j.items()) {
    std::string p = key_path(path, item.key());
    auto v = read_number(r, item.value(), p, bound);
    if (!res.known) continue;
    int h = resolve(r, item.key(), p, res, "resource");
    if (h >= 0 && v) out[h] = *v;
  }
  return out;
}

struct Document;

struct RobotEntry {
  int cls = -1;
  int start = -1;
  int count = 1;
  const Document* d = nullptr;  // the classes and states to resolve in
};

struct Document {
  Scenario s;
  bool env_ok = false;  // s.env holds the valid environment
  NameSet states, resources, classes;
  std::string_view text;  // the file's text ("" when built in code)
};

// What read_per_resource reads within `bound`: one number, or an object
// {resource: number}.
Json per_resource_schema(const Bound& bound, const std::string& description) {
  const Json number = json_reader::number_schema(bound);
  return json_reader::any_of_schema({number, json_reader::map_schema(number)},
                                    description);
}

// A resource entry.
struct ResourceEntry {
  Resource res;
  std::optional<std::string> name;
  bool fresh = false;  // its name is new
  UniqueNames* unique = nullptr;
};

std::vector<Field> resource_fields(Reader& r, ResourceEntry& e) {
  return {{"name", true,
           [&r, &e](const Json& v, const std::string& p) {
             e.name = read_name(r, v, p);
             e.fresh = e.name && e.unique->add(r, *e.name, p);
           },
           [] { return json_reader::name_schema("resource name, unique"); }},
          {"divisible", true,
           [&r, &e](const Json& v, const std::string& p) {
             e.res.divisible = read_bool(r, v, p).value_or(true);
           },
           [] {
             return json_reader::boolean_schema(
                 "true: real amounts; false: whole amounts only");
           }}};
}

void read_resources(Reader& r, Document& d, const Json& j,
                    const std::string& path) {
  UniqueNames unique("resource");
  d.resources.known = true;
  read_array(r, j, path, [&](const Json& item, const std::string& p) {
    ResourceEntry e;
    e.unique = &unique;
    read_object(r, item, p, resource_fields(r, e));
    if (!e.name) d.resources.known = false;
    if (!e.fresh) return;
    e.res.name = *e.name;
    d.s.resources.push_back(e.res);
    d.resources.add(e.res.name);
  });
}

// Capacities and sensor noise: numbers >= 0.
const Bound kNonNegative{0};

// A class entry; `resources` are the declared resources.
struct ClassEntry {
  RobotClass g;
  std::optional<std::string> name;
  bool fresh = false;  // its name is new
  UniqueNames* unique = nullptr;
  const NameSet* resources = nullptr;
};

std::vector<Field> sensor_fields(Reader& r, ClassEntry& e) {
  return {{"sigma", false,
           [&r, &e](const Json& v, const std::string& p) {
             if (auto sigma =
                     read_per_resource(r, v, p, *e.resources, 0, kNonNegative))
               e.g.sensor.sigma = *sigma;
           },
           [] {
             return per_resource_schema(
                 kNonNegative,
                 "measurement standard deviation per resource (0 = exact, "
                 "the default)");
           }},
          {"radius", false,
           [&r, &e](const Json& v, const std::string& p) {
             e.g.sensor.radius = read_integer(r, v, p, 0).value_or(0);
           },
           [] {
             return json_reader::integer_schema(
                 0, INT_MAX,
                 "sensing radius in hops, either direction (0 = only its "
                 "own state)");
           }}};
}

std::vector<Field> class_fields(Reader& r, ClassEntry& e) {
  return {{"name", true,
           [&r, &e](const Json& v, const std::string& p) {
             e.name = read_name(r, v, p);
             e.fresh = e.name && e.unique->add(r, *e.name, p);
           },
           [] { return json_reader::name_schema("class name, unique"); }},
          {"capabilities", true,
           [&r, &e](const Json& v, const std::string& p) {
             e.g.capabilities = read_name_list(r, v, p, "capability");
           },
           [] {
             return json_reader::name_list_schema(
                 "the capabilities of the class's robots");
           }},
          {"capacity", false,
           [&r, &e](const Json& v, const std::string& p) {
             if (v.is_number()) {
               e.g.capacity.total =
                   read_number(r, v, p, kNonNegative).value_or(0);
             } else if (auto per = read_per_resource(r, v, p, *e.resources, 0,
                                                     kNonNegative)) {
               e.g.capacity.uniform = false;
               e.g.capacity.per_resource = *per;
             }
           },
           [] {
             return per_resource_schema(
                 kNonNegative,
                 "storage of one robot: one budget shared by all resources, or "
                 "{resource: bound} (a resource not named: 0); default 0 (a "
                 "mission of capabilities only needs none)");
           }},
          {"sensor", false,
           [&r, &e](const Json& v, const std::string& p) {
             read_object(r, v, p, sensor_fields(r, e));
           },
           [] { return table_schema(&sensor_fields, "the robots' sensor"); }},
          // travel uncertainty
          {"failure", false,
           [&r, &e](const Json& v, const std::string& p) {
             e.g.failure = read_probability(r, v, p).value_or(0);
           },
           [] {
             return probability_schema(
                 "probability that a working robot breaks down for good "
                 "during a time step (0)");
           }}};
}

void read_classes(Reader& r, Document& d, const Json& j,
                  const std::string& path) {
  const size_t H = d.resources.size();
  UniqueNames unique("class");
  if (j.is_array() &&
      !fits_memory(r, path, "the capacities and sensors of these classes",
                   24.0 * j.size() * H))
    return;
  d.classes.known = true;
  read_array(r, j, path, [&](const Json& item, const std::string& p) {
    ClassEntry e;
    e.g.sensor.sigma.assign(H, 0.0);
    e.unique = &unique;
    e.resources = &d.resources;
    read_object(r, item, p, class_fields(r, e));
    if (!e.name) d.classes.known = false;
    if (!e.fresh) return;
    e.g.name = *e.name;
    d.s.classes.push_back(e.g);
    d.classes.add(e.g.name);
  });
}

std::vector<Field> robot_fields(Reader& r, RobotEntry& e) {
  return {
      {"class", true,
       [&r, &e](const Json& v, const std::string& p) {
         e.cls = resolve_json(r, v, p, e.d->classes, "class");
       },
       [] { return json_reader::name_schema("a class name"); }},
      {"start", true,
       [&r, &e](const Json& v, const std::string& p) {
         const Document& d = *e.d;
         e.start = resolve_json(r, v, p, d.states, "state");
         if (e.start >= 0 && d.env_ok && d.s.env.out_edges(e.start).empty())
           r.error("scenario.stuck_start", p,
                   "state " + quote(d.states[e.start]) +
                       " has no outgoing edge (not even a self-loop), so "
                       "a robot cannot start there");
       },
       [] {
         return json_reader::name_schema("the state id where the robots start");
       }},
      {"count", false,
       [&r, &e](const Json& v, const std::string& p) {
         e.count = read_integer(r, v, p, 1, kMaxCount, "scenario.count",
                                "an integer count")
                       .value_or(0);
       },
       [] {
         return json_reader::integer_schema(
             1, kMaxCount, "number of identical robots (default 1)");
       }}};
}

void read_robots(Reader& r, Document& d, const Json& j,
                 const std::string& path) {
  std::vector<RobotEntry> entries;
  read_array(r, j, path, [&](const Json& item, const std::string& p) {
    RobotEntry e;
    e.d = &d;
    read_object(r, item, p, robot_fields(r, e));
    entries.push_back(e);
  });
  long long total = 0;
  for (const auto& e : entries)
    if (e.cls >= 0 && e.start >= 0) total += e.count;
  if (total > input_limits().max_robots) {
    r.error("limit.robots", path,
            "the scenario has " + std::to_string(total) +
                " robots, above the limit of " +
                std::to_string(input_limits().max_robots) +
                " (raise it with --max-robots)");
    return;
  }
  std::vector<int> numbered(d.s.classes.size(), 0);
  for (const auto& e : entries) {
    if (e.cls < 0 || e.start < 0) continue;
    for (int n = 0; n < e.count; ++n)
      d.s.robots.push_back(Robot{
          d.s.classes[e.cls].name + "." + std::to_string(++numbered[e.cls]),
          e.cls, e.start});
  }
}

void read_truth(Reader& r, Document& d, const Json& j,
                const std::string& path) {
  if (!j.is_object()) return r.type_error(path, "an object", j);
  for (const auto& res : j.items()) {
    std::string rp = key_path(path, res.key());
    int h = d.resources.known
                ? resolve(r, res.key(), rp, d.resources, "resource")
                : -1;
    if (!res.value().is_object()) {
      r.type_error(rp, "an object {state: amount}", res.value());
      continue;
    }
    for (const auto& at : res.value().items()) {
      std::string ap = key_path(rp, at.key());
      auto amount = read_number(r, at.value(), ap);
      int q = d.states.known ? resolve(r, at.key(), ap, d.states, "state") : -1;
      if (!amount) continue;
      if (!kNonNegative.contains(*amount)) {
        r.error("scenario.truth_amount", ap,
                "expected an amount >= 0, got " + at.value().dump());
      } else if (h >= 0 && !d.s.resources[h].divisible &&
                 *amount != std::floor(*amount)) {
        r.error("scenario.truth_amount", ap,
                "resource " + quote(res.key()) +
                    " is indivisible: expected a whole amount, got " +
                    at.value().dump());
      } else if (h >= 0 && q >= 0) {
        d.s.truth(h, q) = *amount;
      }
    }
  }
}

// Parses the specification and checks that its labels, capabilities and
// resources exist.
void read_specification(Reader& r, Document& d, const Json& j,
                        const std::string& path) {
  auto text = read_string(r, j, path);
  if (!text) return;
  d.s.specification = *text;
  // A position in the formula as a position in the file: the line of the
  // specification string, its column plus the offset inside it (so that an
  // editor jumps there); in the formula when there is no file text.
  auto in_file = [&](int line, int column) -> std::pair<int, int> {
    if (d.text.empty() || line < 1 || column < 1) return {line, column};
    size_t offset = 0;
    for (int l = 1; l < line; ++l) {
      offset = text->find('\n', offset);
      if (offset == std::string::npos) return {line, column};
      ++offset;
    }
    const auto at =
        json_reader::string_position(d.text, path, offset + (column - 1));
    return at ? *at : std::make_pair(line, column);
  };
  try {
    d.s.formula = parse_formula(*text, r.file());
  } catch (const InputError& e) {
    for (Diagnostic diag : e.diagnostics()) {
      diag.location.file = r.file();
      diag.location.json_path = path;
      std::tie(diag.location.line, diag.location.column) =
          in_file(diag.location.line, diag.location.column);
      r.diagnostics().push_back(std::move(diag));
    }
    return;
  }
  d.s.horizon = bound(d.s.formula);
  if (d.s.horizon > input_limits().max_horizon)
    r.error("limit.horizon", path,
            "the specification's horizon K = " + std::to_string(d.s.horizon) +
                " is above the limit of " +
                std::to_string(input_limits().max_horizon) +
                " time steps (raise it with --max-horizon)");
  // Declared names in order (for did-you-mean) and as sets (to look up).
  std::vector<std::string> labels = d.s.env.labels(), capabilities;
  const std::unordered_set<std::string> label_set(labels.begin(), labels.end());
  std::unordered_set<std::string> capability_set;
  for (const auto& g : d.s.classes)
    for (const auto& c : g.capabilities)
      if (capability_set.insert(c).second) capabilities.push_back(c);
  for (const Task* task : tasks(d.s.formula)) {
    auto report = [&](const std::string& kind, const std::string& name,
                      const std::string& problem,
                      const std::vector<std::string>& valid) {
      const auto [line, column] = in_file(task->line, task->column);
      r.diagnostics().push_back(
          Diagnostic{"scenario.unknown_" + kind,
                     SourceLocation{r.file(), line, column, path},
                     kind + " " + quote(name) + " " + problem +
                         r.did_you_mean(name, valid),
                     {}});
    };
    if (d.env_ok && !label_set.count(task->label))
      report("label", task->label, "is carried by no state", labels);
    if (d.classes.known)
      for (const auto& [c, n] : task->capabilities)
        if (!capability_set.count(c))
          report("capability", c, "belongs to no class", capabilities);
    if (d.resources.known)
      for (const auto& [h, amount] : task->resources)
        if (d.s.find_resource(h) < 0)
          report("resource", h, "is not declared", d.resources.names());
  }
}

// {resource: {state: amount >= 0}} (truth, production).
Json amounts_schema(const std::string& description) {
  return json_reader::map_schema(
      json_reader::map_schema(json_reader::number_schema(kNonNegative)),
      description);
}

const Bound kPositive{0, kInf, true};

std::vector<Field> belief_fields(Reader& r, Document& d) {
  BeliefSettings& b = d.s.belief;
  return {{"prior_mean", false,
           [&r, &b](const Json& v, const std::string& p) {
             b.prior_mean = read_number(r, v, p).value_or(b.prior_mean);
           },
           [] {
             return json_reader::number_schema(
                 Bound{}, "prior mean of every (state, resource) filter (0)");
           }},
          {"prior_variance", false,
           [&r, &b](const Json& v, const std::string& p) {
             b.prior_variance =
                 read_number(r, v, p, kPositive).value_or(b.prior_variance);
           },
           [] {
             return json_reader::number_schema(kPositive,
                                               "prior variance P0 (3.0)");
           }},
          {"weights", false,
           [&r, &d](const Json& v, const std::string& p) {
             std::vector<double>& weights = d.s.belief.weights;
             if (!v.is_object())
               return r.type_error(p, "an object {resource: weight}", v);
             if (auto w =
                     read_per_resource(r, v, p, d.resources, 1, kNonNegative)) {
               weights = *w;
               bool positive = weights.empty();
               for (double x : weights) positive = positive || x > 0;
               if (!positive)
                 r.error("scenario.range", p,
                         "expected at least one positive weight");
             }
           },
           [] {
             return json_reader::map_schema(
                 json_reader::number_schema(kNonNegative),
                 "the weight of each resource in the uncertainty map (1 for a "
                 "resource not named); at least one positive");
           }},
          // travel belief
          {"travel_prior_count", false,
           [&r, &b](const Json& v, const std::string& p) {
             b.travel_prior_count =
                 read_number(r, v, p, kPositive).value_or(b.travel_prior_count);
           },
           [] {
             return json_reader::number_schema(
                 kPositive,
                 "n0: the travel belief starts from the edges' durations as "
                 "n0 pseudo-counts (1)");
           }}};
}

void read_belief(Reader& r, Document& d, const Json& j,
                 const std::string& path) {
  read_object(r, j, path, belief_fields(r, d));
}

// ---- the settings: the table's records (settings.hpp) ----------------------

// The typed field of a setting a scenario holds; empty for the others.
SettingField scenario_field(Setting id, LoopSettings& loop,
                            SolverSettings& solver) {
  switch (id) {
    case Setting::kTimeLimit:
      return SettingField::of(solver.time_limit_s);
    case Setting::kGap:
      return SettingField::of(solver.mip_gap);
    case Setting::kThreads:
      return SettingField::of(solver.threads);
    case Setting::kIsolate:
      return SettingField::of(solver.isolate);
    case Setting::kHeuristic:
      return SettingField::of(solver.heuristic);
    case Setting::kUntilCases:
      return SettingField::of(solver.until_cases);
    case Setting::kUntilSearch:
      return SettingField::of(solver.until_search);
    case Setting::kAlpha:
      return SettingField::of(loop.alpha);
    case Setting::kDecay:
      return SettingField::of(loop.decay);
    case Setting::kExplorationWeight:
      return SettingField::of(loop.exploration_weight);
    case Setting::kMaxIterations:
      return SettingField::of(loop.max_iterations);
    case Setting::kPatience:
      return SettingField::of(loop.patience);
    case Setting::kTolerance:
      return SettingField::of(loop.tolerance);
    case Setting::kSeed:
      return SettingField::of(loop.seed);
    case Setting::kRisk:
      return SettingField::of(loop.risk);
    default:
      return {};
  }
}

// What the reader fills of the settings of one section ("loop", "solver").
struct SettingsEntry {
  LoopSettings loop;
  SolverSettings solver;
  std::vector<Setting> given;  // the keys present
};

// The default as the schema's and --help's descriptions state it.
std::string default_text(const SettingRecord& s) {
  if (!s.default_text.empty()) return s.default_text;
  if (s.default_value.is_boolean())
    return s.default_value.get<bool>() ? "true" : "false";
  return s.value_text(s.default_value);
}

// The member of one setting: read within the table's range, its schema from
// the same record.
Field setting_member(Reader& r, const SettingRecord& s, SettingsEntry& e) {
  const std::string key = s.scenario_key.substr(s.scenario_key.find('.') + 1);
  const Bound bound{s.lo, std::min(s.hi, kMaxMagnitude), s.lo_open};
  return {key, false,
          [&r, &s, &e, bound](const Json& v, const std::string& p) {
            const SettingField f = scenario_field(s.id, e.loop, e.solver);
            e.given.push_back(s.id);
            switch (s.type) {
              case SettingType::kNumber: {
                const auto x = read_number(r, v, p, bound);
                if (x && s.hi_open && *x >= s.hi)
                  r.error("scenario.range", p,
                          "expected " + (s.noun.empty() ? "a number" : s.noun) +
                              " " + s.range_text() + ", got " + v.dump());
                else if (x)
                  *f.number = *x;
                break;
              }
              case SettingType::kInteger:
                if (auto x = read_integer(r, v, p, static_cast<long long>(s.lo),
                                          static_cast<long long>(s.hi)))
                  *f.integer = *x;
                break;
              case SettingType::kSeed:
                if (v.is_number_unsigned())
                  *f.seed = v.get<unsigned long long>();
                else if (auto x = read_integer(r, v, p, 0))
                  *f.seed = static_cast<unsigned long long>(*x);
                break;
              case SettingType::kSwitch:
              case SettingType::kFlag:
                if (auto x = read_bool(r, v, p)) *f.boolean = *x;
                break;
            }
          },
          [&s, bound] {
            const std::string description =
                s.help + " (default " + default_text(s) + ")";
            switch (s.type) {
              case SettingType::kNumber: {
                Json schema = json_reader::number_schema(bound, description);
                if (s.hi_open) {
                  schema.erase("maximum");
                  schema["exclusiveMaximum"] = s.hi;
                }
                return schema;
              }
              case SettingType::kInteger:
                return json_reader::integer_schema(static_cast<long long>(s.lo),
                                                   static_cast<long long>(s.hi),
                                                   description);
              case SettingType::kSeed:
                return Json{
                    {"type", "integer"},
                    {"minimum", 0},
                    {"maximum", std::numeric_limits<std::uint64_t>::max()},
                    {"description", description}};
              case SettingType::kSwitch:
              case SettingType::kFlag:
                break;
            }
            return json_reader::boolean_schema(description);
          }};
}

// A travel risk: 0 <= EPS < 1 (the bound takes 1, the reader refuses it).
const Bound kTravelRisk{0, 1};

// The members of the settings section `section` ("loop", "solver"): the
// records whose scenario key is in it, in the table's order.
std::vector<Field> section_fields(Reader& r, SettingsEntry& e,
                                  const std::string& section) {
  std::vector<Field> fields;
  for (const SettingRecord& s : user_settings())
    if (s.scenario_key.compare(0, section.size() + 1, section + ".") == 0)
      fields.push_back(setting_member(r, s, e));
  return fields;
}

std::vector<Field> loop_fields(Reader& r, SettingsEntry& e) {
  std::vector<Field> fields = section_fields(r, e, "loop");
  // The travel risk has no default to state (none: the nominal weights), so
  // it is read here, not from the table of settings.
  fields.push_back(
      Field{"travel_risk", false,
            [&r, &e](const Json& v, const std::string& p) {
              auto eps = read_number(r, v, p, kTravelRisk);
              if (eps && *eps >= kTravelRisk.hi)
                r.error("scenario.range", p,
                        "expected a travel risk >= 0 and < 1, got 1");
              else if (eps)
                e.loop.travel_risk = *eps;
            },
            [] {
              Json s = json_reader::number_schema(
                  kTravelRisk,
                  "plan on durations under which the plan succeeds with "
                  "probability at least 1 - travel_risk, 0 <= travel_risk < 1 "
                  "(default: on the nominal weights)");
              s.erase("maximum");
              s["exclusiveMaximum"] = kTravelRisk.hi;
              return s;
            }});
  return fields;
}

std::vector<Field> solver_fields(Reader& r, SettingsEntry& e) {
  std::vector<Field> fields = section_fields(r, e, "solver");
  // The backend is a name, not a number of the table of settings.
  fields.push_back(
      Field{"backend", false,
            [&r, &e](const Json& v, const std::string& p) {
              const std::optional<std::string> id = read_string(r, v, p);
              if (!id) return;
              if (*id != "cbc" && *id != "cbc-program")
                r.error("scenario.range", p,
                        "expected a solver: \"cbc\" (CBC's library) or "
                        "\"cbc-program\" (CBC's program through MPS files), "
                        "got \"" +
                            printable(*id) + "\"");
              else
                e.solver.backend = *id;
            },
            [] {
              json_reader::Json schema = json_reader::string_schema(
                  "the solver backend: cbc (CBC's library, default) or "
                  "cbc-program (CBC's program through MPS files)");
              schema["enum"] = {"cbc", "cbc-program"};
              return schema;
            }});
  return fields;
}

void read_settings(Reader& r, Document& d, const Json& j,
                   const std::string& path,
                   std::vector<Field> (*fields)(Reader&, SettingsEntry&)) {
  SettingsEntry e{d.s.loop, d.s.solver, {}};
  read_object(r, j, path, fields(r, e));
  d.s.loop = e.loop;
  d.s.solver = e.solver;
  d.s.given_settings.insert(d.s.given_settings.end(), e.given.begin(),
                            e.given.end());
}
// ---- end the settings -------------------------------------------------------

// --- dynamics ---
// "dynamics": {"reset": bool, "production": {resource: {state: amount}},
// "process_variance": {resource: variance} or one number}.
struct DynamicsEntry {
  Document* d = nullptr;
  std::string production_path;
  bool produces = false;  // some amount is positive
};

std::vector<Field> dynamics_fields(Reader& r, DynamicsEntry& e) {
  return {
      {"reset", false,
       [&r, &e](const Json& v, const std::string& p) {
         DynamicsSettings& dyn = e.d->s.dynamics;
         dyn.reset = read_bool(r, v, p).value_or(dyn.reset);
       },
       [] {
         return json_reader::boolean_schema(
             "true (default): every iteration starts from the truth; false: "
             "the truth carries over");
       }},
      {"production", false,
       [&r, &e](const Json& v, const std::string& p) {
         Document& d = *e.d;
         DynamicsSettings& dyn = d.s.dynamics;
         e.production_path = p;
         if (!v.is_object()) return r.type_error(p, "an object", v);
         dyn.production = Eigen::MatrixXd::Zero(
             d.s.num_resources(), static_cast<Eigen::Index>(d.states.size()));
         for (const auto& res : v.items()) {
           const std::string rp = key_path(p, res.key());
           const int h = d.resources.known ? resolve(r, res.key(), rp,
                                                     d.resources, "resource")
                                           : -1;
           if (!res.value().is_object()) {
             r.type_error(rp, "an object {state: amount}", res.value());
             continue;
           }
           for (const auto& at : res.value().items()) {
             const std::string ap = key_path(rp, at.key());
             auto amount = read_number(r, at.value(), ap);
             const int q = d.states.known
                               ? resolve(r, at.key(), ap, d.states, "state")
                               : -1;
             if (!amount) continue;
             if (!kNonNegative.contains(*amount)) {
               r.error("scenario.production", ap,
                       "expected an amount >= 0 per iteration, got " +
                           at.value().dump());
             } else if (h >= 0 && !d.s.resources[h].divisible &&
                        *amount != std::floor(*amount)) {
               r.error("scenario.production", ap,
                       "resource " + quote(res.key()) +
                           " is indivisible: expected a whole amount per "
                           "iteration, got " +
                           at.value().dump());
             } else if (h >= 0 && q >= 0) {
               dyn.production(h, q) = *amount;
               e.produces = e.produces || *amount > 0;
             }
           }
         }
       },
       [] {
         return amounts_schema(
             "added to the truth after every iteration (needs reset false): "
             "{resource: {state: amount}}");
       }},
      {"process_variance", false,
       [&r, &e](const Json& v, const std::string& p) {
         if (auto q =
                 read_per_resource(r, v, p, e.d->resources, 0, kNonNegative))
           e.d->s.dynamics.process_variance = *q;
       },
       [] {
         return per_resource_schema(
             kNonNegative,
             "added to the belief's variance at every state after every "
             "iteration: one number, or {resource: variance}");
       }}};
}

void read_dynamics(Reader& r, Document& d, const Json& j,
                   const std::string& path) {
  DynamicsEntry e;
  e.d = &d;
  read_object(r, j, path, dynamics_fields(r, e));
  if (e.produces && d.s.dynamics.reset)
    r.error("scenario.dynamics", e.production_path,
            "production needs \"reset\": false (with reset the truth starts "
            "afresh every iteration)");
}
// --- end dynamics ---

// ---- exchange states ---------------------------------------------
// "exchange": {"states": [...], "labels": [...]}: the designated states are
// the union of the states named and the states carrying a label named. An
// object that designates no state at all is an error (remove the key to
// allow exchanges everywhere).
struct ExchangeEntry {
  const Document* d = nullptr;
  bool env_known = false;
  std::vector<char> designated;
  bool named_any = false;
  std::vector<std::string> labels;
  std::unordered_set<std::string> label_set;
};

std::vector<Field> exchange_fields(Reader& r, ExchangeEntry& e) {
  return {{"states", false,
           [&r, &e](const Json& v, const std::string& p) {
             read_array(r, v, p, [&](const Json& item, const std::string& ip) {
               e.named_any = true;
               if (!e.env_known) return;
               int q = resolve_json(r, item, ip, e.d->states, "state");
               if (q >= 0) e.designated[q] = 1;
             });
           },
           [] {
             return json_reader::array_schema(json_reader::name_schema(),
                                              "exchange states by id");
           }},
          {"labels", false,
           [&r, &e](const Json& v, const std::string& p) {
             read_array(r, v, p, [&](const Json& item, const std::string& ip) {
               e.named_any = true;
               auto label = read_string(r, item, ip);
               if (!label || !e.env_known) return;
               if (!e.label_set.count(*label)) {
                 r.error("scenario.unknown_label", ip,
                         "label " + quote(*label) + " is carried by no state" +
                             r.did_you_mean(*label, e.labels));
                 return;
               }
               for (int q : e.d->s.env.states_with_label(*label))
                 e.designated[q] = 1;
             });
           },
           [] {
             return json_reader::array_schema(
                 json_reader::string_schema(),
                 "every state carrying one of these labels is an exchange "
                 "state");
           }}};
}

Json exchange_schema() {
  Json s = table_schema(&exchange_fields,
                        "the states where robots may exchange resources: the "
                        "union of the states and labels named (leave the key "
                        "out for every state)");
  // Some state or label is named (scenario.exchange_empty).
  s["anyOf"] = Json::array({{{"required", {"states"}},
                             {"properties", {{"states", {{"minItems", 1}}}}}},
                            {{"required", {"labels"}},
                             {"properties", {{"labels", {{"minItems", 1}}}}}}});
  return s;
}

void read_exchange(Reader& r, Document& d, const Json& j,
                   const std::string& path) {
  ExchangeEntry e;
  e.d = &d;
  e.env_known = d.env_ok && d.states.known;
  e.designated.assign(d.states.size(), 0);
  if (e.env_known) {
    e.labels = d.s.env.labels();
    e.label_set.insert(e.labels.begin(), e.labels.end());
  }
  const size_t problems_before = r.diagnostics().size();
  const bool ok = read_object(r, j, path, exchange_fields(r, e));
  if (!ok) return;
  // (A misspelt key is reported as such, not as an empty object too.)
  if (!e.named_any && r.diagnostics().size() == problems_before) {
    r.error("scenario.exchange_empty", path,
            "the exchange key designates no state (give \"states\" or "
            "\"labels\", or leave the key out to allow exchanges at every "
            "state)");
    return;
  }
  if (!e.env_known) return;
  d.s.exchange_limited = std::find(e.designated.begin(), e.designated.end(),
                                   0) != e.designated.end();
  d.s.exchange_states = std::move(e.designated);
}
// ---- end exchange states ----------------------------------------------------

// The members of a scenario document.
std::vector<Field> document_fields(Reader& r, Document& d) {
  auto section = [&r, &d](void (*read)(Reader&, Document&, const Json&,
                                       const std::string&)) {
    return [&r, &d, read](const Json& v, const std::string& p) {
      read(r, d, v, p);
    };
  };
  return {
      {"$schema", false,
       [&r](const Json& v, const std::string& p) { read_string(r, v, p); },
       [] {
         return json_reader::string_schema(
             "the JSON Schema of the file, for editors (catlas schema); "
             "catlas does not read it");
       }},
      {"name", false,
       [&r, &d](const Json& v, const std::string& p) {
         d.s.name = read_string(r, v, p).value_or(d.s.name);
       },
       [] {
         return json_reader::string_schema(
             "name used in reports (default: the file name without folder "
             "and extension)");
       }},
      {"description", false,
       [&r, &d](const Json& v, const std::string& p) {
         d.s.description = read_string(r, v, p).value_or("");
       },
       [] {
         return json_reader::string_schema("what the scenario is, in words");
       }},
      {"environment", true,
       [&r, &d](const Json& v, const std::string& p) {
         if (auto env = read_environment(r, v, p, d.states, d.s.lomap_file)) {
           d.s.env = std::move(*env);
           d.env_ok = true;
         }
       },
       &environment_schema},
      {"resources", false,
       [&r, &d](const Json& v, const std::string& p) {
         read_resources(r, d, v, p);
         if (!fits_memory(r, p, "the truth of these resources at every state",
                          8.0 * d.s.resources.size() * d.states.size())) {
           d.resources.known = false;
           d.s.resources.clear();
         }
         d.s.truth = Eigen::MatrixXd::Zero(
             d.s.num_resources(), static_cast<Eigen::Index>(d.states.size()));
         d.s.belief.weights.assign(d.s.resources.size(), 1.0);
       },
       [] {
         return json_reader::array_schema(
             table_schema(&resource_fields, "a resource type"),
             "the resource types, in the order of the truth's rows (may be "
             "empty; default: none, a mission of capabilities only)");
       }},
      {"classes", true, section(read_classes),
       [] {
         return json_reader::array_schema(
             table_schema(&class_fields, "a robot class"), "robot classes");
       }},
      {"robots", true, section(read_robots),
       [] {
         return json_reader::array_schema(
             table_schema(&robot_fields, "robots of one class at one start"),
             "the robots, named <class>.<n> in file order");
       }},
      {"truth", false, section(read_truth),
       [] {
         return amounts_schema(
             "the hidden ground truth {resource: {state: amount}}, 0 where "
             "not given; only the simulator sees it");
       }},
      {"specification", true, section(read_specification),
       [] {
         Json s = json_reader::string_schema(
             "the CaTL formula (docs/formula-grammar.md), e.g. F[0,30] T(2, "
             "red, {(a,1)}, {(h1,15)})");
         s["minLength"] = 1;
         return s;
       }},
      {"belief", false, section(read_belief),
       [] {
         return table_schema(&belief_fields,
                             "the Kalman filter's prior and the weights of "
                             "the uncertainty map");
       }},
      {"loop", false,
       [&r, &d](const Json& v, const std::string& p) {
         read_settings(r, d, v, p, &loop_fields);
       },
       [] {
         return table_schema(&loop_fields,
                             "the iterative plan / execute / observe loop");
       }},
      {"solver", false,
       [&r, &d](const Json& v, const std::string& p) {
         read_settings(r, d, v, p, &solver_fields);
       },
       [] { return table_schema(&solver_fields, "MILP solver settings"); }},
      {"dynamics", false, section(read_dynamics),
       [] {
         return table_schema(&dynamics_fields,
                             "how the world changes between iterations "
                             "(default: the truth resets)");
       }},
      {"exchange", false, section(read_exchange), &exchange_schema}};
}

// Reads a whole scenario document; throws InputError with every diagnostic
// collected in `r` (including earlier ones) if there is any. `text` is the
// file's text ("" when built in code), to locate formula errors in it.
Scenario read_document(Reader& r, const Json& doc, std::string_view text = {}) {
  Document d;
  d.text = text;
  d.s.file = r.file();
  d.s.name = std::filesystem::path(r.file()).stem().string();
  // Without "resources" there are none (a mission of capabilities only).
  d.resources.known = !doc.is_object() || !doc.contains("resources");
  read_object(r, doc, "", document_fields(r, d));
  // A robot that finds an edge closed waits at its start with what it
  // carries, which it can do only at an exchange state.
  if (d.env_ok && d.s.exchange_restricted())
    for (int e = 0; e < d.s.env.num_edges(); ++e) {
      const int from = d.s.env.edge(e).from;
      if (d.s.env.travel(e).blocked > 0 && !d.s.exchanges_at(from))
        r.error("scenario.blocked",
                d.s.lomap_file.empty()
                    ? "/environment/edges/" + std::to_string(e) + "/blocked"
                    : "/environment/lomap",
                "the edge " + quote(d.s.env.state(from).id) + " -> " +
                    quote(d.s.env.state(d.s.env.edge(e).to).id) +
                    " may be blocked, so it must leave an exchange state: a "
                    "robot that finds it closed waits there with its load");
    }
  if (d.s.resources.empty() && d.s.truth.cols() != d.s.env.num_states())
    d.s.truth = Eigen::MatrixXd::Zero(0, d.s.env.num_states());
  if (!r.diagnostics().empty()) throw InputError(std::move(r.diagnostics()));
  return std::move(d.s);
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& file) {
  std::vector<Diagnostic> duplicates;
  Json doc = json_reader::parse_text(
      text, file, {"scenario", "invalid JSON", true, true}, duplicates);
  Reader r(file, "scenario", Dialect::kScenario, std::move(duplicates));
  return read_document(r, doc, text);
}

Scenario load_scenario(const std::string& path) {
  return parse_scenario(read_text_file(path), path);
}

nlohmann::ordered_json scenario_schema() {
  Json s = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
            {"title", "catlas scenario"}};
  Json body = table_schema(&document_fields,
                           "A scenario of catlas: the environment, the "
                           "resources, the robot classes and robots, the "
                           "hidden truth, the CaTL specification and the "
                           "settings (docs/scenario-format.md).");
  for (auto& item : body.items()) s[item.key()] = item.value();
  return s;
}

Scenario make_scenario(std::string name, Environment env,
                       std::vector<Resource> resources,
                       std::vector<RobotClass> classes,
                       std::vector<Robot> robots, Eigen::MatrixXd truth,
                       const std::string& specification) {
  const int H = static_cast<int>(resources.size());
  const int Q = env.num_states();
  auto points = [](const std::vector<Point>& pts) {
    Json out = Json::array();
    for (const auto& p : pts) out.push_back({p.x, p.y});
    return out;
  };
  auto by_resource = [&](const std::vector<double>& values) {
    CATLAS_CHECK(static_cast<int>(values.size()) == H,
                 "per-resource values need one entry per resource");
    Json out = Json::object();
    for (int h = 0; h < H; ++h) out[resources[h].name] = values[h];
    return out;
  };
  Json doc = {{"name", name}};
  Json& environment = doc["environment"];
  environment["states"] = Json::array();
  for (const auto& s : env.states()) {
    Json state = {{"id", s.id}, {"labels", s.labels}};
    if (s.xy) state["xy"] = points({*s.xy})[0];
    if (!s.shape.empty()) state["shape"] = points(s.shape);
    environment["states"].push_back(state);
  }
  environment["edges"] = Json::array();
  for (int i = 0; i < env.num_edges(); ++i) {
    const Edge& e = env.edge(i);
    Json edge = {{"from", env.state(e.from).id},
                 {"to", env.state(e.to).id},
                 {"weight", e.weight}};
    // travel uncertainty
    const EdgeTravel& t = env.travel(i);
    auto outcomes = [&](bool true_law) {
      Json out = Json::array();
      for (size_t k = 0; k < t.durations.size(); ++k)
        out.push_back({{"steps", t.durations[k].steps},
                       {"p", true_law ? t.truth[k] : t.durations[k].p}});
      return out;
    };
    if (!t.durations.empty()) edge["durations"] = outcomes(false);
    if (!t.truth.empty()) edge["true_durations"] = outcomes(true);
    if (t.blocked > 0) edge["blocked"] = t.blocked;
    environment["edges"].push_back(std::move(edge));
  }
  doc["resources"] = Json::array();
  for (const auto& h : resources)
    doc["resources"].push_back({{"name", h.name}, {"divisible", h.divisible}});
  doc["classes"] = Json::array();
  for (const auto& g : classes) {
    Json cls = {{"name", g.name}, {"capabilities", g.capabilities}};
    cls["capacity"] = g.capacity.uniform ? Json(g.capacity.total)
                                         : by_resource(g.capacity.per_resource);
    cls["sensor"] = {{"radius", g.sensor.radius}};
    if (!g.sensor.sigma.empty())
      cls["sensor"]["sigma"] = by_resource(g.sensor.sigma);
    if (g.failure > 0) cls["failure"] = g.failure;
    doc["classes"].push_back(cls);
  }
  doc["robots"] = Json::array();
  for (const auto& robot : robots) {
    CATLAS_CHECK(robot.cls >= 0 &&
                     robot.cls < static_cast<int>(classes.size()) &&
                     robot.start >= 0 && robot.start < Q,
                 "robot class or start index out of range");
    doc["robots"].push_back({{"class", classes[robot.cls].name},
                             {"start", env.state(robot.start).id}});
  }
  if (truth.size() > 0) {
    CATLAS_CHECK(truth.rows() == H && truth.cols() == Q,
                 "truth must be resources x states");
    Json& t = doc["truth"];
    t = Json::object();
    for (int h = 0; h < H; ++h)
      for (int q = 0; q < Q; ++q)
        if (truth(h, q) != 0)
          t[resources[h].name][env.state(q).id] = truth(h, q);
  }
  doc["specification"] = specification;
  Reader r("", "scenario", Dialect::kScenario);
  Scenario s = read_document(r, doc);
  for (size_t i = 0; i < robots.size(); ++i)
    CATLAS_CHECK(robots[i].id.empty() || robots[i].id == s.robots[i].id,
                 "robot ids are '<class>.<n>' in order: expected " +
                     s.robots[i].id + ", got " + robots[i].id);
  return s;
}

nlohmann::json scenario_setting(const Scenario& sc, Setting id) {
  LoopSettings loop = sc.loop;
  SolverSettings solver = sc.solver;
  return scenario_field(id, loop, solver).get();
}

SettingValues settings_in_force(const Scenario& sc, const std::string& command,
                                const SettingValues& given) {
  SettingValues out;
  for (const SettingRecord& s : user_settings()) {
    if (!s.in(command)) continue;
    const auto option = given.find(s.id);
    if (option != given.end()) {
      const std::string problem = s.check(option->second.value);
      CATLAS_CHECK(problem.empty(), s.name + ": " + problem);
      out[s.id] = {option->second.value, SettingSource::kOption};
    } else if (s.own_default(command) || s.scenario_key.empty()) {
      out[s.id] = {s.default_for(command), SettingSource::kDefault};
    } else {
      const bool in_file =
          std::find(sc.given_settings.begin(), sc.given_settings.end(), s.id) !=
          sc.given_settings.end();
      out[s.id] = {scenario_setting(sc, s.id), in_file
                                                   ? SettingSource::kScenario
                                                   : SettingSource::kDefault};
    }
  }
  return out;
}

bool DynamicsSettings::given() const {
  if (!reset) return true;
  if (production.size() > 0 && production.maxCoeff() > 0) return true;
  for (double q : process_variance)
    if (q > 0) return true;
  return false;
}

double whole_unit_credit(const Scenario& sc, const Task& task, double credit) {
  constexpr double kWhole = 1e-9;
  auto whole = [&](double x) {
    return std::abs(x - std::round(x)) <= kWhole * std::max(1.0, std::abs(x));
  };
  double c = std::max(0.0, credit);
  // Each pass lowers c to the largest multiple of 1/rs(h) at or below it,
  // resource by resource, until every amount is whole: the largest common
  // point of those grids at or below the credit. The grids are finite, so
  // this ends; a pass that finds no whole common point goes on down to 0.
  for (int pass = 0; pass < 1000; ++pass) {
    bool all_whole = true;
    for (const auto& [name, amount] : task.resources) {
      const int h = sc.find_resource(name);
      if (h < 0 || sc.resources[h].divisible || amount <= 0) continue;
      if (whole(c * amount)) continue;
      all_whole = false;
      c = std::min(c, std::floor(c * amount + kWhole) / amount);
    }
    if (all_whole) return c;
  }
  return 0;
}

std::vector<int> robots_without_walk(const Scenario& sc) {
  std::map<int, bool> stuck;  // by start state
  std::vector<int> out;
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    const int start = sc.robots[j].start;
    auto it = stuck.find(start);
    if (it == stuck.end())
      it = stuck
               .emplace(start, at_a_state_at(sc.env, start, sc.horizon) ==
                                   std::optional<bool>(false))
               .first;
    if (it->second) out.push_back(j);
  }
  return out;
}

}  // namespace catlas
