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
  read_array(
      r, states_json, states_path, [&](const Json& j, const std::string& path) {
        State s;
        std::optional<std::string> id;
        bool fresh = false;
        read_object(r, j, path,
                    {{"id", true,
                      [&](const Json& v, const std::string& p) {
                        id = read_name(r, v, p);
                        fresh = id && unique_states.add(r, *id, p);
                      }},
                     {"labels", false,
                      [&](const Json& v, const std::string& p) {
                        s.labels = read_name_list(r, v, p, "label");
                      }},
                     {"xy", false,
                      [&](const Json& v, const std::string& p) {
                        s.xy = read_xy(r, v, p);
                      }},
                     {"shape", false, [&](const Json& v, const std::string& p) {
                        read_array(r, v, p,
                                   [&](const Json& pt, const std::string& pp) {
                                     if (auto point = read_xy(r, pt, pp))
                                       s.shape.push_back(*point);
                                   });
                      }}});
        if (!id) ids.known = false;
        if (!fresh) return;
        s.id = *id;
        states.push_back(s);
        ids.add(s.id);
      });

  std::vector<Edge> edges;
  std::map<std::pair<int, int>, std::string> first_edge;
  read_array(
      r, edges_json, edges_path, [&](const Json& j, const std::string& path) {
        Edge e{-1, -1, 0};
        read_object(r, j, path,
                    {{"from", true,
                      [&](const Json& v, const std::string& p) {
                        e.from = resolve_json(r, v, p, ids, "state");
                      }},
                     {"to", true,
                      [&](const Json& v, const std::string& p) {
                        e.to = resolve_json(r, v, p, ids, "state");
                      }},
                     {"weight", true, [&](const Json& v, const std::string& p) {
                        e.weight = read_weight(r, v, p).value_or(0);
                      }}});
        if (e.from < 0 || e.to < 0 || e.weight < 1) return;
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
      });
  if (r.count() != before) return std::nullopt;
  return Environment(std::move(states), std::move(edges));
}

struct Cell {
  int row = 0;
  int col = 0;
};

std::optional<Environment> read_grid(Reader& r, const Json& j,
                                     const std::string& path) {
  size_t before = r.count();
  std::optional<int> rows, cols;
  int weight = 1;
  bool wait = true;
  std::vector<std::optional<Cell>> blocked;  // nullopt: malformed
  std::vector<std::pair<std::string, std::vector<Cell>>> labels;
  std::set<std::pair<int, int>> blocked_set;

  // A cell [row, column] inside the grid (checked when the size is valid).
  auto read_cell = [&](const Json& v,
                       const std::string& p) -> std::optional<Cell> {
    std::optional<long long> row, col;
    if (v.is_array() && v.size() == 2) {
      row = integral(v[0]);
      col = integral(v[1]);
    }
    if (!row || !col) {
      r.type_error(p, "a cell [row, column] of integers", v);
      return std::nullopt;
    }
    if (rows && cols &&
        (*row < 0 || *row >= *rows || *col < 0 || *col >= *cols)) {
      r.error("scenario.grid_cell", p,
              "cell " + v.dump() + " is outside the " + std::to_string(*rows) +
                  " x " + std::to_string(*cols) + " grid (rows 0.." +
                  std::to_string(*rows - 1) + ", columns 0.." +
                  std::to_string(*cols - 1) + ")");
      return std::nullopt;
    }
    return Cell{static_cast<int>(*row), static_cast<int>(*col)};
  };
  auto size_field = [&](const char* key, std::optional<int>& target) {
    return Field{key, true, [&](const Json& v, const std::string& p) {
                   target = read_integer(r, v, p, 1, kMaxGridCells,
                                         "scenario.grid_size");
                 }};
  };
  if (!read_object(
          r, j, path,
          {size_field("rows", rows),
           size_field("cols", cols),
           {"weight", false,
            [&](const Json& v, const std::string& p) {
              weight = read_weight(r, v, p).value_or(1);
            }},
           {"wait", false,
            [&](const Json& v, const std::string& p) {
              wait = read_bool(r, v, p).value_or(true);
            }},
           {"blocked", false,
            [&](const Json& v, const std::string& p) {
              read_array(r, v, p, [&](const Json& c, const std::string& cp) {
                blocked.push_back(read_cell(c, cp));
                if (blocked.back())
                  blocked_set.emplace(blocked.back()->row, blocked.back()->col);
              });
            }},
           {"labels", false, [&](const Json& v, const std::string& p) {
              if (!v.is_object()) return r.type_error(p, "an object", v);
              for (const auto& item : v.items()) {
                std::string lp = key_path(p, item.key());
                if (item.key().empty())
                  r.error("scenario.empty_name", lp,
                          "expected a non-empty label");
                std::vector<Cell> cells;
                read_array(r, item.value(), lp,
                           [&](const Json& c, const std::string& cp) {
                             if (auto cell = read_cell(c, cp)) {
                               if (blocked_set.count({cell->row, cell->col}))
                                 r.error("scenario.grid_cell", cp,
                                         "cell " + c.dump() +
                                             " is blocked, so it is not a "
                                             "state and cannot carry a label");
                               else
                                 cells.push_back(*cell);
                             }
                           });
                labels.emplace_back(item.key(), cells);
              }
            }}}))
    return std::nullopt;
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

// The environment, and in `names` its state ids (also when only the edges
// are wrong, so that references to states can still be checked).
std::optional<Environment> read_environment(Reader& r, const Json& j,
                                            const std::string& path,
                                            NameSet& names,
                                            std::string& lomap_file) {
  const Json *states = nullptr, *edges = nullptr, *lomap = nullptr,
             *grid = nullptr;
  auto keep = [](const Json*& target) {
    return [&target](const Json& v, const std::string&) { target = &v; };
  };
  size_t before = r.count();
  if (!read_object(r, j, path,
                   {{"states", false, keep(states)},
                    {"edges", false, keep(edges)},
                    {"lomap", false, keep(lomap)},
                    {"grid", false, keep(grid)}}))
    return std::nullopt;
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

struct RobotEntry {
  int cls = -1;
  int start = -1;
  int count = 1;
};

struct Document {
  Scenario s;
  bool env_ok = false;  // s.env holds the valid environment
  NameSet states, resources, classes;
  std::string_view text;  // the file's text ("" when built in code)
};

void read_resources(Reader& r, Document& d, const Json& j,
                    const std::string& path) {
  UniqueNames unique("resource");
  d.resources.known = true;
  read_array(r, j, path, [&](const Json& item, const std::string& p) {
    Resource res;
    std::optional<std::string> name;
    bool fresh = false;
    read_object(r, item, p,
                {{"name", true,
                  [&](const Json& v, const std::string& vp) {
                    name = read_name(r, v, vp);
                    fresh = name && unique.add(r, *name, vp);
                  }},
                 {"divisible", true, [&](const Json& v, const std::string& vp) {
                    res.divisible = read_bool(r, v, vp).value_or(true);
                  }}});
    if (!name) d.resources.known = false;
    if (!fresh) return;
    res.name = *name;
    d.s.resources.push_back(res);
    d.resources.add(res.name);
  });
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
    RobotClass g;
    g.sensor.sigma.assign(H, 0.0);
    std::optional<std::string> name;
    bool fresh = false;
    read_object(
        r, item, p,
        {{"name", true,
          [&](const Json& v, const std::string& vp) {
            name = read_name(r, v, vp);
            fresh = name && unique.add(r, *name, vp);
          }},
         {"capabilities", true,
          [&](const Json& v, const std::string& vp) {
            g.capabilities = read_name_list(r, v, vp, "capability");
          }},
         {"capacity", true,
          [&](const Json& v, const std::string& vp) {
            if (v.is_number()) {
              g.capacity.total = read_number(r, v, vp, {0}).value_or(0);
            } else if (auto per =
                           read_per_resource(r, v, vp, d.resources, 0, {0})) {
              g.capacity.uniform = false;
              g.capacity.per_resource = *per;
            }
          }},
         {"sensor", false, [&](const Json& v, const std::string& vp) {
            read_object(
                r, v, vp,
                {{"sigma", false,
                  [&](const Json& s, const std::string& sp) {
                    if (auto sigma =
                            read_per_resource(r, s, sp, d.resources, 0, {0}))
                      g.sensor.sigma = *sigma;
                  }},
                 {"radius", false, [&](const Json& s, const std::string& sp) {
                    g.sensor.radius = read_integer(r, s, sp, 0).value_or(0);
                  }}});
          }}});
    if (!name) d.classes.known = false;
    if (!fresh) return;
    g.name = *name;
    d.s.classes.push_back(g);
    d.classes.add(g.name);
  });
}

void read_robots(Reader& r, Document& d, const Json& j,
                 const std::string& path) {
  std::vector<RobotEntry> entries;
  read_array(r, j, path, [&](const Json& item, const std::string& p) {
    RobotEntry e;
    read_object(
        r, item, p,
        {{"class", true,
          [&](const Json& v, const std::string& vp) {
            e.cls = resolve_json(r, v, vp, d.classes, "class");
          }},
         {"start", true,
          [&](const Json& v, const std::string& vp) {
            e.start = resolve_json(r, v, vp, d.states, "state");
            if (e.start >= 0 && d.env_ok && d.s.env.out_edges(e.start).empty())
              r.error("scenario.stuck_start", vp,
                      "state " + quote(d.states[e.start]) +
                          " has no outgoing edge (not even a self-loop), so a "
                          "robot cannot start there");
          }},
         {"count", false, [&](const Json& v, const std::string& vp) {
            e.count = read_integer(r, v, vp, 1, kMaxCount, "scenario.count",
                                   "an integer count")
                          .value_or(0);
          }}});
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
      if (*amount < 0) {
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

void read_belief(Reader& r, Document& d, const Json& j,
                 const std::string& path) {
  BeliefSettings& b = d.s.belief;
  read_object(
      r, j, path,
      {{"prior_mean", false,
        [&](const Json& v, const std::string& p) {
          b.prior_mean = read_number(r, v, p).value_or(b.prior_mean);
        }},
       {"prior_variance", false,
        [&](const Json& v, const std::string& p) {
          b.prior_variance =
              read_number(r, v, p, {0, kInf, true}).value_or(b.prior_variance);
        }},
       {"weights", false, [&](const Json& v, const std::string& p) {
          if (!v.is_object())
            return r.type_error(p, "an object {resource: weight}", v);
          if (auto w = read_per_resource(r, v, p, d.resources, 1, {0})) {
            b.weights = *w;
            bool positive = b.weights.empty();
            for (double x : b.weights) positive = positive || x > 0;
            if (!positive)
              r.error("scenario.range", p,
                      "expected at least one positive weight");
          }
        }}});
}

// A member that sets a number / an integer in a settings struct.
Field number_field(Reader& r, const char* key, double& target, Bound bound) {
  return {key, false,
          [&r, &target, bound](const Json& v, const std::string& p) {
            target = read_number(r, v, p, bound).value_or(target);
          }};
}
Field integer_field(Reader& r, const char* key, int& target, long long lo) {
  return {key, false, [&r, &target, lo](const Json& v, const std::string& p) {
            target = read_integer(r, v, p, lo).value_or(target);
          }};
}

void read_loop(Reader& r, LoopSettings& loop, const Json& j,
               const std::string& path) {
  read_object(
      r, j, path,
      {number_field(r, "alpha", loop.alpha, {0}),
       number_field(r, "decay", loop.decay, {0, 1}),
       integer_field(r, "max_iterations", loop.max_iterations, 1),
       integer_field(r, "patience", loop.patience, 1),
       number_field(r, "tolerance", loop.tolerance, {0}),
       {"seed", false,
        [&](const Json& v, const std::string& p) {
          if (v.is_number_unsigned())
            loop.seed = v.get<unsigned long long>();
          else if (auto s = read_integer(r, v, p, 0))
            loop.seed = static_cast<unsigned long long>(*s);
        }},
       number_field(r, "exploration_weight", loop.exploration_weight, {0}),
       // risk-aware stocks (issue 14): 0 <= ε < 0.5
       {"risk", false, [&](const Json& v, const std::string& p) {
          auto risk = read_number(r, v, p, {0, 0.5});
          if (risk && *risk >= 0.5)
            r.error("scenario.range", p,
                    "expected a risk level >= 0 and < 0.5, got 0.5");
          else if (risk)
            loop.risk = *risk;
        }}});
}

void read_solver(Reader& r, SolverSettings& solver, const Json& j,
                 const std::string& path) {
  read_object(
      r, j, path,
      {number_field(r, "time_limit_s", solver.time_limit_s, {0, kInf, true}),
       number_field(r, "mip_gap", solver.mip_gap, {0}),
       {"threads", false, [&](const Json& v, const std::string& p) {
          auto threads = read_integer(r, v, p, 1);
          if (threads && *threads > kMaxThreads)
            r.error("scenario.range", p,
                    "expected at most " + std::to_string(kMaxThreads) +
                        " threads, got " + std::to_string(*threads));
          else if (threads)
            solver.threads = *threads;
        }}});
}

// --- dynamics (issue 13 part 2) ---
// "dynamics": {"reset": bool, "production": {resource: {state: amount}},
// "process_variance": {resource: variance} or one number}.
void read_dynamics(Reader& r, Document& d, const Json& j,
                   const std::string& path) {
  DynamicsSettings& dyn = d.s.dynamics;
  std::string production_path;
  bool produces = false;
  read_object(
      r, j, path,
      {{"reset", false,
        [&](const Json& v, const std::string& p) {
          dyn.reset = read_bool(r, v, p).value_or(dyn.reset);
        }},
       {"production", false,
        [&](const Json& v, const std::string& p) {
          production_path = p;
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
              if (*amount < 0) {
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
                produces = produces || *amount > 0;
              }
            }
          }
        }},
       {"process_variance", false, [&](const Json& v, const std::string& p) {
          if (auto q = read_per_resource(r, v, p, d.resources, 0, {0}))
            dyn.process_variance = *q;
        }}});
  if (produces && dyn.reset)
    r.error("scenario.dynamics", production_path,
            "production needs \"reset\": false (with reset the truth starts "
            "afresh every iteration)");
}
// --- end dynamics ---

// Reads a whole scenario document; throws InputError with every diagnostic
// collected in `r` (including earlier ones) if there is any.
// ---- exchange states (issue 13) ---------------------------------------------
// "exchange": {"states": [...], "labels": [...]}: the designated states are
// the union of the states named and the states carrying a label named. An
// object that designates no state at all is an error (remove the key to
// allow exchanges everywhere).
void read_exchange(Reader& r, Document& d, const Json& j,
                   const std::string& path) {
  const bool env_known = d.env_ok && d.states.known;
  std::vector<char> designated(d.states.size(), 0);
  bool named_any = false;
  std::vector<std::string> labels;
  std::unordered_set<std::string> label_set;
  if (env_known) {
    labels = d.s.env.labels();
    label_set.insert(labels.begin(), labels.end());
  }
  const size_t problems_before = r.diagnostics().size();
  const bool ok = read_object(
      r, j, path,
      {{"states", false,
        [&](const Json& v, const std::string& p) {
          read_array(r, v, p, [&](const Json& item, const std::string& ip) {
            named_any = true;
            if (!env_known) return;
            int q = resolve_json(r, item, ip, d.states, "state");
            if (q >= 0) designated[q] = 1;
          });
        }},
       {"labels", false, [&](const Json& v, const std::string& p) {
          read_array(r, v, p, [&](const Json& item, const std::string& ip) {
            named_any = true;
            auto label = read_string(r, item, ip);
            if (!label || !env_known) return;
            if (!label_set.count(*label)) {
              r.error("scenario.unknown_label", ip,
                      "label " + quote(*label) + " is carried by no state" +
                          r.did_you_mean(*label, labels));
              return;
            }
            for (int q : d.s.env.states_with_label(*label)) designated[q] = 1;
          });
        }}});
  if (!ok) return;
  // (A misspelt key is reported as such, not as an empty object too.)
  if (!named_any && r.diagnostics().size() == problems_before) {
    r.error("scenario.exchange_empty", path,
            "the exchange key designates no state (give \"states\" or "
            "\"labels\", or leave the key out to allow exchanges at every "
            "state)");
    return;
  }
  if (!env_known) return;
  d.s.exchange_limited =
      std::find(designated.begin(), designated.end(), 0) != designated.end();
  d.s.exchange_states = std::move(designated);
}
// ---- end exchange states ----------------------------------------------------

Scenario read_document(Reader& r, const Json& doc, std::string_view text = {}) {
  Document d;
  d.text = text;
  d.s.file = r.file();
  d.s.name = std::filesystem::path(r.file()).stem().string();
  auto section =
      [&](void (*read)(Reader&, Document&, const Json&, const std::string&)) {
        return [&r, &d, read](const Json& v, const std::string& p) {
          read(r, d, v, p);
        };
      };
  read_object(
      r, doc, "",
      {{"$schema", false,
        [&](const Json& v, const std::string& p) { read_string(r, v, p); }},
       {"name", false,
        [&](const Json& v, const std::string& p) {
          d.s.name = read_string(r, v, p).value_or(d.s.name);
        }},
       {"description", false,
        [&](const Json& v, const std::string& p) {
          d.s.description = read_string(r, v, p).value_or("");
        }},
       {"environment", true,
        [&](const Json& v, const std::string& p) {
          if (auto env = read_environment(r, v, p, d.states, d.s.lomap_file)) {
            d.s.env = std::move(*env);
            d.env_ok = true;
          }
        }},
       {"resources", true,
        [&](const Json& v, const std::string& p) {
          read_resources(r, d, v, p);
          if (!fits_memory(r, p, "the truth of these resources at every state",
                           8.0 * d.s.resources.size() * d.states.size())) {
            d.resources.known = false;
            d.s.resources.clear();
          }
          d.s.truth = Eigen::MatrixXd::Zero(
              d.s.num_resources(), static_cast<Eigen::Index>(d.states.size()));
          d.s.belief.weights.assign(d.s.resources.size(), 1.0);
        }},
       {"classes", true, section(read_classes)},
       {"robots", true, section(read_robots)},
       {"truth", false, section(read_truth)},
       {"specification", true, section(read_specification)},
       {"belief", false, section(read_belief)},
       {"loop", false,
        [&](const Json& v, const std::string& p) {
          read_loop(r, d.s.loop, v, p);
        }},
       {"solver", false,
        [&](const Json& v, const std::string& p) {
          read_solver(r, d.s.solver, v, p);
        }},
       {"dynamics", false, section(read_dynamics)},
       {"exchange", false, section(read_exchange)}});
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
  for (const auto& e : env.edges())
    environment["edges"].push_back({{"from", env.state(e.from).id},
                                    {"to", env.state(e.to).id},
                                    {"weight", e.weight}});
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
