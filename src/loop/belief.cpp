#include "catlas/belief.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
  Belief b{Eigen::MatrixXd::Constant(H, Q, scenario.belief.prior_mean),
           Eigen::MatrixXd::Constant(H, Q, scenario.belief.prior_variance)};
  // The travel belief: the model's p as pseudo-counts.
  const Environment& env = scenario.env;
  bool any = false;
  for (int e = 0; e < env.num_edges() && !any; ++e)
    any = !env.travel(e).durations.empty();
  if (any) {
    b.travel.resize(env.num_edges());
    for (int e = 0; e < env.num_edges(); ++e)
      for (const DurationOutcome& o : env.travel(e).durations)
        b.travel[e].push_back(scenario.belief.travel_prior_count * o.p);
  }
  return b;
}

// ---- travel belief -----------------------------------------------

void observe_duration(Belief& belief, const Scenario& sc, int edge, int steps) {
  if (belief.travel.empty()) return;
  CATLAS_CHECK(edge >= 0 && edge < static_cast<int>(belief.travel.size()),
               "travel belief: edge out of range");
  const auto& support = sc.env.travel(edge).durations;
  CATLAS_CHECK(belief.travel[edge].size() == support.size(),
               "travel belief does not match the edge's durations");
  for (size_t i = 0; i < support.size(); ++i)
    if (support[i].steps == steps) belief.travel[edge][i] += 1;
}

std::vector<std::vector<double>> travel_mean(const Scenario& sc,
                                             const Belief& belief) {
  std::vector<std::vector<double>> law(sc.env.num_edges());
  for (int e = 0; e < sc.env.num_edges(); ++e) {
    const auto& support = sc.env.travel(e).durations;
    if (support.empty()) continue;
    if (belief.travel.empty()) {  // no belief kept: the model
      for (const DurationOutcome& o : support) law[e].push_back(o.p);
      continue;
    }
    const std::vector<double>& counts = belief.travel.at(e);
    CATLAS_CHECK(counts.size() == support.size(),
                 "travel belief does not match the edge's durations");
    double total = 0;
    for (double c : counts) total += c;
    for (size_t i = 0; i < counts.size(); ++i)
      law[e].push_back(total > 0 ? counts[i] / total : support[i].p);
  }
  return law;
}

double travel_error(const Scenario& sc, const Belief& belief) {
  const auto mean = travel_mean(sc, belief);
  double sum = 0;
  int edges = 0;
  for (int e = 0; e < sc.env.num_edges(); ++e) {
    const EdgeTravel& t = sc.env.travel(e);
    if (t.durations.empty()) continue;
    const std::vector<double> truth = t.true_probabilities();
    double tv = 0;
    for (size_t i = 0; i < truth.size(); ++i)
      tv += std::abs(mean[e][i] - truth[i]);
    sum += tv / 2;
    ++edges;
  }
  return edges ? sum / edges : 0;
}
// ---- end travel belief ------------------------------------------------------

void kalman_update(Belief& belief, int h, int q, double z, double sigma) {
  CATLAS_CHECK(
      h >= 0 && h < belief.mean.rows() && q >= 0 && q < belief.mean.cols(),
      "belief entry out of range");
  CATLAS_CHECK(sigma >= 0, "negative measurement noise");
  double& mu = belief.mean(h, q);
  double& p = belief.variance(h, q);
  CATLAS_CHECK(p >= 0, "negative variance");
  // σ² = 0 also where σ > 0 but its square underflows (σ below about
  // 1.5e-154): the measurement is exact, as its limit (K → 1) is, and
  // P/(P + σ²) would be 0/0 at P = 0.
  const double noise_variance = sigma * sigma;
  if (noise_variance == 0) {
    mu = z;
    p = 0;
    return;
  }
  const double gain = p / (p + noise_variance);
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

// --- risk-aware stocks ---
double normal_quantile(double p) {
  CATLAS_CHECK(p > 0 && p < 1, "normal_quantile needs 0 < p < 1");
  // Acklam's rational approximation (relative error below 1.15e-9).
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                             -2.759285104469687e+02, 1.383577518672690e+02,
                             -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                             -1.556989798598866e+02, 6.680131188771972e+01,
                             -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                             -2.400758277161838e+00, -2.549732539343734e+00,
                             4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                             2.445134137142996e+00, 3.754408661907416e+00};
  const double low = 0.02425;
  double x;
  if (p < low) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) *
        q / (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // One Halley step on Φ(x) − p, Φ(x) = erfc(−x/√2)/2, where it is
  // well-defined: below the smallest normal double erfc holds too few digits
  // to refine with, and exp(x²/2) overflows from p ≈ 1e-309 down (x < −37.7).
  if (p < std::numeric_limits<double>::min()) return x;
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

Eigen::MatrixXd risk_stocks(const Scenario& scenario, const Belief& belief,
                            double risk) {
  CATLAS_CHECK(valid_risk(risk), "risk level outside [0, 0.5)");
  if (risk == 0) return planning_stocks(scenario, belief);
  // Φ⁻¹(1 − ε) = −Φ⁻¹(ε): 1 − ε would round to 1 below ε ≈ 1.1e-16.
  const double z = -normal_quantile(risk);
  Belief quantile = belief;
  quantile.mean = belief.mean - z * belief.variance.cwiseMax(0.0).cwiseSqrt();
  return planning_stocks(scenario, quantile);
}
// --- end risk-aware stocks ---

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
