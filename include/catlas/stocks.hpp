// Stocks and uncertainty maps as files: the inputs of a planning round that
// do not come from the scenario itself.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "catlas/scenario.hpp"

namespace catlas {

/// Stocks from JSON `{"h1": {"q9": 10, ...}, ...}` (the scenario's `truth`
/// format; missing entries are 0). Throws InputError ("stocks.*") with the
/// JSON path on unknown names, non-numbers, negative or (for indivisible
/// resources) fractional amounts.
Eigen::MatrixXd stocks_from_json(const Scenario& scenario,
                                 const nlohmann::json& j,
                                 const std::string& file);
/// Reads a stocks file (see stocks_from_json).
Eigen::MatrixXd load_stocks(const Scenario& scenario, const std::string& path);
/// An uncertainty map from JSON `{"q1": 0.2, ...}` (missing states 0),
/// normalised to sum 1. Throws InputError ("omega.*", JSON path, in `file`) on
/// unknown states, negative weights or an all-zero map.
Eigen::VectorXd omega_from_json(const Scenario& scenario,
                                const nlohmann::json& j,
                                const std::string& file);
/// Reads an uncertainty map file (see omega_from_json).
Eigen::VectorXd load_omega(const Scenario& scenario, const std::string& path);

/// Stocks as JSON in the format stocks_from_json reads (zero entries left out;
/// amounts printed to full precision, so they read back exactly).
nlohmann::json stocks_to_json(const Scenario& scenario,
                              const Eigen::MatrixXd& stocks);
/// An uncertainty map as JSON `{state: weight}` (zero weights left out), the
/// format load_omega reads.
nlohmann::json omega_to_json(const Scenario& scenario,
                             const Eigen::VectorXd& omega);

/// Uniform Ω = 1/|Q|.
Eigen::VectorXd uniform_omega(const Scenario& scenario);

}  // namespace catlas
