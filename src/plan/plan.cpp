#include "catlas/plan.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>

#include "catlas/error.hpp"
#include "catlas/io.hpp"

namespace catlas {

using nlohmann::json;

namespace {

// Amounts with an integral value are written as JSON integers ("h1": 5), the
// others with nlohmann's shortest round-trip representation.
json amount_json(double a) {
  if (std::isfinite(a) && a == std::floor(a) && std::abs(a) < 9e15)
    return json(static_cast<long long>(a));
  return json(a);
}

json amounts_json(const std::map<std::string, double>& amounts) {
  json out = json::object();
  for (const auto& [name, a] : amounts) out[name] = amount_json(a);
  return out;
}

json step_json(const PlanStep& s) {
  if (!s.on_edge()) return json(s.state);
  return json{{"edge", json::array({s.from, s.to})}};
}

// JSON pointer reference token (RFC 6901 escaping).
std::string token(const std::string& key) { return json_pointer_key(key); }

std::string index_token(size_t i) { return "/" + std::to_string(i); }

const char* type_name(const json& j) { return j.type_name(); }

// Reads JSON values into plan fields, collecting every problem found.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  void error(std::string id, const std::string& path, std::string message) {
    SourceLocation where;
    where.file = file_;
    where.json_path = path;
    diagnostics_.push_back(
        Diagnostic{std::move(id), std::move(where), std::move(message), {}});
  }

  // Checks that `j` is an object with all `required` keys and no key outside
  // `required` and `optional`.
  bool object(const json& j, const std::string& path, const char* what,
              std::initializer_list<const char*> required,
              std::initializer_list<const char*> optional) {
    if (!j.is_object()) {
      error("plan.type", path,
            std::string("expected ") + what + " (a JSON object), found " +
                type_name(j));
      return false;
    }
    for (const char* key : required)
      if (!j.contains(key))
        error("plan.missing_key", path,
              std::string(what) + " lacks the required key \"" + key + "\"");
    for (const auto& item : j.items()) {
      bool known = false;
      for (const char* key : required) known = known || item.key() == key;
      for (const char* key : optional) known = known || item.key() == key;
      if (!known)
        error("plan.unknown_key", path + token(item.key()),
              std::string("unknown key \"") + item.key() + "\" in " + what +
                  " (expected one of " + key_list(required, optional) + ")");
    }
    return true;
  }

  bool array(const json& j, const std::string& path, const char* what) {
    if (j.is_array()) return true;
    error("plan.type", path,
          std::string("expected ") + what + " (a JSON array), found " +
              type_name(j));
    return false;
  }

  void integer(const json& j, const std::string& path, int& out) {
    if (j.is_number_integer()) {
      bool fits =
          j.is_number_unsigned()
              ? j.get<unsigned long long>() <=
                    static_cast<unsigned long long>(
                        std::numeric_limits<int>::max())
              : j.get<long long>() >= std::numeric_limits<int>::min() &&
                    j.get<long long>() <= std::numeric_limits<int>::max();
      if (fits) {
        out = j.get<int>();
        return;
      }
    }
    error("plan.type", path,
          std::string("expected an integer, found ") + describe(j));
  }

  void number(const json& j, const std::string& path, double& out) {
    if (j.is_number()) {
      out = j.get<double>();
      return;
    }
    error("plan.type", path,
          std::string("expected a number, found ") + describe(j));
  }

  void optional_number(const json& j, const std::string& path,
                       std::optional<double>& out) {
    if (j.is_null()) return;
    double v = 0;
    number(j, path, v);
    out = v;
  }

  void string(const json& j, const std::string& path, std::string& out) {
    if (j.is_string()) {
      out = j.get<std::string>();
      return;
    }
    error("plan.type", path,
          std::string("expected a string, found ") + describe(j));
  }

  // A state id in a timeline: empty ids would read as "on an edge".
  void state_id(const json& j, const std::string& path, std::string& out) {
    string(j, path, out);
    if (j.is_string() && out.empty())
      error("plan.value", path, "expected a non-empty state id");
  }

  void amounts(const json& j, const std::string& path,
               std::map<std::string, double>& out) {
    if (!j.is_object()) {
      error("plan.type", path,
            std::string("expected an object of resource amounts, found ") +
                type_name(j));
      return;
    }
    for (const auto& item : j.items()) {
      double a = 0;
      number(item.value(), path + token(item.key()), a);
      out[item.key()] = a;
    }
  }

  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  static std::string key_list(std::initializer_list<const char*> a,
                              std::initializer_list<const char*> b) {
    std::string out;
    for (auto list : {a, b})
      for (const char* key : list) {
        if (!out.empty()) out += ", ";
        out += key;
      }
    return out;
  }
  static std::string describe(const json& j) {
    if (j.is_number_float()) return "the number " + j.dump();
    if (j.is_number_integer()) return "the out-of-range integer " + j.dump();
    return type_name(j);
  }

  std::string file_;
  std::vector<Diagnostic> diagnostics_;
};

PlanStep read_step(Reader& r, const json& j, const std::string& path) {
  if (j.is_string()) {
    std::string q;
    r.state_id(j, path, q);
    return PlanStep::at(q);
  }
  if (!j.is_object()) {
    r.error("plan.type", path,
            std::string("expected a state id or {\"edge\": [from, to]}, "
                        "found ") +
                type_name(j));
    return PlanStep::at("?");
  }
  if (!r.object(j, path, "a timeline edge entry", {"edge"}, {}) ||
      !j.contains("edge"))
    return PlanStep::at("?");
  const json& e = j.at("edge");
  if (!e.is_array() || e.size() != 2) {
    r.error("plan.type", path + "/edge",
            std::string("expected [from, to] (an array of two state ids), "
                        "found ") +
                (e.is_array() ? "an array of " + std::to_string(e.size())
                              : std::string(type_name(e))));
    return PlanStep::at("?");
  }
  std::string from, to;
  r.state_id(e[0], path + "/edge/0", from);
  r.state_id(e[1], path + "/edge/1", to);
  return PlanStep::edge(from, to);
}

Carry read_carry(Reader& r, const json& j, const std::string& path) {
  Carry c;
  if (!r.object(j, path, "a carry entry", {"t", "from", "to", "amounts"}, {}))
    return c;
  if (j.contains("t")) r.integer(j.at("t"), path + "/t", c.t);
  if (j.contains("from")) r.string(j.at("from"), path + "/from", c.from);
  if (j.contains("to")) r.string(j.at("to"), path + "/to", c.to);
  if (j.contains("amounts"))
    r.amounts(j.at("amounts"), path + "/amounts", c.amounts);
  return c;
}

RobotPlan read_robot(Reader& r, const json& j, const std::string& path) {
  RobotPlan rp;
  if (!r.object(j, path, "a robot", {"id", "class", "start", "timeline"},
                {"carry"}))
    return rp;
  if (j.contains("id")) r.string(j.at("id"), path + "/id", rp.id);
  if (j.contains("class")) r.string(j.at("class"), path + "/class", rp.cls);
  if (j.contains("start")) r.string(j.at("start"), path + "/start", rp.start);
  if (j.contains("timeline") &&
      r.array(j.at("timeline"), path + "/timeline", "a timeline")) {
    const json& tl = j.at("timeline");
    for (size_t k = 0; k < tl.size(); ++k)
      rp.timeline.push_back(
          read_step(r, tl[k], path + "/timeline" + index_token(k)));
  }
  if (j.contains("carry") &&
      r.array(j.at("carry"), path + "/carry", "a list of carry entries")) {
    const json& cs = j.at("carry");
    for (size_t i = 0; i < cs.size(); ++i)
      rp.carry.push_back(
          read_carry(r, cs[i], path + "/carry" + index_token(i)));
  }
  return rp;
}

Claim read_claim(Reader& r, const json& j, const std::string& path) {
  Claim c;
  if (!r.object(j, path, "a claim", {"task", "t", "credit"}, {})) return c;
  if (j.contains("task")) r.integer(j.at("task"), path + "/task", c.task);
  if (j.contains("t")) r.integer(j.at("t"), path + "/t", c.t);
  if (j.contains("credit"))
    r.number(j.at("credit"), path + "/credit", c.credit);
  return c;
}

// 1-based line and column of the character at byte `offset` (0-based).
std::pair<int, int> line_column(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  int column = 1;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace

json to_json(const Plan& plan) {
  json j = json::object();
  j["horizon"] = plan.horizon;
  if (!plan.status.empty()) j["status"] = plan.status;
  if (plan.satisfaction) j["satisfaction"] = *plan.satisfaction;
  if (plan.exploration) j["exploration"] = *plan.exploration;
  if (plan.objective) j["objective"] = *plan.objective;
  json robots = json::array();
  for (const RobotPlan& rp : plan.robots) {
    json timeline = json::array();
    for (const PlanStep& s : rp.timeline) timeline.push_back(step_json(s));
    json carry = json::array();
    for (const Carry& c : rp.carry)
      carry.push_back({{"t", c.t},
                       {"from", c.from},
                       {"to", c.to},
                       {"amounts", amounts_json(c.amounts)}});
    robots.push_back({{"id", rp.id},
                      {"class", rp.cls},
                      {"start", rp.start},
                      {"timeline", std::move(timeline)},
                      {"carry", std::move(carry)}});
  }
  j["robots"] = std::move(robots);
  json claims = json::array();
  for (const Claim& c : plan.claims)
    claims.push_back({{"task", c.task}, {"t", c.t}, {"credit", c.credit}});
  j["claims"] = std::move(claims);
  json stocks = json::object();
  for (const auto& [h, by_state] : plan.stocks)
    stocks[h] = amounts_json(by_state);
  j["stocks"] = std::move(stocks);
  j["statistics"] = plan.statistics;
  return j;
}

Plan plan_from_json(const json& j, const std::string& file) {
  Reader r(file);
  Plan plan;
  if (r.object(j, "", "a plan", {"horizon", "robots"},
               {"status", "satisfaction", "exploration", "objective", "claims",
                "stocks", "statistics"})) {
    if (j.contains("horizon"))
      r.integer(j.at("horizon"), "/horizon", plan.horizon);
    if (j.contains("status")) r.string(j.at("status"), "/status", plan.status);
    if (j.contains("satisfaction"))
      r.optional_number(j.at("satisfaction"), "/satisfaction",
                        plan.satisfaction);
    if (j.contains("exploration"))
      r.optional_number(j.at("exploration"), "/exploration", plan.exploration);
    if (j.contains("objective"))
      r.optional_number(j.at("objective"), "/objective", plan.objective);
    if (j.contains("robots") &&
        r.array(j.at("robots"), "/robots", "a list of robots")) {
      const json& robots = j.at("robots");
      for (size_t i = 0; i < robots.size(); ++i)
        plan.robots.push_back(
            read_robot(r, robots[i], "/robots" + index_token(i)));
    }
    if (j.contains("claims") &&
        r.array(j.at("claims"), "/claims", "a list of claims")) {
      const json& claims = j.at("claims");
      for (size_t i = 0; i < claims.size(); ++i)
        plan.claims.push_back(
            read_claim(r, claims[i], "/claims" + index_token(i)));
    }
    if (j.contains("stocks")) {
      const json& stocks = j.at("stocks");
      if (!stocks.is_object()) {
        r.error("plan.type", "/stocks",
                std::string("expected an object resource -> state -> amount, "
                            "found ") +
                    type_name(stocks));
      } else {
        for (const auto& item : stocks.items())
          r.amounts(item.value(), "/stocks" + token(item.key()),
                    plan.stocks[item.key()]);
      }
    }
    if (j.contains("statistics")) plan.statistics = j.at("statistics");
  }
  if (!r.diagnostics().empty()) throw InputError(r.diagnostics());
  return plan;
}

Plan load_plan(const std::string& path) {
  const std::string text = read_text_file(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte counts the characters read, the offending one included.
    auto [line, column] = line_column(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string what = e.what();
    auto pos = what.find("syntax error");
    throw InputError("plan.json_syntax", SourceLocation{path, line, column, {}},
                     "malformed JSON: " +
                         (pos == std::string::npos ? what : what.substr(pos)));
  }
  return plan_from_json(j, path);
}

void save_plan(const Plan& plan, const std::string& path) {
  write_text_file(path, to_json(plan).dump(2) + "\n");
}

}  // namespace catlas
