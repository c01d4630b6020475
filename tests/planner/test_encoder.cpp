// The encoding's column layout: every accessor (robot flows, stocks,
// resource flows, exploration, derivations) names the column the model
// calls by that name, and together they account for every column once.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "catlas/scenario.hpp"
#include "catlas/stocks.hpp"
#include "planner/encoder.hpp"

using namespace catlas;
using namespace catlas::detail;

namespace {

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Checks the layout of `enc` against the model's column names and counts
/// how often each column is claimed (each must be exactly once).
void check_layout(const Scenario& sc, const Encoding& enc) {
  const MilpModel& model = enc.model;
  const Environment& env = sc.env;
  const int K = sc.horizon;
  REQUIRE(enc.horizon() == K);
  REQUIRE(enc.num_states() == env.num_states());
  REQUIRE(enc.num_edges() == env.num_edges());
  REQUIRE(enc.num_classes() == sc.num_classes());
  REQUIRE(enc.num_resources() == sc.num_resources());
  std::vector<int> claimed(model.num_variables(), 0);
  auto claim = [&](int v) {
    REQUIRE(v >= 0);
    REQUIRE(v < model.num_variables());
    ++claimed[v];
  };
  auto name = [&](int v) { return model.variable(v).name; };
  const auto edge_name = [&](int e) {
    return env.state(env.edge(e).from).id + ">" + env.state(env.edge(e).to).id;
  };

  int robot_flows = 0;
  for (int e = 0; e < env.num_edges(); ++e)
    for (int g = 0; g < sc.num_classes(); ++g)
      for (int k = 0; k <= K; ++k) {
        const int v = enc.robot_flow(e, g, k);
        if (v == kNoColumn) continue;
        ++robot_flows;
        claim(v);
        CHECK(name(v) == "x[e=" + edge_name(e) + ",g=" + sc.classes[g].name +
                             ",k=" + std::to_string(k) + "]");
        CHECK(model.variable(v).type == VarType::kInteger);
      }
  int visited = 0;
  enc.for_each_robot_flow([&](int v) {
    ++visited;
    CHECK(starts_with(name(v), "x["));
  });
  CHECK(visited == robot_flows);
  CHECK(robot_flows > 0);

  int stocks = 0;
  for (int q = 0; q < env.num_states(); ++q)
    for (int h = 0; h < sc.num_resources(); ++h)
      for (int k = 0; k <= K; ++k) {
        const Value s = enc.stock(q, h, k);
        if (s.is_constant()) {
          CHECK(s.constant == (k == 0 ? enc.stocks(h, q) : 0.0));
          continue;
        }
        CHECK(k > 0);
        ++stocks;
        claim(s.var);
        CHECK(name(s.var) == "s[q=" + env.state(q).id +
                                 ",h=" + sc.resources[h].name +
                                 ",k=" + std::to_string(k) + "]");
      }
  visited = 0;
  enc.for_each_stock_column([&](int v) {
    ++visited;
    CHECK(starts_with(name(v), "s["));
  });
  CHECK(visited == stocks);

  for (const ResourceFlow& f : enc.resource_flows()) {
    claim(f.var);
    CHECK(name(f.var) ==
          "r[e=" + edge_name(f.edge) + ",h=" + sc.resources[f.resource].name +
              ",k=" + std::to_string(f.k) + (f.uniform_group ? ",U]" : ",P]"));
  }

  int observed = 0;
  for (int q = 0; q < env.num_states(); ++q) {
    const int y = enc.exploration_column(q);
    if (y == kNoColumn) continue;
    ++observed;
    claim(y);
    CHECK(name(y) == "y[q=" + env.state(q).id + "]");
  }
  visited = 0;
  enc.for_each_exploration_column([&](int) { ++visited; });
  CHECK(visited == observed);

  int claims = 0, predicates = 0;
  for (const Derivation& d : enc.derivations()) {
    const int v = column_of(d);
    claim(v);
    const std::string n = name(v);
    if (const auto* mean = std::get_if<MeanDerivation>(&d)) {
      CHECK(model.variable(v).type == VarType::kContinuous);
      CHECK_FALSE(mean->operands.empty());
    } else if (const auto* max = std::get_if<MaxDerivation>(&d)) {
      REQUIRE(max->beta.size() == max->operands.size());
      REQUIRE(max->u.size() == max->operands.size());
      for (size_t i = 0; i < max->beta.size(); ++i) {
        claim(max->beta[i]);
        claim(max->u[i]);
        CHECK(name(max->beta[i]) == "beta" + n + "#" + std::to_string(i));
        CHECK(name(max->u[i]) == "u" + n + "#" + std::to_string(i));
      }
    } else if (const auto* cap = std::get_if<CapabilityDerivation>(&d)) {
      ++predicates;
      CHECK(starts_with(n, "zeta_c["));
      CHECK(n.find(",n=" + std::to_string(cap->count) + ",") !=
            std::string::npos);
      CHECK(ends_with(n, ",t=" + std::to_string(cap->t) + "]"));
      CHECK_FALSE(cap->classes.empty());
    } else if (const auto* res = std::get_if<ResourceDerivation>(&d)) {
      ++predicates;
      CHECK(starts_with(n, "zeta_h["));
      CHECK(n.find(",h=" + sc.resources[res->resource].name + ",") !=
            std::string::npos);
      CHECK(ends_with(n, ",t=" + std::to_string(res->t) + "]"));
      CHECK(res->amount > 0);
    } else if (const auto* units = std::get_if<UnitsDerivation>(&d)) {
      CHECK(starts_with(n, "units["));
      CHECK(model.variable(v).type == VarType::kInteger);
      CHECK(units->amount > 0);
    } else {
      const auto& c = std::get<ClaimDerivation>(d);
      ++claims;
      CHECK(n == "z[task=" + std::to_string(c.task) +
                     ",t=" + std::to_string(c.t) + "]");
      CHECK_FALSE(c.region.empty());
    }
  }
  CHECK(predicates == enc.num_predicates);
  int typed_claims = 0;
  enc.for_each_derivation<ClaimDerivation>(
      [&](const ClaimDerivation&) { ++typed_claims; });
  CHECK(typed_claims == claims);

  for (int v = 0; v < model.num_variables(); ++v) {
    INFO("column " << v << " " << name(v));
    CHECK(claimed[v] == 1);
  }
}

Encoding encode_with(const Scenario& sc, double alpha) {
  EncoderOptions eo;
  eo.alpha = alpha;
  eo.exploration_weight = 1;
  return encode(sc, sc.truth, uniform_omega(sc), eo);
}

}  // namespace

TEST_CASE("step table has one cell per key, in (a, b, k) order", "[encoder]") {
  StepTable<int> table(2, 3, 4, -1);
  REQUIRE(table.cells().size() == 2u * 3u * 5u);
  int next = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k <= 4; ++k) table(a, b, k) = next++;
  for (int i = 0; i < next; ++i) CHECK(table.cells()[i] == i);
  const StepTable<int>& view = table;
  CHECK(view(1, 2, 4) == next - 1);
  CHECK(view(1, 0, 0) == 15);
}

TEST_CASE("encoder layout names every column of the case study once",
          "[encoder]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  const Encoding enc = encode_with(sc, 1);
  CHECK_FALSE(enc.resource_flows().empty());
  int observed = 0;
  enc.for_each_exploration_column([&](int) { ++observed; });
  CHECK(observed > 0);
  check_layout(sc, enc);
}

TEST_CASE("encoder layout names every column of every operator once",
          "[encoder]") {
  // tiny-carry (an indivisible and a divisible resource, a uniform-free
  // carrier and a scout) under a formula with ∨, G, U, F and a claim.
  const Scenario base = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                      "/examples/tiny-carry.json");
  const Scenario sc = make_scenario(
      base.name, base.env, base.resources, base.classes, base.robots,
      base.truth,
      "G[0,2] T(0, store, {(carry,1)}) || (T(0, depot, {(look,1)}) U[1,4] "
      "F[0,3] T(0, depot, {(look,1),(carry,1)}, {(box,2),(fuel,1)}))");
  for (double alpha : {0.0, 0.5}) {
    INFO("alpha " << alpha);
    const Encoding enc = encode_with(sc, alpha);
    bool has_max = false, has_mean = false, has_claim = false;
    for (const Derivation& d : enc.derivations()) {
      has_max = has_max || std::holds_alternative<MaxDerivation>(d);
      has_mean = has_mean || std::holds_alternative<MeanDerivation>(d);
      has_claim = has_claim || std::holds_alternative<ClaimDerivation>(d);
    }
    CHECK(has_max);
    CHECK(has_mean);
    CHECK(has_claim);
    check_layout(sc, enc);
  }
}
