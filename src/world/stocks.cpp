// Stocks and uncertainty maps given by the user.
#include "catlas/stocks.hpp"

#include <cmath>

#include "catlas/io.hpp"

namespace catlas {
namespace {

[[noreturn]] void fail(const std::string& id, const std::string& file,
                       const std::string& path, const std::string& message) {
  throw InputError(id, SourceLocation{file, 0, 0, path}, message);
}

}  // namespace

Eigen::MatrixXd stocks_from_json(const Scenario& sc, const nlohmann::json& j,
                                 const std::string& file) {
  Eigen::MatrixXd out =
      Eigen::MatrixXd::Zero(sc.num_resources(), sc.env.num_states());
  if (!j.is_object())
    fail("stocks.type", file, "",
         "expected an object {resource: {state: amount}}");
  std::vector<Diagnostic> problems;
  auto problem = [&](const std::string& id, const std::string& path,
                     const std::string& message) {
    problems.push_back(
        Diagnostic{id, SourceLocation{file, 0, 0, path}, message, {}});
  };
  for (const auto& [res, by_state] : j.items()) {
    const std::string rpath = json_pointer_key(res);
    int h = sc.find_resource(res);
    if (h < 0) {
      problem("stocks.unknown_resource", rpath,
              "unknown resource \"" + res + "\"");
      continue;
    }
    if (!by_state.is_object()) {
      problem("stocks.type", rpath, "expected an object {state: amount}");
      continue;
    }
    for (const auto& [state, amount] : by_state.items()) {
      const std::string path = rpath + json_pointer_key(state);
      int q = sc.env.find_state(state);
      if (q < 0) {
        problem("stocks.unknown_state", path,
                "unknown state \"" + state + "\"");
      } else if (!amount.is_number()) {
        problem("stocks.type", path, "expected a number");
      } else if (amount.get<double>() < 0 ||
                 !std::isfinite(amount.get<double>())) {
        problem("stocks.negative", path, "expected an amount >= 0");
      } else if (!sc.resources[h].divisible &&
                 amount.get<double>() != std::floor(amount.get<double>())) {
        problem("stocks.fractional", path,
                "expected an integer amount: \"" + res + "\" is indivisible");
      } else {
        out(h, q) = amount.get<double>();
      }
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return out;
}

Eigen::MatrixXd load_stocks(const Scenario& sc, const std::string& path) {
  return stocks_from_json(
      sc, parse_json_text(read_text_file(path), path, "stocks"), path);
}

Eigen::VectorXd omega_from_json(const Scenario& sc, const nlohmann::json& j,
                                const std::string& path) {
  if (!j.is_object())
    fail("omega.type", path, "", "expected an object {state: weight}");
  Eigen::VectorXd omega = Eigen::VectorXd::Zero(sc.env.num_states());
  std::vector<Diagnostic> problems;
  for (const auto& [state, w] : j.items()) {
    const std::string p = json_pointer_key(state);
    int q = sc.env.find_state(state);
    if (q < 0) {
      problems.push_back({"omega.unknown_state",
                          {path, 0, 0, p},
                          "unknown state \"" + state + "\"",
                          {}});
    } else if (!w.is_number() || w.get<double>() < 0 ||
               !std::isfinite(w.get<double>())) {
      problems.push_back(
          {"omega.type", {path, 0, 0, p}, "expected a weight >= 0", {}});
    } else {
      omega(q) = w.get<double>();
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  if (omega.sum() <= 0)
    fail("omega.zero", path, "", "expected at least one positive weight");
  return omega / omega.sum();
}

Eigen::VectorXd load_omega(const Scenario& sc, const std::string& path) {
  return omega_from_json(
      sc, parse_json_text(read_text_file(path), path, "omega"), path);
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
