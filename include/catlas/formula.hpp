// The CaTL language: an immutable std::variant AST, its parser, printer and
// horizon (docs/formulation.md sections 1, 2 and 6).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace catlas {

struct FormulaNode;
/// Shared, immutable handle to a formula node.
using Formula = std::shared_ptr<const FormulaNode>;

/// Closed integer interval [a, b], 0 <= a <= b.
struct Interval {
  int a = 0;
  int b = 0;
  bool operator==(const Interval& o) const { return a == o.a && b == o.b; }
};

/// The constant `true`.
struct TrueFormula {
  bool operator==(const TrueFormula&) const { return true; }
};

/// A task T(d, π, cp, rs): for d+1 steps from its start every state labelled
/// π hosts at least cp(c) robots with capability c, and at the start every
/// such state holds at least rs(h) of resource h.
struct Task {
  int duration = 0;                                       ///< d >= 0
  std::string label;                                      ///< π
  std::vector<std::pair<std::string, int>> capabilities;  ///< cp, in text order
  std::vector<std::pair<std::string, double>> resources;  ///< rs, in text order
  int id = 0;      ///< position among the formula's tasks in text order, from 0
  int line = 0;    ///< where the task starts in the formula text (1-based)
  int column = 0;  ///< (positions are not compared by ==)
  bool operator==(const Task& o) const {
    return duration == o.duration && label == o.label &&
           capabilities == o.capabilities && resources == o.resources &&
           id == o.id;
  }
};

/// n-ary conjunction (partial value: the mean of the operands).
struct And {
  std::vector<Formula> operands;
  bool operator==(const And& o) const;
};
/// n-ary disjunction (partial value: the max of the operands).
struct Or {
  std::vector<Formula> operands;
  bool operator==(const Or& o) const;
};
/// F[a,b] ψ (partial value: max over the window).
struct Eventually {
  Interval interval;
  Formula operand;
  bool operator==(const Eventually& o) const;
};
/// G[a,b] ψ (partial value: mean over the window).
struct Always {
  Interval interval;
  Formula operand;
  bool operator==(const Always& o) const;
};
/// ψ1 U[a,b] ψ2 (partial value: see docs/formulation.md section 6).
struct Until {
  Interval interval;
  Formula left;
  Formula right;
  bool operator==(const Until& o) const;
};

/// One node of the AST.
struct FormulaNode {
  std::variant<TrueFormula, Task, And, Or, Eventually, Always, Until> value;
  bool operator==(const FormulaNode& o) const { return value == o.value; }
};

/// Deep structural equality (null == null).
bool equal(const Formula& a, const Formula& b);

inline bool And::operator==(const And& o) const {
  if (operands.size() != o.operands.size()) return false;
  for (size_t i = 0; i < operands.size(); ++i)
    if (!equal(operands[i], o.operands[i])) return false;
  return true;
}
inline bool Or::operator==(const Or& o) const {
  if (operands.size() != o.operands.size()) return false;
  for (size_t i = 0; i < operands.size(); ++i)
    if (!equal(operands[i], o.operands[i])) return false;
  return true;
}
inline bool Eventually::operator==(const Eventually& o) const {
  return interval == o.interval && equal(operand, o.operand);
}
inline bool Always::operator==(const Always& o) const {
  return interval == o.interval && equal(operand, o.operand);
}
inline bool Until::operator==(const Until& o) const {
  return interval == o.interval && equal(left, o.left) && equal(right, o.right);
}
inline bool equal(const Formula& a, const Formula& b) {
  if (!a || !b) return !a && !b;
  return *a == *b;
}

/// Overloaded{lambdas...}: one visitor from several lambdas, for std::visit
/// and traverse.
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

/// False for every type: the last branch of an `if constexpr` chain over
/// the node kinds is `static_assert(kUnhandledNode<N>, ...)`, so that a new
/// kind of node makes the compiler list every visitor that must handle it.
template <class>
inline constexpr bool kUnhandledNode = false;

/// Calls f(child) for each direct operand of `node`, in text order: the
/// operands of ∧ and ∨, the operand of F and G, the left then the right
/// operand of U; none for `true` and tasks.
template <class F>
void for_each_child(const FormulaNode& node, F&& f) {
  std::visit(
      [&](const auto& n) {
        using N = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<N, And> || std::is_same_v<N, Or>) {
          for (const Formula& o : n.operands) f(o);
        } else if constexpr (std::is_same_v<N, Eventually> ||
                             std::is_same_v<N, Always>) {
          f(n.operand);
        } else if constexpr (std::is_same_v<N, Until>) {
          f(n.left);
          f(n.right);
        } else if constexpr (!std::is_same_v<N, TrueFormula> &&
                             !std::is_same_v<N, Task>) {
          static_assert(kUnhandledNode<N>,
                        "a formula node kind this visitor does not handle");
        }
      },
      node.value);
}

/// Visits every node of `formula` depth-first, a node before its operands
/// and operands in text order (so tasks come in text order, the order of
/// their ids in a parsed formula): calls std::visit(visitor, node.value), so
/// `visitor` takes every node kind (TrueFormula, Task, And, Or, Eventually,
/// Always, Until; a generic lambda or an Overloaded with a `const auto&`
/// fallback). If it returns bool, true means "do not descend into this
/// node's operands" (Spot's formula::traverse convention). A null formula
/// (or operand) is skipped.
template <class V>
void traverse(const Formula& formula, V&& visitor) {
  if (!formula) return;
  using R = decltype(std::visit(visitor, formula->value));
  if constexpr (std::is_same_v<R, bool>) {
    if (std::visit(visitor, formula->value)) return;
  } else {
    std::visit(visitor, formula->value);
  }
  for_each_child(*formula,
                 [&](const Formula& child) { traverse(child, visitor); });
}

/// Calls f(task) for every task of `formula` (const Task&), in text order.
template <class F>
void for_each_task(const Formula& formula, F&& f) {
  traverse(formula, [&](const auto& node) {
    if constexpr (std::is_same_v<std::decay_t<decltype(node)>, Task>) f(node);
  });
}

/// Small constructors for building formulas in code.
template <class T>
Formula make_formula(T node) {
  return std::make_shared<const FormulaNode>(FormulaNode{std::move(node)});
}

/// Parses CaTL text (grammar in docs/formula-grammar.md). Tasks are numbered in
/// text order. Throws InputError with id "formula.syntax" (or
/// "formula.interval", "formula.number", "formula.duplicate", "formula.depth")
/// at `source:line:col` with the source line and a caret.
Formula parse_formula(std::string_view text,
                      const std::string& source = "spec");

/// Prints a formula so that parse_formula(to_string(f)) is equal to f.
/// Parenthesises every nested binary/n-ary operand; amounts printed exactly.
std::string to_string(const Formula& f);

/// Horizon bound(φ) of docs/formulation.md section 2.
int bound(const Formula& f);

/// All tasks in id order.
std::vector<const Task*> tasks(const Formula& f);

/// The operands of a top-level ∧ or ∨ (one node with all of them, section
/// 6), or {f} for any other formula.
std::vector<Formula> top_level_operands(const Formula& f);

/// The task of an operand of the form F[a,b] T (its window in `window` if
/// given), or nullptr.
const Task* eventually_task(const Formula& f, Interval* window = nullptr);

}  // namespace catlas
