// The MILP encoder of docs/formulation.md sections 3-8: the entry points and
// the builder's frame. The constraint families are built in
// src/planner/encoder/ (flows.cpp, formula.cpp, objective.cpp); builder.hpp
// states the math of each.
#include "planner/encoder.hpp"

#include <cstdio>
#include <utility>

#include "catlas/tolerance.hpp"
#include "planner/encoder/builder.hpp"

namespace catlas::detail {
namespace encoder {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

Builder::Builder(const Scenario& sc, const Eigen::MatrixXd& stocks,
                 const Eigen::VectorXd& omega, const EncoderOptions& options,
                 const Deadline& deadline)
    : sc_(sc), env_(sc.env), K_(sc.horizon), deadline_(deadline) {
  enc_.horizon_ = K_;
  enc_.num_states_ = env_.num_states();
  enc_.num_edges_ = env_.num_edges();
  enc_.num_classes_ = sc.num_classes();
  enc_.num_resources_ = sc.num_resources();
  enc_.stocks = stocks;
  enc_.omega = omega;
  enc_.options = options;
  CATLAS_CHECK(
      stocks.rows() == sc.num_resources() && stocks.cols() == env_.num_states(),
      "stocks must be H x Q");
  CATLAS_CHECK(omega.size() == env_.num_states(), "omega must have Q entries");
  robots_in_class_.assign(sc.num_classes(), 0);
  for (const Robot& r : sc.robots) ++robots_in_class_[r.cls];
}

Encoding Builder::build() {
  collect_instance_times(sc_.formula.get(), 0);
  check_deadline();
  robot_reachability();
  reserve_model();
  create_robot_flows();
  check_deadline();
  resource_reachability();
  create_resource_flows();
  create_load_slots();
  check_deadline();
  enc_.satisfaction = formula_value(sc_.formula.get(), 0);
  check_deadline();
  robot_flow_rows();
  resource_rows();
  load_slot_rows();
  check_deadline();
  whole_unit_claims();
  exploration();
  check_deadline();
  objective();
  enc_.model.set_sense(Sense::kMaximize);
  return std::move(enc_);
}

const std::string& Builder::edge_name(int e) {
  if (edge_names_.empty()) {
    edge_names_.reserve(env_.num_edges());
    for (const Edge& ed : env_.edges())
      edge_names_.push_back(cat(qid(ed.from), ">", qid(ed.to)));
  }
  return edge_names_[e];
}

}  // namespace encoder

Encoding encode(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                const Eigen::VectorXd& omega, const EncoderOptions& options,
                const Deadline& deadline) {
  return encoder::Builder(scenario, stocks, omega, options, deadline).build();
}

void fix_robot_flows(const Scenario& sc, const Encoding& enc,
                     const std::vector<double>& values, MilpModel& model) {
  CATLAS_CHECK(
      values.size() == static_cast<size_t>(enc.model.num_variables()) &&
          model.num_variables() >= enc.model.num_variables(),
      "fix_robot_flows: values or model do not fit the encoding");
  enc.for_each_robot_flow(
      [&](int v) { model.set_bounds(v, values[v], values[v]); });
  for (const ResourceFlow& f : enc.resource_flows()) {
    bool carried = false;
    for (int g = 0; g < enc.num_classes() && !carried; ++g) {
      const int v = enc.robot_flow(f.edge, g, f.k);
      carried = v != kNoColumn && values[v] > 0.5 &&
                sc.classes[g].capacity.uniform == f.uniform_group &&
                (f.cls < 0 || f.cls == g) &&
                effective_capacity(sc, g, f.resource) > kZeroTol;
    }
    if (!carried) model.set_bounds(f.var, 0, 0);
  }
  // A stock no open flow reaches or leaves and no claim can consume stays
  // what it was at 0 for the whole horizon.
  const int Q = enc.num_states(), H = enc.num_resources(), K = enc.horizon();
  std::vector<char> touched(Q * H, 0);
  for (const ResourceFlow& f : enc.resource_flows()) {
    if (model.variable(f.var).ub <= 0) continue;
    const Edge& ed = sc.env.edge(f.edge);
    touched[ed.from * H + f.resource] = touched[ed.to * H + f.resource] = 1;
  }
  enc.for_each_derivation<ClaimDerivation>([&](const ClaimDerivation& claim) {
    for (int q : claim.region)
      for (int h = 0; h < H; ++h) touched[q * H + h] = 1;
  });
  for (int q = 0; q < Q; ++q)
    for (int h = 0; h < H; ++h) {
      if (touched[q * H + h]) continue;
      for (int k = 1; k <= K; ++k) {
        const Value s = enc.stock(q, h, k);
        if (!s.is_constant())
          model.set_bounds(s.var, enc.stocks(h, q), enc.stocks(h, q));
      }
    }
}

}  // namespace catlas::detail
