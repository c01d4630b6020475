#include <catch2/catch.hpp>
#include <random>

#include "catlas/belief.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;

namespace {

// Three states a, b, c in a line; h1 divisible, rock indivisible.
// Truth: h1 = 6 at a, rock = 2 at c.
Scenario small_scenario() {
  return parse_scenario(R"json({
    "name": "belief-test",
    "environment": {
      "states": [{"id": "a", "labels": ["base"]}, {"id": "b", "labels": []},
                 {"id": "c", "labels": ["site"]}],
      "edges": [{"from": "a", "to": "a", "weight": 1},
                {"from": "a", "to": "b", "weight": 1},
                {"from": "b", "to": "c", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "rock", "divisible": false}],
    "classes": [{"name": "A", "capabilities": ["x"], "capacity": 10,
                 "sensor": {"sigma": {"h1": 1.5, "rock": 1.5}, "radius": 0}}],
    "robots": [{"class": "A", "start": "a", "count": 1}],
    "truth": {"h1": {"a": 6}, "rock": {"c": 2}},
    "specification": "F[0,2] T(1, site, {(x,1)}, {(h1,1)})"
  })json",
                        "<belief-test>");
}

}  // namespace

TEST_CASE("kalman update matches hand-computed values", "[belief]") {
  Belief b{Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Constant(1, 2, 3.0)};
  // K = 3 / (3 + 1.5^2) = 3 / 5.25 = 4/7.
  kalman_update(b, 0, 0, 10.0, 1.5);
  CHECK(b.mean(0, 0) == Approx(40.0 / 7.0));           // 5.714...
  CHECK(b.variance(0, 0) == Approx(3.0 * 3.0 / 7.0));  // 1.2857...
  CHECK(b.mean(0, 1) == 0.0);
  CHECK(b.variance(0, 1) == 3.0);

  // Second update with z = 4: P = 9/7, K = (9/7) / (9/7 + 9/4) = 4/11.
  kalman_update(b, 0, 0, 4.0, 1.5);
  const double k2 = 4.0 / 11.0;
  CHECK(b.mean(0, 0) == Approx(40.0 / 7.0 + k2 * (4.0 - 40.0 / 7.0)));
  CHECK(b.variance(0, 0) == Approx(9.0 / 7.0 * (1 - k2)));  // 9/11
  CHECK(b.variance(0, 0) == Approx(9.0 / 11.0));
}

TEST_CASE("kalman update with an exact measurement", "[belief]") {
  Belief b{Eigen::MatrixXd::Constant(1, 1, 2.0),
           Eigen::MatrixXd::Constant(1, 1, 3.0)};
  kalman_update(b, 0, 0, 7.5, 0.0);
  CHECK(b.mean(0, 0) == 7.5);
  CHECK(b.variance(0, 0) == 0.0);
  // P = 0 and σ = 0: the exact measurement still sets the mean.
  kalman_update(b, 0, 0, 8.0, 0.0);
  CHECK(b.mean(0, 0) == 8.0);
  CHECK(b.variance(0, 0) == 0.0);
  // P = 0, σ > 0: K = 0, nothing changes.
  kalman_update(b, 0, 0, 100.0, 2.0);
  CHECK(b.mean(0, 0) == 8.0);
  CHECK(b.variance(0, 0) == 0.0);
}

TEST_CASE("kalman update with a sigma whose square underflows", "[belief]") {
  const double sigma = 1e-200;  // σ² = 0 in double
  REQUIRE(sigma * sigma == 0.0);
  Belief b{Eigen::MatrixXd::Constant(1, 1, 2.0),
           Eigen::MatrixXd::Constant(1, 1, 3.0)};
  // P > 0: K = 1, as for σ = 0.
  kalman_update(b, 0, 0, 7.5, sigma);
  CHECK(b.mean(0, 0) == 7.5);
  CHECK(b.variance(0, 0) == 0.0);
  // P = 0: P/(P + σ²) was 0/0 and the belief NaN; the measurement is exact.
  kalman_update(b, 0, 0, 8.0, sigma);
  CHECK(b.mean(0, 0) == 8.0);
  CHECK(b.variance(0, 0) == 0.0);
  // The smallest σ whose square does not underflow is an ordinary update.
  const double small = 1e-150;
  Belief c{Eigen::MatrixXd::Constant(1, 1, 2.0),
           Eigen::MatrixXd::Constant(1, 1, 0.0)};
  kalman_update(c, 0, 0, 8.0, small);
  CHECK(c.mean(0, 0) == 2.0);  // P = 0, σ > 0: K = 0
}

TEST_CASE("variance never grows under random updates", "[belief]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> value(-5.0, 20.0);
  std::uniform_real_distribution<double> noise(0.0, 3.0);
  std::uniform_int_distribution<int> cell(0, 3);
  Belief b{Eigen::MatrixXd::Zero(2, 4), Eigen::MatrixXd::Constant(2, 4, 3.0)};
  for (int i = 0; i < 500; ++i) {
    const int h = cell(rng) % 2;
    const int q = cell(rng);
    const double before = b.variance(h, q);
    kalman_update(b, h, q, value(rng), i % 50 == 0 ? 0.0 : noise(rng));
    REQUIRE(b.variance(h, q) <= before);
    REQUIRE(b.variance(h, q) >= 0.0);
  }
}

TEST_CASE("prior and uncertainty map", "[belief]") {
  Scenario s = small_scenario();
  s.belief.prior_mean = 0.5;
  s.belief.prior_variance = 3.0;
  Belief b = make_prior(s);
  REQUIRE(b.mean.rows() == 2);
  REQUIRE(b.mean.cols() == 3);
  CHECK((b.mean.array() == 0.5).all());
  CHECK((b.variance.array() == 3.0).all());
  CHECK(uncertainty_total(b) == Approx(18.0));

  Eigen::VectorXd omega = uncertainty_map(s, b);
  REQUIRE(omega.size() == 3);
  for (int q = 0; q < 3; ++q) CHECK(omega(q) == Approx(1.0 / 3.0));

  // Observe h1 at a exactly: P[h1,a] = 0, so Ω ∝ (3, 6, 6).
  kalman_update(b, 0, 0, 6.0, 0.0);
  omega = uncertainty_map(s, b);
  CHECK(omega.sum() == Approx(1.0));
  CHECK(omega(0) == Approx(3.0 / 15.0));
  CHECK(omega(1) == Approx(6.0 / 15.0));
  CHECK(omega(2) == Approx(6.0 / 15.0));

  // Weights α = (2, 1): Ω ∝ (0 + 3, 6 + 3, 6 + 3) = (3, 9, 9).
  s.belief.weights = {2.0, 1.0};
  omega = uncertainty_map(s, b);
  CHECK(omega(0) == Approx(3.0 / 21.0));
  CHECK(omega(1) == Approx(9.0 / 21.0));
  CHECK(omega.sum() == Approx(1.0));

  // Nothing left to learn: uniform.
  b.variance.setZero();
  omega = uncertainty_map(s, b);
  for (int q = 0; q < 3; ++q) CHECK(omega(q) == Approx(1.0 / 3.0));
  CHECK(uncertainty_total(b) == 0.0);
}

TEST_CASE("planning stocks clamp negatives and floor indivisible amounts",
          "[belief]") {
  Scenario s = small_scenario();
  Belief b = make_prior(s);
  b.mean << -1.0, 2.7, 0.0,  //
      -0.2, 2.7, 3.9999999;
  Eigen::MatrixXd stocks = planning_stocks(s, b);
  CHECK(stocks(0, 0) == 0.0);
  CHECK(stocks(0, 1) == 2.7);  // divisible: kept
  CHECK(stocks(1, 0) == 0.0);
  CHECK(stocks(1, 1) == 2.0);  // indivisible: floored
  CHECK(stocks(1, 2) == 4.0);  // within 1e-6 of 4
}

TEST_CASE("estimation error over the states holding the resource", "[belief]") {
  Scenario s = small_scenario();
  Belief b = make_prior(s);
  // h1: truth 6 at a only; a mean of 100 at b does not count.
  b.mean(0, 0) = 4.0;
  b.mean(0, 1) = 100.0;
  // rock: truth 2 at c.
  b.mean(1, 2) = 3.5;
  auto error = estimation_error(s, b);
  CHECK(error.at("h1") == Approx(2.0));
  CHECK(error.at("rock") == Approx(1.5));

  s.truth.row(1).setZero();  // rock lies nowhere
  CHECK(estimation_error(s, b).at("rock") == 0.0);
}
