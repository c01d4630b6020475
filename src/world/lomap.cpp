// Reader for LOMAP `Ts` transition systems in YAML.
#include "catlas/lomap.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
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
  std::map<std::pair<int, int>, std::pair<int, int>> seen;  // -> (weight, line)
  auto add_edge = [&](int from, int to, int weight, const YAML::Node& at) {
    auto [it, fresh] = seen.emplace(std::make_pair(from, to),
                                    std::make_pair(weight, at.Mark().line + 1));
    if (fresh) {
      out.push_back(Edge{from, to, weight});
    } else if (it->second.first != weight) {
      r.error("lomap.duplicate_edge", at,
              "edge " + quote(sorted[from].id) + " -> " + quote(sorted[to].id) +
                  " is given again with weight " + std::to_string(weight) +
                  " (weight " + std::to_string(it->second.first) + " at line " +
                  std::to_string(it->second.second) + ")");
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
    }
    if (ends[0] < 0 || ends[1] < 0) continue;
    if (ends[0] == ends[1] && weight != 1) {
      r.error("lomap.self_loop", item,
              "a self-loop (waiting at " + quote(sorted[ends[0]].id) +
                  ") must have weight 1, got " + std::to_string(weight));
      continue;
    }
    add_edge(ends[0], ends[1], weight, item);
    if (!directed && ends[0] != ends[1])
      add_edge(ends[1], ends[0], weight, item);
  }
  if (!r.diagnostics.empty()) return std::nullopt;
  return Environment(std::move(sorted), std::move(out));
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
