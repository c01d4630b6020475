#include "catlas/plan.hpp"

#include <climits>
#include <cmath>

#include "catlas/error.hpp"
#include "catlas/io.hpp"
#include "io/json_reader.hpp"

namespace catlas {

namespace {
namespace json_reader = detail::json_reader;
}  // namespace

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

using json_reader::Dialect;
using json_reader::Field;
using json_reader::index_path;
using json_reader::key_path;
using json_reader::Reader;
using OrderedJson = json_reader::Json;

// The field readers of a plan (plan wording: "expected E, found string").
void read_int(Reader& r, const OrderedJson& j, const std::string& path,
              int& out) {
  out = json_reader::read_integer(r, j, path, INT_MIN, INT_MAX).value_or(out);
}

void read_double(Reader& r, const OrderedJson& j, const std::string& path,
                 double& out) {
  if (!j.is_number()) return r.type_error(path, "a number", j);
  out = j.get<double>();
}

void read_text(Reader& r, const OrderedJson& j, const std::string& path,
               std::string& out) {
  out = json_reader::read_string(r, j, path).value_or(out);
}

// A state id in a timeline: empty ids would read as "on an edge".
void read_state_id(Reader& r, const OrderedJson& j, const std::string& path,
                   std::string& out) {
  read_text(r, j, path, out);
  if (j.is_string() && out.empty())
    r.error("plan.value", path, "expected a non-empty state id");
}

void read_amounts(Reader& r, const OrderedJson& j, const std::string& path,
                  std::map<std::string, double>& out) {
  if (!j.is_object())
    return r.type_error(path, "an object of resource amounts", j);
  for (const auto& item : j.items()) {
    double a = 0;
    read_double(r, item.value(), key_path(path, item.key()), a);
    out[item.key()] = a;
  }
}

// A member that reads into `target` with `read`.
template <class T>
Field field(const char* key, bool required, T& target,
            void (*read)(Reader&, const OrderedJson&, const std::string&, T&),
            Reader& r) {
  return {key, required,
          [&r, &target, read](const OrderedJson& v, const std::string& p) {
            read(r, v, p, target);
          }};
}

PlanStep read_step(Reader& r, const OrderedJson& j, const std::string& path) {
  if (j.is_string()) {
    std::string q;
    read_state_id(r, j, path, q);
    return PlanStep::at(q);
  }
  if (!j.is_object()) {
    r.type_error(path, "a state id or {\"edge\": [from, to]}", j);
    return PlanStep::at("?");
  }
  const OrderedJson* edge = nullptr;
  json_reader::read_object(
      r, j, path,
      {{"edge", true,
        [&](const OrderedJson& v, const std::string&) { edge = &v; }}},
      "a timeline edge entry");
  if (!edge) return PlanStep::at("?");
  const OrderedJson& e = *edge;
  if (!e.is_array() || e.size() != 2) {
    r.error("plan.type", path + "/edge",
            std::string("expected [from, to] (an array of two state ids), "
                        "found ") +
                (e.is_array() ? "an array of " + std::to_string(e.size())
                              : std::string(e.type_name())));
    return PlanStep::at("?");
  }
  std::string from, to;
  read_state_id(r, e[0], path + "/edge/0", from);
  read_state_id(r, e[1], path + "/edge/1", to);
  return PlanStep::edge(from, to);
}

Carry read_carry(Reader& r, const OrderedJson& j, const std::string& path) {
  Carry c;
  json_reader::read_object(r, j, path,
                           {field("t", true, c.t, read_int, r),
                            field("from", true, c.from, read_text, r),
                            field("to", true, c.to, read_text, r),
                            field("amounts", true, c.amounts, read_amounts, r)},
                           "a carry entry");
  return c;
}

RobotPlan read_robot(Reader& r, const OrderedJson& j, const std::string& path) {
  RobotPlan rp;
  json_reader::read_object(
      r, j, path,
      {field("id", true, rp.id, read_text, r),
       field("class", true, rp.cls, read_text, r),
       field("start", true, rp.start, read_text, r),
       {"timeline", true,
        [&](const OrderedJson& v, const std::string& p) {
          json_reader::read_array(
              r, v, p,
              [&](const OrderedJson& step, const std::string& sp) {
                rp.timeline.push_back(read_step(r, step, sp));
              },
              "a timeline");
        }},
       {"carry", false,
        [&](const OrderedJson& v, const std::string& p) {
          json_reader::read_array(
              r, v, p,
              [&](const OrderedJson& c, const std::string& cp) {
                rp.carry.push_back(read_carry(r, c, cp));
              },
              "a list of carry entries");
        }},
       {"failed", false,
        [&](const OrderedJson& v, const std::string& p) {
          int t = 0;
          read_int(r, v, p, t);
          rp.failed = t;
        }}},
      "a robot");
  return rp;
}

Claim read_claim(Reader& r, const OrderedJson& j, const std::string& path) {
  Claim c;
  json_reader::read_object(r, j, path,
                           {field("task", true, c.task, read_int, r),
                            field("t", true, c.t, read_int, r),
                            field("credit", true, c.credit, read_double, r)},
                           "a claim");
  return c;
}

// An optional number: null leaves it unset.
Field optional_number(const char* key, std::optional<double>& target,
                      Reader& r) {
  return {key, false,
          [&r, &target](const OrderedJson& v, const std::string& p) {
            if (v.is_null()) return;
            double x = 0;
            read_double(r, v, p, x);
            target = x;
          }};
}

Plan read_plan(Reader& r, const OrderedJson& j) {
  Plan plan;
  json_reader::read_object(
      r, j, "",
      {field("horizon", true, plan.horizon, read_int, r),
       {"robots", true,
        [&](const OrderedJson& v, const std::string& p) {
          json_reader::read_array(
              r, v, p,
              [&](const OrderedJson& robot, const std::string& rp) {
                plan.robots.push_back(read_robot(r, robot, rp));
              },
              "a list of robots");
        }},
       field("status", false, plan.status, read_text, r),
       optional_number("satisfaction", plan.satisfaction, r),
       optional_number("exploration", plan.exploration, r),
       optional_number("objective", plan.objective, r),
       {"claims", false,
        [&](const OrderedJson& v, const std::string& p) {
          json_reader::read_array(
              r, v, p,
              [&](const OrderedJson& claim, const std::string& cp) {
                plan.claims.push_back(read_claim(r, claim, cp));
              },
              "a list of claims");
        }},
       {"stocks", false,
        [&](const OrderedJson& v, const std::string& p) {
          if (!v.is_object())
            return r.type_error(p, "an object resource -> state -> amount", v);
          for (const auto& item : v.items())
            read_amounts(r, item.value(), key_path(p, item.key()),
                         plan.stocks[item.key()]);
        }},
       {"statistics", false,
        [&](const OrderedJson& v, const std::string&) {
          plan.statistics = json(v);
        }}},
      "a plan");
  r.throw_if_any();
  plan.file = r.file();
  return plan;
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
    json robot = {{"id", rp.id},
                  {"class", rp.cls},
                  {"start", rp.start},
                  {"timeline", std::move(timeline)},
                  {"carry", std::move(carry)}};
    if (rp.failed) robot["failed"] = *rp.failed;
    robots.push_back(std::move(robot));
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
  Reader r(file, "plan", Dialect::kPlan);
  return read_plan(r, OrderedJson(j));
}

Plan load_plan(const std::string& path) {
  std::vector<Diagnostic> duplicates;
  const OrderedJson j = json_reader::parse_text(
      read_text_file(path), path, {"plan", "malformed JSON", false, true},
      duplicates);
  Reader r(path, "plan", Dialect::kPlan, std::move(duplicates));
  return read_plan(r, j);
}

void save_plan(const Plan& plan, const std::string& path) {
  write_text_file(path, to_json(plan).dump(2) + "\n");
}

}  // namespace catlas
