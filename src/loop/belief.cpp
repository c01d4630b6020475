#include "catlas/belief.hpp"

#include <algorithm>
#include <cmath>

#include "catlas/error.hpp"
#include "catlas/tolerance.hpp"

namespace catlas {

namespace {

double resource_weight(const Scenario& scenario, int h) {
  const auto& w = scenario.belief.weights;
  if (w.empty()) return 1.0;
  CATLAS_CHECK(static_cast<int>(w.size()) == scenario.num_resources(),
               "belief weights do not match the resources");
  return w[h];
}

}  // namespace

Belief make_prior(const Scenario& scenario) {
  const int H = scenario.num_resources();
  const int Q = scenario.env.num_states();
  return Belief{
      Eigen::MatrixXd::Constant(H, Q, scenario.belief.prior_mean),
      Eigen::MatrixXd::Constant(H, Q, scenario.belief.prior_variance)};
}

void kalman_update(Belief& belief, int h, int q, double z, double sigma) {
  CATLAS_CHECK(
      h >= 0 && h < belief.mean.rows() && q >= 0 && q < belief.mean.cols(),
      "belief entry out of range");
  CATLAS_CHECK(sigma >= 0, "negative measurement noise");
  double& mu = belief.mean(h, q);
  double& p = belief.variance(h, q);
  CATLAS_CHECK(p >= 0, "negative variance");
  if (sigma == 0) {
    mu = z;
    p = 0;
    return;
  }
  const double gain = p / (p + sigma * sigma);
  mu += gain * (z - mu);
  p *= 1 - gain;
}

void predict(Belief& belief, const std::vector<double>& process_variance) {
  if (process_variance.empty()) return;
  CATLAS_CHECK(static_cast<Eigen::Index>(process_variance.size()) ==
                   belief.variance.rows(),
               "process variance does not match the resources");
  for (size_t h = 0; h < process_variance.size(); ++h) {
    const double q = process_variance[h];
    CATLAS_CHECK(std::isfinite(q) && q >= 0, "bad process variance");
    belief.variance.row(static_cast<Eigen::Index>(h)).array() += q;
  }
}

Eigen::VectorXd uncertainty_map(const Scenario& scenario,
                                const Belief& belief) {
  const int Q = static_cast<int>(belief.variance.cols());
  Eigen::VectorXd omega = Eigen::VectorXd::Zero(Q);
  for (int h = 0; h < belief.variance.rows(); ++h)
    omega += resource_weight(scenario, h) * belief.variance.row(h).transpose();
  const double total = omega.sum();
  if (total > 0) return omega / total;
  return Eigen::VectorXd::Constant(Q, Q > 0 ? 1.0 / Q : 0.0);
}

Eigen::MatrixXd planning_stocks(const Scenario& scenario,
                                const Belief& belief) {
  Eigen::MatrixXd stocks = belief.mean.cwiseMax(0.0);
  for (int h = 0; h < stocks.rows(); ++h) {
    if (scenario.resources.at(h).divisible) continue;
    for (int q = 0; q < stocks.cols(); ++q) {
      double x = stocks(h, q);
      stocks(h, q) = std::floor(x + feasibility_slack(x));
    }
  }
  return stocks;
}

std::map<std::string, double> estimation_error(const Scenario& scenario,
                                               const Belief& belief) {
  std::map<std::string, double> out;
  for (int h = 0; h < scenario.num_resources(); ++h) {
    double sum = 0;
    int count = 0;
    for (int q = 0; q < scenario.truth.cols(); ++q) {
      if (scenario.truth(h, q) <= 0) continue;
      sum += std::abs(scenario.truth(h, q) - belief.mean(h, q));
      ++count;
    }
    out[scenario.resources[h].name] = count > 0 ? sum / count : 0.0;
  }
  return out;
}

}  // namespace catlas
