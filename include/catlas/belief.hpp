// The planner's belief about the resources: one scalar Kalman filter per
// (resource, state) and the uncertainty map Ω derived from its variances
// (docs/formulation.md sections 10 and 11).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "catlas/scenario.hpp"

namespace catlas {

/// Gaussian belief R̃[h, q] ~ N(mean[h, q], variance[h, q]), independent per
/// entry. Both matrices are H×Q: rows resources, columns states.
struct Belief {
  Eigen::MatrixXd mean;
  Eigen::MatrixXd variance;
  /// The travel belief (docs/formulation.md section 14,
  /// "Learning travel times"): by edge, the Dirichlet counts α_{e,i} over
  /// the support of its duration distribution (Environment::travel(e)
  /// .durations, same order); an edge without a distribution has none, and
  /// a scenario without any distribution an empty vector.
  std::vector<std::vector<double>> travel = {};
};

/// The prior: μ = scenario.belief.prior_mean and P = prior_variance for every
/// (resource, state); the travel counts α_{e,i} = n0·p_{e,i}, the scenario's
/// `durations` as n0 = scenario.belief.travel_prior_count pseudo-counts.
Belief make_prior(const Scenario& scenario);

// --- travel belief ---
/// One traversal of `edge` seen to take `steps`: α_{e,i} += 1 for the
/// support value s_i = steps (a value outside the support, or an edge
/// without a distribution, teaches nothing).
void observe_duration(Belief& belief, const Scenario& scenario, int edge,
                      int steps);

/// The posterior mean of each edge's duration distribution,
/// p̂_{e,i} = α_{e,i} / Σ_k α_{e,k} (a TravelLaw: by edge, over its support;
/// empty for an edge without a distribution).
std::vector<std::vector<double>> travel_mean(const Scenario& scenario,
                                             const Belief& belief);

/// The travel belief's error: the mean over the edges with a distribution
/// of the total variation distance ½ Σ_i |p̂_{e,i} − p_{e,i}| between the
/// posterior mean and the true law (true_durations, else durations); 0
/// without any distribution.
double travel_error(const Scenario& scenario, const Belief& belief);
// --- end travel belief ---

/// One scalar Kalman update of entry (h, q) with measurement `z` of standard
/// deviation `sigma` (no process noise): K = P/(P+σ²), μ += K(z − μ),
/// P *= (1 − K). An exact measurement (σ = 0, or σ so small that σ²
/// underflows to 0: below about 1.5e-154) sets μ = z and P = 0, also when P
/// is already 0 (the measurement wins: there is no K to compute).
/// With P = 0 and σ > 0, K = 0 and nothing changes. Preconditions
/// (checked): σ >= 0, P >= 0, (h, q) in range.
void kalman_update(Belief& belief, int h, int q, double z, double sigma);

/// The Kalman filter's predict step between two iterations (a random walk,
/// docs/formulation.md section 11): μ stays, P[h, q] += process_variance[h]
/// at every state q. An empty vector adds nothing. Preconditions (checked):
/// one finite entry >= 0 per resource, or none.
void predict(Belief& belief, const std::vector<double>& process_variance);

/// The uncertainty map Ω(q) = Σ_h α_h P[h,q] / Σ_q' Σ_h α_h P[h,q'], with
/// α_h = scenario.belief.weights[h] (1 for every h when the weights are
/// empty). When the denominator is 0 (nothing left to learn) Ω is uniform,
/// 1/|Q|. Σ_q Ω(q) = 1 whenever |Q| > 0.
Eigen::VectorXd uncertainty_map(const Scenario& scenario, const Belief& belief);

/// The stocks B[h, q] a plan may rely on: the mean clamped at 0, rounded down
/// to an integer for indivisible resources (an amount within 1e-6 of the
/// next integer counts as that integer).
Eigen::MatrixXd planning_stocks(const Scenario& scenario, const Belief& belief);

// --- risk-aware stocks ---
/// Φ⁻¹(p), the standard normal's p-quantile, for p in (0, 1) (checked):
/// Acklam's rational approximation refined by one Halley step on std::erfc,
/// accurate to about 1e-15 relative; below the smallest normal double
/// (p < 2.2e-308, down to the smallest subnormal 4.9e-324) the approximation
/// alone, accurate to about 2e-9 relative.
double normal_quantile(double p);

/// Whether `risk` is an allowed risk level ε: finite, 0 <= ε < 0.5.
inline bool valid_risk(double risk) { return risk >= 0 && risk < 0.5; }

/// The chance-constrained stocks: per (h, q), the amount the belief holds
/// with probability at least 1 − ε, max(0, μ − Φ⁻¹(1 − ε)·√P), rounded down
/// to an integer for indivisible resources (as planning_stocks). ε = 0 is
/// planning_stocks itself (the mean). Precondition (checked): valid_risk(ε).
Eigen::MatrixXd risk_stocks(const Scenario& scenario, const Belief& belief,
                            double risk);
// --- end risk-aware stocks ---

/// Per resource name: the mean of |R[h,q] − μ[h,q]| over the states where
/// the truth R[h,q] > 0 (0 when the resource lies nowhere).
std::map<std::string, double> estimation_error(const Scenario& scenario,
                                               const Belief& belief);

/// Σ_{h,q} P[h,q], the total variance left.
inline double uncertainty_total(const Belief& belief) {
  return belief.variance.sum();
}

}  // namespace catlas
