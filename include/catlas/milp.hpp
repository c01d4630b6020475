// A solver-agnostic MILP: named variables with bounds and types, ranged rows
// lo <= a·x <= hi, a linear objective with sense and constant offset.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "catlas/error.hpp"

namespace catlas {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

enum class VarType { kContinuous, kInteger, kBinary };
enum class Sense { kMinimize, kMaximize };

/// A column.
struct Variable {
  std::string name;
  VarType type = VarType::kContinuous;
  double lb = 0;
  double ub = kInf;
  double obj = 0;  ///< objective coefficient
  /// Branching priority of an integer column: columns with a priority >= 1
  /// are branched on before those without one, the lower first; 0: none. A
  /// hint: the CBC library backend follows it, the others may not.
  int priority = 0;
};

/// A ranged row lo <= Σ coef·x <= hi (lo = -inf or hi = +inf for one side).
struct Row {
  std::string name;
  double lo = -kInf;
  double hi = kInf;
  std::vector<int> index;    ///< column indices (no duplicates)
  std::vector<double> coef;  ///< matching coefficients
};

/// Linear term builder: duplicate columns are merged when added to a model.
struct LinExpr {
  std::vector<std::pair<int, double>> terms;
  LinExpr& add(int var, double coef) {
    if (coef != 0) terms.emplace_back(var, coef);
    return *this;
  }
};

/// The model. Names must be unique (checked by `validate_names`).
class MilpModel {
 public:
  int add_variable(std::string name, VarType type, double lb, double ub,
                   double obj = 0) {
    CATLAS_CHECK(lb <= ub, "variable " + name + " has lb > ub");
    if (type == VarType::kBinary) {
      lb = std::max(lb, 0.0);
      ub = std::min(ub, 1.0);
    }
    vars_.push_back(Variable{std::move(name), type, lb, ub, obj});
    return static_cast<int>(vars_.size()) - 1;
  }
  /// Room for this many columns and rows without reallocation (a hint).
  void reserve(int num_variables, int num_rows) {
    vars_.reserve(num_variables);
    rows_.reserve(num_rows);
  }
  /// Adds lo <= expr <= hi; merges duplicate columns, drops zero terms.
  int add_row(std::string name, const LinExpr& expr, double lo, double hi);

  void set_objective_coef(int var, double c) { vars_.at(var).obj = c; }
  void add_objective_coef(int var, double c) { vars_.at(var).obj += c; }
  void set_sense(Sense s) { sense_ = s; }
  void set_objective_offset(double o) { offset_ = o; }
  void set_type(int var, VarType t) { vars_.at(var).type = t; }
  /// Branch on `var` (an integer column) before the columns without a
  /// priority, the lower `priority` first (1 .. kMaxPriority; 0: none).
  void set_priority(int var, int priority) {
    CATLAS_CHECK(priority >= 0 && priority <= kMaxPriority,
                 "branching priority out of range");
    vars_.at(var).priority = priority;
  }
  /// True when some column has a branching priority.
  bool has_priorities() const;
  static constexpr int kMaxPriority = 999;
  void set_bounds(int var, double lb, double ub) {
    vars_.at(var).lb = lb;
    vars_.at(var).ub = ub;
  }

  int num_variables() const { return static_cast<int>(vars_.size()); }
  int num_rows() const { return static_cast<int>(rows_.size()); }
  int num_integer() const;
  const std::vector<Variable>& variables() const { return vars_; }
  const std::vector<Row>& rows() const { return rows_; }
  const Variable& variable(int j) const { return vars_.at(j); }
  Sense sense() const { return sense_; }
  double objective_offset() const { return offset_; }

  /// Objective value of an assignment (offset included).
  double objective_value(const std::vector<double>& x) const;
  /// Largest violation of bounds, rows and integrality by `x`.
  double max_violation(const std::vector<double>& x) const;
  /// Throws InternalError naming the first duplicate name.
  void validate_names() const;

 private:
  std::vector<Variable> vars_;
  std::vector<Row> rows_;
  Sense sense_ = Sense::kMaximize;
  double offset_ = 0;
};

/// Writes CPLEX LP format (maximize/minimize, ranged rows as two-sided
/// constraints, bounds, General/Binary sections).
void write_lp(const MilpModel& model, const std::string& path);
/// Writes free MPS. The sense is encoded with an OBJSENSE section (MAX/MIN);
/// every integer column has explicit bounds. The objective offset is written
/// as the RHS of the objective row (negated, per MPS convention).
void write_mps(const MilpModel& model, const std::string& path);

}  // namespace catlas
