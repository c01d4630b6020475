// The rows of the formula's two operators, mean and max, on any MilpModel:
// the round's encoding (builder.hpp) and the formula bound (bound.cpp) emit
// them alike (docs/formulation.md section 6, "Encoding").
//
// Users (besides operators.cpp, which defines it): planner (bound.cpp);
// planner/encoder (formula.cpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "catlas/milp.hpp"
#include "planner/encoder.hpp"

namespace catlas::detail {

/// What an operator emitted: its value, and whether that is a fresh column
/// (else a constant or one of the operands, returned as it is).
struct Emitted {
  Value value;
  bool fresh = false;
  double constant = 0;  ///< the mean's constant part c
};

/// z ≤ c + Σ w_i v_i, with c the weighted sum of the constant parts, as the
/// row `name`: z − Σ w_i v_i ≤ c with z a fresh column in [0, 1]. Constant c
/// when every part is constant; the part itself when it is the only one and
/// has weight 1.
Emitted emit_mean(MilpModel& model,
                  const std::vector<std::pair<Value, double>>& parts,
                  const std::string& name);

/// The columns a max emitted, by operand (the constant operand last).
struct MaxColumns {
  std::vector<Value> operands;
  std::vector<int> beta;
  std::vector<int> u;
};

/// z ≤ max_i v_i in hull form: z ≤ Σ u_i (row `name`), u_i ≤ v_i
/// (`u_le_v<name>#i`), u_i ≤ β_i (`u_le_beta<name>#i`), Σ β_i ≤ 1
/// (`pick<name>`), β binary, u ∈ [0, 1] (a constant operand b becomes one
/// operand with u ∈ [0, b]). Constant when an operand is 1 or all are
/// constant; the operand itself when it is the only column and no constant
/// is above 0. `columns` (optional) receives the operands, β and u.
Emitted emit_max(MilpModel& model, const std::vector<Value>& operands,
                 const std::string& name, MaxColumns* columns = nullptr);

}  // namespace catlas::detail
