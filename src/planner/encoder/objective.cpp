// Exploration and objective of the encoder (docs/formulation.md sections
// 7-8); builder.hpp states the math.
#include <string>

#include "planner/encoder/builder.hpp"

namespace catlas::detail {
namespace encoder {

void Builder::exploration() {
  const int Q = env_.num_states();
  enc_.exploration_columns_.assign(Q, kNoColumn);
  const double weight = enc_.options.exploration_weight * enc_.options.alpha;
  if (weight <= 0) return;
  for (int q = 0; q < Q; ++q) {
    if (enc_.omega(q) <= 0) continue;
    LinExpr expr;
    for (int g = 0; g < sc_.num_classes(); ++g) {
      if (robots_in_class_[g] == 0) continue;
      for (int q2 : states_within_hops(env_, q, sc_.classes[g].sensor.radius))
        for (int k = 0; k < K_; ++k) add_occupancy(expr, q2, g, k, -1.0);
    }
    if (expr.terms.empty()) continue;
    std::string name = "y[q=" + qid(q) + "]";
    int y = enc_.model.add_variable(name, VarType::kContinuous, 0, 1,
                                    weight * enc_.omega(q));
    expr.add(y, 1.0);
    enc_.model.add_row(name, expr, -kInf, 0);
    enc_.exploration_columns_[q] = y;
  }
}

void Builder::objective() {
  if (enc_.satisfaction.is_constant()) {
    enc_.model.set_objective_offset(enc_.satisfaction.constant);
  } else {
    enc_.model.add_objective_coef(enc_.satisfaction.var, 1.0);
  }
  const double lambda = enc_.options.travel_penalty;
  if (lambda > 0)
    for (int e = 0; e < env_.num_edges(); ++e) {
      const Edge& ed = env_.edge(e);
      if (ed.from == ed.to) continue;
      for (int g = 0; g < sc_.num_classes(); ++g)
        for (int k = 0; k <= K_; ++k) {
          int v = enc_.robot_flow(e, g, k);
          if (v != kNoColumn)
            enc_.model.add_objective_coef(v, -lambda * ed.weight);
        }
    }
}

}  // namespace encoder
}  // namespace catlas::detail
