#include <catch2/catch.hpp>

#include "catlas/tolerance.hpp"

using namespace catlas;

TEST_CASE("the feasibility slack is relative above 1, absolute below",
          "[tolerance]") {
  CHECK(feasibility_slack(0) == kFeasibilityTol);
  CHECK(feasibility_slack(0.5) == kFeasibilityTol);
  CHECK(feasibility_slack(-0.5) == kFeasibilityTol);
  CHECK(feasibility_slack(1000) == Approx(1000 * kFeasibilityTol));
  CHECK(feasibility_slack(-1000) == Approx(1000 * kFeasibilityTol));
}

TEST_CASE("the tolerances are ordered from ties to feasibility",
          "[tolerance]") {
  // A tie is finer than rounding noise, which is finer than solver noise,
  // which the feasibility checks absorb.
  STATIC_REQUIRE(0 < kTieTol);
  STATIC_REQUIRE(kTieTol < kZeroTol);
  STATIC_REQUIRE(kZeroTol < kSolverTol);
  STATIC_REQUIRE(kSolverTol < kFeasibilityTol);
  STATIC_REQUIRE(kFeasibilityTol == 1e-6);
}
