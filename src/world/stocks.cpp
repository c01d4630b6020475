// Stocks and uncertainty maps given by the user.
#include "catlas/stocks.hpp"

#include <cmath>

#include "catlas/io.hpp"
#include "io/json_reader.hpp"

namespace catlas {
namespace {

namespace json_reader = detail::json_reader;

using json_reader::Dialect;
using json_reader::key_path;
using json_reader::Reader;
using Json = json_reader::Json;

const json_reader::TextFormat kStocksText{"stocks", "malformed JSON", false,
                                          true};
const json_reader::TextFormat kOmegaText{"omega", "malformed JSON", false,
                                         true};

// The ids of the states, for did-you-mean (made when first needed).
class StateNames {
 public:
  explicit StateNames(const Scenario& sc) : sc_(sc) {}
  const std::vector<std::string>& get() {
    if (names_.empty())
      for (const State& s : sc_.env.states()) names_.push_back(s.id);
    return names_;
  }

 private:
  const Scenario& sc_;
  std::vector<std::string> names_;
};

// Index of state `id`, or -1 after "<kind>.unknown_state".
int find_state(Reader& r, const Scenario& sc, StateNames& names,
               const std::string& id, const std::string& path) {
  const int q = sc.env.find_state(id);
  if (q < 0)
    r.error(r.kind() + ".unknown_state", path,
            "unknown state " + json_reader::quote(Dialect::kStocks, id) +
                r.did_you_mean(id, names.get()));
  return q;
}

Eigen::MatrixXd read_stocks(Reader& r, const Scenario& sc, const Json& j) {
  Eigen::MatrixXd out =
      Eigen::MatrixXd::Zero(sc.num_resources(), sc.env.num_states());
  if (!j.is_object()) {
    r.error("stocks.type", "",
            "expected an object {resource: {state: amount}}");
    r.throw_if_any();
  }
  std::vector<std::string> resources;
  for (const Resource& h : sc.resources) resources.push_back(h.name);
  StateNames states(sc);
  for (const auto& [res, by_state] : j.items()) {
    const std::string rpath = key_path("", res);
    const int h = sc.find_resource(res);
    if (h < 0) {
      r.error("stocks.unknown_resource", rpath,
              "unknown resource " + json_reader::quote(Dialect::kStocks, res) +
                  r.did_you_mean(res, resources));
      continue;
    }
    if (!by_state.is_object()) {
      r.error("stocks.type", rpath, "expected an object {state: amount}");
      continue;
    }
    for (const auto& [state, amount] : by_state.items()) {
      const std::string path = key_path(rpath, state);
      const int q = find_state(r, sc, states, state, path);
      if (q < 0) continue;
      if (!amount.is_number()) {
        r.error("stocks.type", path, "expected a number");
      } else if (amount.get<double>() < 0) {
        r.error("stocks.negative", path, "expected an amount >= 0");
      } else if (!json_reader::check_magnitude(r, amount, path)) {
        continue;
      } else if (!sc.resources[h].divisible &&
                 amount.get<double>() != std::floor(amount.get<double>())) {
        r.error("stocks.fractional", path,
                "expected an integer amount: \"" + res + "\" is indivisible");
      } else {
        out(h, q) = amount.get<double>();
      }
    }
  }
  r.throw_if_any();
  return out;
}

}  // namespace

Eigen::MatrixXd stocks_from_json(const Scenario& sc, const nlohmann::json& j,
                                 const std::string& file) {
  Reader r(file, "stocks", Dialect::kStocks);
  return read_stocks(r, sc, Json(j));
}

Eigen::MatrixXd load_stocks(const Scenario& sc, const std::string& path) {
  std::vector<Diagnostic> duplicates;
  const Json j = json_reader::parse_text(read_text_file(path), path,
                                         kStocksText, duplicates);
  Reader r(path, "stocks", Dialect::kStocks, std::move(duplicates));
  return read_stocks(r, sc, j);
}

namespace {

Eigen::VectorXd read_omega(Reader& r, const Scenario& sc, const Json& j) {
  if (!j.is_object()) {
    r.error("omega.type", "", "expected an object {state: weight}");
    r.throw_if_any();
  }
  Eigen::VectorXd omega = Eigen::VectorXd::Zero(sc.env.num_states());
  StateNames states(sc);
  for (const auto& [state, w] : j.items()) {
    const std::string p = key_path("", state);
    const int q = find_state(r, sc, states, state, p);
    if (q < 0) continue;
    if (!w.is_number() || w.get<double>() < 0)
      r.error("omega.type", p, "expected a weight >= 0");
    else if (json_reader::check_magnitude(r, w, p))
      omega(q) = w.get<double>();
  }
  r.throw_if_any();
  if (omega.sum() <= 0) {
    r.error("omega.zero", "", "expected at least one positive weight");
    r.throw_if_any();
  }
  return omega / omega.sum();
}

}  // namespace

Eigen::VectorXd omega_from_json(const Scenario& sc, const nlohmann::json& j,
                                const std::string& file) {
  Reader r(file, "omega", Dialect::kStocks);
  return read_omega(r, sc, Json(j));
}

Eigen::VectorXd load_omega(const Scenario& sc, const std::string& path) {
  std::vector<Diagnostic> duplicates;
  const Json j = json_reader::parse_text(read_text_file(path), path, kOmegaText,
                                         duplicates);
  Reader r(path, "omega", Dialect::kStocks, std::move(duplicates));
  return read_omega(r, sc, j);
}

nlohmann::json stocks_to_json(const Scenario& sc, const Eigen::MatrixXd& s) {
  nlohmann::json out = nlohmann::json::object();
  for (int h = 0; h < sc.num_resources(); ++h) {
    nlohmann::json by_state = nlohmann::json::object();
    for (int q = 0; q < sc.env.num_states(); ++q)
      if (s(h, q) != 0) by_state[sc.env.state(q).id] = s(h, q);
    out[sc.resources[h].name] = std::move(by_state);
  }
  return out;
}

nlohmann::json omega_to_json(const Scenario& sc, const Eigen::VectorXd& omega) {
  nlohmann::json out = nlohmann::json::object();
  for (int q = 0; q < sc.env.num_states(); ++q)
    if (omega(q) != 0) out[sc.env.state(q).id] = omega(q);
  return out;
}

Eigen::VectorXd uniform_omega(const Scenario& scenario) {
  const int Q = scenario.env.num_states();
  return Eigen::VectorXd::Constant(Q, Q > 0 ? 1.0 / Q : 0.0);
}

}  // namespace catlas
