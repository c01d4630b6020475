// Reader for LOMAP `Ts` transition systems in YAML.
#include "catlas/lomap.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "catlas/io.hpp"
#include "catlas/limits.hpp"

namespace catlas {
namespace {

SourceLocation location(const std::string& file, const YAML::Mark& mark) {
  // yaml-cpp marks are 0-based (-1 when unknown).
  return SourceLocation{file, mark.line >= 0 ? mark.line + 1 : 0,
                        mark.column >= 0 ? mark.column + 1 : 0, ""};
}

struct Reader {
  std::string file;
  std::vector<Diagnostic> diagnostics;
  // Entries (labels, shape points, edges) that may still be read: aliases
  // let a short file repeat a long list at every node, so the work is
  // bounded by the size of the text (kEntriesPerByte).
  long long entries_left = 0;
  bool out_of_entries = false;
  void error(std::string id, const YAML::Node& at, std::string message) {
    diagnostics.push_back(Diagnostic{
        std::move(id), location(file, at.Mark()), std::move(message), {}});
  }
  // Counts `n` entries; false (after one "lomap.aliases") when the budget is
  // spent.
  bool take(const YAML::Node& at, size_t n) {
    entries_left -= static_cast<long long>(n);
    if (entries_left >= 0) return true;
    if (!out_of_entries)
      error("lomap.aliases", at,
            "through its aliases (*name) the file repeats more entries than "
            "its size allows (" +
                std::to_string(kEntriesPerByte) +
                " per byte); write the lists out");
    out_of_entries = true;
    return false;
  }
  static constexpr long long kEntriesPerByte = 4;
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Text of a scalar node for messages.
std::string text_of(const YAML::Node& n) {
  if (n.IsScalar()) return quote(n.Scalar());
  if (n.IsNull()) return "null";
  return n.IsMap() ? "a mapping" : "a sequence";
}

// Member `key` of mapping `map`; reports "lomap.missing_key" if absent.
std::optional<YAML::Node> member(Reader& r, const YAML::Node& map,
                                 const std::string& key,
                                 const std::string& where) {
  YAML::Node n = map[key];
  if (n.IsDefined()) return n;
  r.error("lomap.missing_key", map, where + " has no " + quote(key));
  return std::nullopt;
}

std::optional<double> number(const YAML::Node& n) {
  double v = 0;
  if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::optional<Point> point(const YAML::Node& n) {
  if (!n.IsSequence() || n.size() != 2) return std::nullopt;
  auto x = number(n[0]), y = number(n[1]);
  if (!x || !y) return std::nullopt;
  return Point{*x, *y};
}

// "(col, row)" as written by LOMAP; also accepts "col, row".
std::optional<Point> parse_coordinate(const std::string& text) {
  std::string s;
  for (char ch : text)
    if (ch != '(' && ch != ')' && !std::isspace(static_cast<unsigned char>(ch)))
      s += ch;
  size_t comma = s.find(',');
  if (comma == std::string::npos || comma == 0 || comma + 1 == s.size())
    return std::nullopt;
  std::string a = s.substr(0, comma), b = s.substr(comma + 1);
  char *end_a = nullptr, *end_b = nullptr;
  double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  if (*end_a != '\0' || *end_b != '\0' || !std::isfinite(x) ||
      !std::isfinite(y))
    return std::nullopt;
  return Point{x, y};
}

State read_node(Reader& r, const std::string& id, const YAML::Node& attrs) {
  State s;
  s.id = id;
  if (attrs.IsNull()) return s;
  if (!attrs.IsMap()) {
    r.error("lomap.type", attrs,
            "node " + quote(id) + ": expected a mapping of attributes");
    return s;
  }
  if (YAML::Node prop = attrs["prop"]; prop.IsDefined() && !prop.IsNull()) {
    std::vector<YAML::Node> items;
    if ((prop.IsMap() || prop.IsSequence()) && !r.take(prop, prop.size()))
      return s;
    if (prop.IsMap())
      for (const auto& kv : prop) items.push_back(kv.first);
    else if (prop.IsSequence())
      for (const auto& item : prop) items.push_back(item);
    else
      r.error("lomap.prop", prop,
              "node " + quote(id) +
                  ": expected a set of labels (!!set {label: null})");
    std::unordered_set<std::string> seen;
    for (const auto& item : items) {
      if (!item.IsScalar() || item.Scalar().empty()) {
        r.error("lomap.prop", item,
                "node " + quote(id) + ": expected a label name, got " +
                    text_of(item));
      } else if (seen.insert(item.Scalar()).second) {
        s.labels.push_back(item.Scalar());
      }
    }
  }
  if (YAML::Node c = attrs["coordinate"]; c.IsDefined()) {
    s.xy = c.IsScalar() ? parse_coordinate(c.Scalar()) : point(c);
    if (!s.xy)
      r.error("lomap.coordinate", c,
              "node " + quote(id) +
                  ": expected a coordinate \"(column, row)\", got " +
                  text_of(c));
  }
  if (YAML::Node shape = attrs["shape"]; shape.IsDefined()) {
    if (shape.IsSequence() && !r.take(shape, shape.size())) return s;
    bool ok = shape.IsSequence();
    if (ok)
      for (const auto& p : shape) {
        auto pt = point(p);
        ok = ok && pt;
        if (pt) s.shape.push_back(*pt);
      }
    if (!ok)
      r.error("lomap.shape", shape,
              "node " + quote(id) + ": expected a polygon [[x, y], ...]");
  }
  return s;
}

// `<letters><digits>` ids sort by their number; returns (digits without
// leading zeros) or nullopt.
std::optional<std::string> numeric_suffix(const std::string& id) {
  size_t i = 0;
  while (i < id.size() && std::isalpha(static_cast<unsigned char>(id[i]))) ++i;
  if (i == 0 || i == id.size()) return std::nullopt;
  for (size_t k = i; k < id.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(id[k]))) return std::nullopt;
  size_t first = id.find_first_not_of('0', i);
  return first == std::string::npos ? "" : id.substr(first);
}

// Order in which states are numbered: by numeric suffix when every id has
// one (ties by id), else by id.
std::vector<int> state_order(const std::vector<State>& states) {
  std::vector<std::optional<std::string>> suffix;
  bool numeric = true;
  for (const auto& s : states) {
    suffix.push_back(numeric_suffix(s.id));
    numeric = numeric && suffix.back();
  }
  std::vector<int> order(states.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (numeric) {
      const std::string &x = *suffix[a], &y = *suffix[b];
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
    }
    return states[a].id < states[b].id;
  });
  return order;
}

// ---- travel uncertainty ------------------------------------------
std::string number_text(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", x);
  return buffer;
}

// A probability in [0, 1] ("lomap.probability" otherwise).
std::optional<double> probability(Reader& r, const YAML::Node& n,
                                  const std::string& what) {
  auto v = number(n);
  if (!v || *v < 0 || *v > 1) {
    r.error("lomap.probability", n,
            what + ": expected a probability in [0, 1], got " + text_of(n));
    return std::nullopt;
  }
  return v;
}

// [{steps: s, p: p}, ...]: at least one outcome, distinct integer steps in
// 1..kMaxEdgeWeight, probabilities in [0, 1] summing to 1; sorted by steps.
std::optional<std::vector<DurationOutcome>> durations(Reader& r,
                                                      const YAML::Node& n,
                                                      const std::string& key) {
  if (!n.IsSequence() || n.size() == 0) {
    r.error("lomap.durations", n,
            "'" + key + "': expected a list of {steps: S, p: P}");
    return std::nullopt;
  }
  if (!r.take(n, n.size())) return std::nullopt;
  std::vector<DurationOutcome> out;
  bool ok = true;
  for (const auto& item : n) {
    YAML::Node steps = item.IsMap() ? item["steps"] : YAML::Node();
    YAML::Node p = item.IsMap() ? item["p"] : YAML::Node();
    if (!item.IsMap() || item.size() != 2 || !steps.IsDefined() ||
        !p.IsDefined()) {
      r.error("lomap.durations", item,
              "'" + key + "': expected {steps: S, p: P}, got " + text_of(item));
      ok = false;
      continue;
    }
    auto s = number(steps);
    if (!s || *s != std::floor(*s) || *s < 1 || *s > kMaxEdgeWeight) {
      r.error("lomap.durations", steps,
              "'" + key + "': expected an integer number of steps in 1.." +
                  std::to_string(kMaxEdgeWeight) + ", got " + text_of(steps));
      ok = false;
      continue;
    }
    auto q = probability(r, p, "'" + key + "'");
    if (!q) {
      ok = false;
      continue;
    }
    for (const DurationOutcome& o : out)
      if (o.steps == static_cast<int>(*s)) {
        r.error("lomap.durations", steps,
                "'" + key + "': the duration " + steps.Scalar() +
                    " is given twice");
        ok = false;
      }
    out.push_back(DurationOutcome{static_cast<int>(*s), *q});
  }
  if (!ok) return std::nullopt;
  double sum = 0;
  for (const DurationOutcome& o : out) sum += o.p;
  if (!(std::abs(sum - 1) <= kProbabilityTol)) {
    r.error("lomap.distribution", n,
            "'" + key + "': the probabilities sum to " + number_text(sum) +
                ", expected 1");
    return std::nullopt;
  }
  std::sort(out.begin(), out.end(),
            [](const DurationOutcome& a, const DurationOutcome& b) {
              return a.steps < b.steps;
            });
  return out;
}

// The travel attributes of an edge (durations, true_durations, blocked);
// nullopt after a problem.
std::optional<EdgeTravel> edge_travel(Reader& r, const YAML::Node& attrs) {
  EdgeTravel t;
  bool ok = true;
  if (YAML::Node d = attrs["durations"]; d.IsDefined()) {
    auto v = durations(r, d, "durations");
    ok = ok && v;
    if (v) t.durations = *v;
  }
  if (YAML::Node d = attrs["true_durations"]; d.IsDefined()) {
    auto v = durations(r, d, "true_durations");
    ok = ok && v;
    if (v && t.durations.empty() && ok) {
      r.error("lomap.durations", d,
              "true_durations needs the edge's durations (their support)");
      ok = false;
    } else if (v && ok) {
      t.truth.assign(t.durations.size(), 0.0);
      for (const DurationOutcome& o : *v) {
        size_t i = 0;
        while (i < t.durations.size() && t.durations[i].steps != o.steps) ++i;
        if (i == t.durations.size()) {
          r.error("lomap.durations", d,
                  "the true duration " + std::to_string(o.steps) +
                      " is not among the edge's durations");
          ok = false;
          break;
        }
        t.truth[i] = o.p;
      }
    }
  }
  if (YAML::Node b = attrs["blocked"]; b.IsDefined()) {
    auto v = probability(r, b, "'blocked'");
    ok = ok && v;
    if (v) t.blocked = *v;
  }
  if (!ok) return std::nullopt;
  return t;
}

bool same_travel(const EdgeTravel& a, const EdgeTravel& b) {
  if (a.blocked != b.blocked || a.truth != b.truth ||
      a.durations.size() != b.durations.size())
    return false;
  for (size_t i = 0; i < a.durations.size(); ++i)
    if (a.durations[i].steps != b.durations[i].steps ||
        a.durations[i].p != b.durations[i].p)
      return false;
  return true;
}
// ---- end travel uncertainty -------------------------------------------------

std::optional<Environment> read_ts(Reader& r, const YAML::Node& root) {
  if (!root.IsMap()) {
    r.error("lomap.type", root,
            "expected a LOMAP Ts document (a mapping with 'graph')");
    return std::nullopt;
  }
  bool directed = true;
  if (YAML::Node d = root["directed"];
      d.IsDefined() && !YAML::convert<bool>::decode(d, directed))
    r.error("lomap.type", d, "expected 'directed' to be true or false");
  auto graph = member(r, root, "graph", "the document");
  if (!graph) return std::nullopt;
  if (!graph->IsMap()) {
    r.error("lomap.type", *graph,
            "expected 'graph' to be a mapping with 'nodes' and 'edges'");
    return std::nullopt;
  }
  auto nodes = member(r, *graph, "nodes", "'graph'");
  auto edges = member(r, *graph, "edges", "'graph'");
  if (nodes && !nodes->IsMap()) {
    r.error("lomap.type", *nodes,
            "expected 'nodes' to be a mapping {id: attributes}");
    nodes.reset();
  }
  if (edges && !edges->IsSequence()) {
    r.error("lomap.type", *edges,
            "expected 'edges' to be a list of [from, to, {weight: W}]");
    edges.reset();
  }
  if (!nodes || !edges) return std::nullopt;

  if (nodes->size() > static_cast<size_t>(input_limits().max_states)) {
    r.error("limit.states", *nodes,
            "the environment has " + std::to_string(nodes->size()) +
                " states, above the limit of " +
                std::to_string(input_limits().max_states) +
                " (raise it with --max-states)");
    return std::nullopt;
  }
  std::vector<State> states;
  std::unordered_map<std::string, int> file_index;
  for (const auto& kv : *nodes) {
    if (!kv.first.IsScalar() || kv.first.Scalar().empty()) {
      r.error("lomap.type", kv.first,
              "expected a node id, got " + text_of(kv.first));
      continue;
    }
    const std::string& id = kv.first.Scalar();
    if (!file_index.emplace(id, static_cast<int>(states.size())).second) {
      r.error("lomap.duplicate_node", kv.first,
              "node " + quote(id) + " is given twice");
      continue;
    }
    states.push_back(read_node(r, id, kv.second));
  }
  std::vector<int> order = state_order(states);
  std::vector<int> index(states.size());  // file position -> state index
  std::vector<State> sorted;
  for (int i : order) {
    index[i] = static_cast<int>(sorted.size());
    sorted.push_back(std::move(states[i]));
  }

  std::vector<Edge> out;
  std::vector<EdgeTravel> travel;  // by edge
  std::vector<YAML::Node> travel_at;
  // (from, to) -> (weight, line, edge index)
  std::map<std::pair<int, int>, std::tuple<int, int, int>> seen;
  auto add_edge = [&](int from, int to, int weight, const EdgeTravel& t,
                      const YAML::Node& at) {
    auto [it, fresh] =
        seen.emplace(std::make_pair(from, to),
                     std::make_tuple(weight, at.Mark().line + 1,
                                     static_cast<int>(out.size())));
    const auto [first_weight, first_line, first_index] = it->second;
    if (fresh) {
      out.push_back(Edge{from, to, weight});
      travel.push_back(t);
      travel_at.push_back(at);
    } else if (first_weight != weight) {
      r.error("lomap.duplicate_edge", at,
              "edge " + quote(sorted[from].id) + " -> " + quote(sorted[to].id) +
                  " is given again with weight " + std::to_string(weight) +
                  " (weight " + std::to_string(first_weight) + " at line " +
                  std::to_string(first_line) + ")");
    } else if (!same_travel(travel[first_index], t)) {
      r.error("lomap.duplicate_edge", at,
              "edge " + quote(sorted[from].id) + " -> " + quote(sorted[to].id) +
                  " is given again with other durations or blocked "
                  "probability (first at line " +
                  std::to_string(first_line) + ")");
    }  // identical repetitions are one edge (LOMAP graphs are not multigraphs)
  };
  if (!r.take(*edges, edges->size())) return std::nullopt;
  for (const auto& item : *edges) {
    if (!item.IsSequence() || item.size() < 2 || item.size() > 3) {
      r.error("lomap.edge", item, "expected an edge [from, to, {weight: W}]");
      continue;
    }
    int ends[2] = {-1, -1};
    for (int k = 0; k < 2; ++k) {
      const YAML::Node end = item[k];
      auto it =
          end.IsScalar() ? file_index.find(end.Scalar()) : file_index.end();
      if (it == file_index.end())
        r.error("lomap.unknown_node", end,
                "edge names unknown node " + text_of(end) +
                    " (not in graph.nodes)");
      else
        ends[k] = index[it->second];
    }
    int weight = 1;
    EdgeTravel edge_travel_of_item;
    if (item.size() == 3 && !item[2].IsNull()) {
      const YAML::Node attrs = item[2];
      YAML::Node w = attrs.IsMap() ? attrs["weight"] : YAML::Node();
      if (!attrs.IsMap()) {
        r.error("lomap.edge", attrs, "expected edge attributes {weight: W}");
        continue;
      }
      if (w.IsDefined()) {
        auto v = number(w);
        if (!v || *v != std::floor(*v) || *v < 1 ||
            *v > std::numeric_limits<int>::max()) {
          r.error("lomap.weight", w,
                  "expected an integer weight >= 1, got " + text_of(w));
          continue;
        }
        if (*v > kMaxEdgeWeight) {
          r.error("lomap.weight", w,
                  "an edge takes at most " + std::to_string(kMaxEdgeWeight) +
                      " time steps, got " + text_of(w));
          continue;
        }
        weight = static_cast<int>(*v);
      }
      auto t = edge_travel(r, attrs);
      if (!t) continue;
      edge_travel_of_item = *t;
    }
    if (ends[0] < 0 || ends[1] < 0) continue;
    if (ends[0] == ends[1] && weight != 1) {
      r.error("lomap.self_loop", item,
              "a self-loop (waiting at " + quote(sorted[ends[0]].id) +
                  ") must have weight 1, got " + std::to_string(weight));
      continue;
    }
    if (ends[0] == ends[1] && edge_travel_of_item.given()) {
      r.error("lomap.self_loop", item,
              "a self-loop (waiting at " + quote(sorted[ends[0]].id) +
                  ") has no duration distribution and is never blocked");
      continue;
    }
    add_edge(ends[0], ends[1], weight, edge_travel_of_item, item);
    if (!directed && ends[0] != ends[1])
      add_edge(ends[1], ends[0], weight, edge_travel_of_item, item);
  }
  if (!r.diagnostics.empty()) return std::nullopt;
  Environment env(std::move(sorted), std::move(out));
  // A robot that finds an edge closed waits at its start.
  for (int e = 0; e < env.num_edges(); ++e)
    if (travel[e].blocked > 0 && env.self_loop(env.edge(e).from) < 0)
      r.error("lomap.blocked", travel_at[e],
              "an edge that may be blocked must leave a state with a "
              "self-loop: a robot that finds it closed waits at " +
                  quote(env.state(env.edge(e).from).id));
  if (!r.diagnostics.empty()) return std::nullopt;
  env.set_travel(std::move(travel));
  return env;
}

}  // namespace

Environment parse_lomap(const std::string& text, const std::string& file) {
  Reader r{file, {}};
  r.entries_left =
      Reader::kEntriesPerByte * static_cast<long long>(text.size()) + 1000;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("lomap.yaml_syntax", location(file, e.mark),
                     "invalid YAML: " + e.msg);
  }
  std::optional<Environment> env;
  try {
    env = read_ts(r, root);
  } catch (const YAML::Exception& e) {  // defensive: a node of unexpected shape
    r.diagnostics.push_back(
        Diagnostic{"lomap.type", location(file, e.mark), e.msg, {}});
  }
  if (!r.diagnostics.empty()) throw InputError(std::move(r.diagnostics));
  return std::move(*env);
}

Environment load_lomap(const std::string& path) {
  return parse_lomap(read_text_file(path), path);
}

}  // namespace catlas
