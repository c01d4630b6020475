// The CaTL language: lexer, recursive-descent parser, printer and horizon.
// Grammar and precedence: docs/formula-grammar.md.
#include "catlas/formula.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstddef>
#include <system_error>
#include <type_traits>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"

namespace catlas {
namespace {

/// Deepest accepted nesting of operators in the AST (keeps every recursive
/// walk over formulas, here and in other modules, far from the stack limit).
constexpr int kMaxDepth = 1000;
/// Deepest accepted nesting while parsing (parentheses, F, G, U operands);
/// to_string adds at most one pair of parentheses per operator, so printed
/// formulas within kMaxDepth always parse again.
constexpr int kMaxRecursion = 2 * kMaxDepth;

enum class Tok {
  kIdent,
  kNumber,
  kLParen,
  kRParen,
  kLBrace,
  kRBrace,
  kLBracket,
  kRBracket,
  kComma,
  kAnd,
  kOr,
  kInvalid,  // a character that starts no token
  kEnd
};

struct Token {
  Tok kind = Tok::kEnd;
  std::string_view text;
  int line = 1;
  int column = 1;
};

bool is_ident_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool is_ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}
bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::string describe_char(char c) {
  if (std::isprint(static_cast<unsigned char>(c)))
    return std::string("'") + c + "'";
  static const char* kHex = "0123456789ABCDEF";
  unsigned char u = static_cast<unsigned char>(c);
  return std::string("byte 0x") + kHex[u >> 4] + kHex[u & 15];
}

template <class T>
bool holds(const Formula& f) {
  return std::holds_alternative<T>(f->value);
}

/// Splits the text into tokens, tracking 1-based line and column, and turns
/// positions into diagnostics (with the source line and a caret).
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source)
      : text_(text), source_(source) {}

  std::vector<Token> tokenize() {
    std::vector<Token> out;
    size_t i = 0;
    int line = 1;
    size_t line_start = 0;
    line_starts_.push_back(0);
    while (i < text_.size()) {
      char c = text_[i];
      int column = static_cast<int>(i - line_start) + 1;
      if (c == '\n') {
        ++i;
        ++line;
        line_start = i;
        line_starts_.push_back(i);
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      size_t start = i;
      Tok kind = Tok::kEnd;
      if (is_ident_start(c)) {
        kind = Tok::kIdent;
        while (i < text_.size() && is_ident_char(text_[i])) ++i;
      } else if (is_digit(c) ||
                 (c == '-' && i + 1 < text_.size() && is_digit(text_[i + 1]))) {
        // Greedy, so that "1x" or "1.2.3" is reported as one bad number.
        kind = Tok::kNumber;
        ++i;
        while (i < text_.size() &&
               (is_ident_char(text_[i]) || text_[i] == '.' ||
                ((text_[i] == '+' || text_[i] == '-') &&
                 (text_[i - 1] == 'e' || text_[i - 1] == 'E'))))
          ++i;
      } else if ((c == '&' || c == '|') && i + 1 < text_.size() &&
                 text_[i + 1] == c) {
        kind = c == '&' ? Tok::kAnd : Tok::kOr;
        i += 2;
      } else {
        switch (c) {
          case '(':
            kind = Tok::kLParen;
            break;
          case ')':
            kind = Tok::kRParen;
            break;
          case '{':
            kind = Tok::kLBrace;
            break;
          case '}':
            kind = Tok::kRBrace;
            break;
          case '[':
            kind = Tok::kLBracket;
            break;
          case ']':
            kind = Tok::kRBracket;
            break;
          case ',':
            kind = Tok::kComma;
            break;
          case '&':
            kind = Tok::kAnd;
            break;
          case '|':
            kind = Tok::kOr;
            break;
          default:
            kind = Tok::kInvalid;
        }
        ++i;
      }
      out.push_back({kind, text_.substr(start, i - start), line, column});
    }
    Token end;
    if (!out.empty()) {
      const Token& last = out.back();
      end.line = last.line;
      end.column = last.column + static_cast<int>(last.text.size());
    }
    out.push_back(end);
    return out;
  }

  Diagnostic diagnostic(int line, int column, std::string id,
                        std::string message) const {
    return Diagnostic{std::move(id), SourceLocation{source_, line, column, {}},
                      std::move(message), context(line, column)};
  }

 private:
  /// The source line, then a caret under `column` (tabs kept for alignment).
  std::string context(int line, int column) const {
    size_t start = line_starts_.at(line - 1);
    size_t end = text_.find('\n', start);
    std::string_view source_line = text_.substr(
        start,
        end == std::string_view::npos ? std::string_view::npos : end - start);
    if (!source_line.empty() && source_line.back() == '\r')
      source_line.remove_suffix(1);
    std::string caret;
    for (int k = 0; k + 1 < column; ++k)
      caret +=
          k < static_cast<int>(source_line.size()) && source_line[k] == '\t'
              ? '\t'
              : ' ';
    bool blank = std::all_of(
        source_line.begin(), source_line.end(),
        [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
    if (blank) return {};  // nothing to point at (empty formula)
    return std::string(source_line) + "\n" + caret + "^";
  }

  std::string_view text_;
  const std::string& source_;
  std::vector<size_t> line_starts_;
};

/// Recursive descent (precedence climbing for the infix operators) over the
/// token list. Syntax errors stop the parse;
/// value errors (bad numbers, empty intervals, duplicates) are collected and
/// reported together at the end.
class Parser {
 public:
  Parser(const Lexer& lexer, std::vector<Token> tokens)
      : lexer_(lexer), tokens_(std::move(tokens)) {}

  Formula parse() {
    if (peek().kind == Tok::kEnd)
      fail(peek(), "formula.syntax", "empty formula");
    Formula f = parse_binary(kOrLevel).formula;
    if (peek().kind == Tok::kInvalid) fail_invalid();
    if (peek().kind != Tok::kEnd)
      fail(peek(), "formula.syntax",
           "unexpected trailing input " + quote(peek()) +
               ", expected an operator or the end of the formula");
    if (!diagnostics_.empty()) throw InputError(std::move(diagnostics_));
    return f;
  }

 private:
  /// A parsed subformula, its horizon (wide, to detect overflow) and its
  /// operator nesting depth.
  struct Parsed {
    Formula formula;
    long long horizon = 0;
    int depth = 0;
  };

  /// Counts one level of parser recursion for as long as it lives.
  class Nesting {
   public:
    Nesting(Parser& parser, const Token& at) : parser_(parser) {
      if (++parser_.recursion_ > kMaxRecursion)
        parser_.fail_depth(at, kMaxRecursion,
                           "nested parentheses and operators");
    }
    ~Nesting() { --parser_.recursion_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Parser& parser_;
  };

  const Token& peek() const { return tokens_[pos_]; }
  const Token& next() {
    const Token& t = tokens_[pos_];
    if (t.kind != Tok::kEnd) ++pos_;
    return t;
  }
  bool at_keyword(std::string_view word) const {
    return peek().kind == Tok::kIdent && peek().text == word;
  }

  static std::string quote(const Token& t) {
    constexpr size_t kMaxShown = 32;
    if (t.text.size() <= kMaxShown) return "'" + std::string(t.text) + "'";
    return "'" + std::string(t.text.substr(0, kMaxShown)) + "...'";
  }

  Diagnostic diagnostic(const Token& at, std::string id,
                        std::string message) const {
    return lexer_.diagnostic(at.line, at.column, std::move(id),
                             std::move(message));
  }
  // The helpers below are kept out of line so that the recursive parse
  // functions have small stack frames (a few hundred bytes per nesting
  // level, even under AddressSanitizer).
  [[gnu::noinline]] void report(const Token& at, std::string id,
                                std::string message) {
    diagnostics_.push_back(diagnostic(at, std::move(id), std::move(message)));
  }
  [[noreturn, gnu::noinline]] void fail(const Token& at, std::string id,
                                        std::string message) {
    report(at, std::move(id), std::move(message));
    throw InputError(std::move(diagnostics_));
  }
  /// "expected X, found 'y'", "unexpected end of formula, expected X" or
  /// "unexpected character 'y'".
  [[noreturn, gnu::noinline]] void fail_expected(std::string_view expected) {
    std::string what(expected);
    if (peek().kind == Tok::kInvalid) fail_invalid();
    if (peek().kind == Tok::kEnd)
      fail(peek(), "formula.syntax",
           "unexpected end of formula, expected " + what);
    fail(peek(), "formula.syntax",
         "expected " + what + ", found " + quote(peek()));
  }
  [[noreturn, gnu::noinline]] void fail_invalid() {
    fail(peek(), "formula.syntax",
         "unexpected character " + describe_char(peek().text.front()));
  }
  [[noreturn, gnu::noinline]] void fail_depth(const Token& at, int limit,
                                              const char* what) {
    fail(at, "formula.depth",
         "formula nested too deeply (more than " + std::to_string(limit) + " " +
             what + ")");
  }
  [[noreturn, gnu::noinline]] void fail_horizon(const Token& at) {
    fail(at, "formula.interval",
         "the horizon of this formula exceeds " + std::to_string(INT_MAX));
  }
  const Token& expect(Tok kind, std::string_view what) {
    if (peek().kind != kind) fail_expected(what);
    return next();
  }

  /// Binding levels of the infix operators (higher binds tighter).
  enum Level { kOrLevel = 0, kAndLevel = 1, kUntilLevel = 2 };

  // Precedence climbing over prefix expressions: `||` < `&&` < `U`. Parses
  // operators of level >= min_level. `U` is right-associative; a chain of
  // `&&` (or of `||`) becomes one n-ary node.
  Parsed parse_binary(int min_level) {
    Parsed left = parse_unary();
    while (true) {
      if (at_keyword("U")) {
        left = parse_until(std::move(left));
      } else if (peek().kind == Tok::kAnd && min_level <= kAndLevel) {
        left = parse_chain(std::move(left), kUntilLevel);
      } else if (peek().kind == Tok::kOr && min_level <= kOrLevel) {
        left = parse_chain(std::move(left), kAndLevel);
      } else {
        return left;
      }
    }
  }

  // The rest of `left U[a,b] right`, right-associative.
  [[gnu::noinline]] Parsed parse_until(Parsed left) {
    const Token& u = next();
    Interval interval = parse_interval();
    Nesting nesting(*this, u);
    Parsed right = parse_binary(kUntilLevel);
    return node(u, Until{interval, left.formula, right.formula},
                interval.b + std::max(left.horizon, right.horizon),
                std::max(left.depth, right.depth));
  }

  // The rest of a chain `first op operand op operand ...` at the current
  // operator; operands bind at `operand_level`.
  [[gnu::noinline]] Parsed parse_chain(Parsed first, int operand_level) {
    const Token& at = peek();
    std::vector<Formula> operands{first.formula};
    long long horizon = first.horizon;
    int depth = first.depth;
    while (peek().kind == at.kind) {
      Nesting nesting(*this, next());
      Parsed p = parse_binary(operand_level);
      operands.push_back(p.formula);
      horizon = std::max(horizon, p.horizon);
      depth = std::max(depth, p.depth);
    }
    if (at.kind == Tok::kOr)
      return node(at, Or{std::move(operands)}, horizon, depth);
    return node(at, And{std::move(operands)}, horizon, depth);
  }

  // unary := ("F" | "G") interval unary | "(" formula ")" | "true" | task
  Parsed parse_unary() {
    if (at_keyword("F") || at_keyword("G")) return parse_prefix();
    if (peek().kind == Tok::kLParen) return parse_group();
    return parse_atom();
  }

  [[gnu::noinline]] Parsed parse_prefix() {
    const Token& op = next();
    Interval interval = parse_interval();
    Nesting nesting(*this, op);
    Parsed operand = parse_unary();
    long long horizon = interval.b + operand.horizon;
    if (op.text == "F")
      return node(op, Eventually{interval, operand.formula}, horizon,
                  operand.depth);
    return node(op, Always{interval, operand.formula}, horizon, operand.depth);
  }

  [[gnu::noinline]] Parsed parse_group() {
    Nesting nesting(*this, next());
    Parsed inner = parse_binary(kOrLevel);
    expect(Tok::kRParen, "')'");
    return inner;
  }

  [[gnu::noinline]] Parsed parse_atom() {
    if (at_keyword("T")) return parse_task();
    if (!at_keyword("true")) fail_expected("a formula");
    next();
    return {make_formula(TrueFormula{}), 0, 0};
  }

  // task := "T" "(" int "," ident "," caps [ "," resources ] ")"
  [[gnu::noinline]] Parsed parse_task() {
    const Token& t = next();
    Task task;
    task.id = task_count_++;
    task.line = t.line;
    task.column = t.column;
    expect(Tok::kLParen, "'(' after 'T'");
    task.duration = parse_integer("duration", "formula.number");
    expect(Tok::kComma, "',' after the task duration");
    task.label = std::string(expect(Tok::kIdent, "a label").text);
    expect(Tok::kComma, "',' after the task label");
    parse_set(task.capabilities, "capability", [&] {
      return parse_integer("capability count", "formula.number");
    });
    if (peek().kind == Tok::kComma) {
      next();
      parse_set(task.resources, "resource", [&] { return parse_amount(); });
    }
    expect(Tok::kRParen, "')' to close the task");
    long long horizon = task.duration;
    return {make_formula(std::move(task)), horizon, 0};
  }

  // set := "{" [ "(" ident "," value ")" { "," ... } ] "}"
  template <class Value, class ParseValue>
  void parse_set(std::vector<std::pair<std::string, Value>>& out,
                 const std::string& kind, ParseValue parse_value) {
    expect(Tok::kLBrace, "'{' to start the " + kind + " set");
    if (peek().kind == Tok::kRBrace) {
      next();
      return;
    }
    while (true) {
      expect(Tok::kLParen, "'(' to start a " + kind + " pair");
      const Token& name = expect(Tok::kIdent, "a " + kind + " name");
      bool duplicate = std::any_of(out.begin(), out.end(), [&](const auto& p) {
        return p.first == name.text;
      });
      if (duplicate)
        report(name, "formula.duplicate",
               kind + " " + quote(name) + " appears twice in this task");
      expect(Tok::kComma, "',' after the " + kind + " name");
      Value value = parse_value();
      expect(Tok::kRParen, "')' to close the " + kind + " pair");
      out.emplace_back(std::string(name.text), value);
      if (peek().kind != Tok::kComma) break;
      next();
    }
    expect(Tok::kRBrace, "',' or '}' in the " + kind + " set");
  }

  // interval := "[" int "," int "]" with 0 <= a <= b
  [[gnu::noinline]] Interval parse_interval() {
    const Token& open = expect(Tok::kLBracket, "'[' to start the interval");
    Interval interval;
    interval.a = parse_integer("interval bound", "formula.interval");
    expect(Tok::kComma, "',' between the interval bounds");
    interval.b = parse_integer("interval bound", "formula.interval");
    expect(Tok::kRBracket, "']'");
    if (interval.a > interval.b)
      report(open, "formula.interval",
             "empty interval [" + std::to_string(interval.a) + "," +
                 std::to_string(interval.b) + "]: need a <= b");
    return interval;
  }

  int parse_integer(const char* what, const char* id) {
    if (peek().kind != Tok::kNumber)
      fail_expected(std::string("a non-negative integer ") + what);
    const Token& t = next();
    bool digits = std::all_of(t.text.begin(), t.text.end(), is_digit);
    int value = 0;
    auto [ptr, ec] =
        std::from_chars(t.text.data(), t.text.data() + t.text.size(), value);
    if (!digits)
      report(t, id,
             std::string("expected a non-negative integer ") + what +
                 ", found " + quote(t));
    else if (ec == std::errc::result_out_of_range)
      report(t, id,
             std::string(what) + " " + quote(t) + " is too large (at most " +
                 std::to_string(INT_MAX) + ")");
    return digits && ec == std::errc() ? value : 0;
  }

  double parse_amount() {
    if (peek().kind != Tok::kNumber)
      fail_expected("a non-negative resource amount");
    const Token& t = next();
    const char* end = t.text.data() + t.text.size();
    double value = 0;
    auto [ptr, ec] = std::from_chars(t.text.data(), end, value);
    if (ec == std::errc::result_out_of_range)
      report(t, "formula.number",
             "resource amount " + quote(t) + " is out of range");
    else if (ec != std::errc() || ptr != end)
      report(t, "formula.number", "malformed number " + quote(t));
    else if (t.text.front() == '-')
      report(t, "formula.number",
             "expected a non-negative resource amount, found " + quote(t));
    else if (value > kMaxMagnitude)
      report(t, "formula.number",
             "resource amount " + quote(t) +
                 " is too large (at most 1e9, the range the solver takes)");
    else
      return value;
    return 0;
  }

  /// An operator node over operands of depth `operand_depth`, checked
  /// against the depth and horizon limits.
  template <class Node>
  [[gnu::noinline]] Parsed node(const Token& at, Node n, long long horizon,
                                int operand_depth) {
    if (operand_depth + 1 > kMaxDepth)
      fail_depth(at, kMaxDepth, "nested operators");
    if (horizon > INT_MAX) fail_horizon(at);
    return {make_formula(std::move(n)), horizon, operand_depth + 1};
  }

  const Lexer& lexer_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  int recursion_ = 0;
  int task_count_ = 0;
  std::vector<Diagnostic> diagnostics_;
};

std::string interval_text(const Interval& i) {
  return "[" + std::to_string(i.a) + "," + std::to_string(i.b) + "]";
}

std::string amount_text(double value) {
  char buf[64];
  auto result = std::to_chars(buf, buf + sizeof buf, value);
  CATLAS_CHECK(result.ec == std::errc(), "amount does not fit the buffer");
  return std::string(buf, result.ptr);
}

template <class Value, class Print>
std::string set_text(const std::vector<std::pair<std::string, Value>>& set,
                     Print print) {
  std::string out = "{";
  for (size_t i = 0; i < set.size(); ++i)
    out += (i ? ",(" : "(") + set[i].first + "," + print(set[i].second) + ")";
  return out + "}";
}

/// Operands that are And/Or/Until are parenthesised inside any operator.
std::string operand_text(const Formula& f) {
  CATLAS_CHECK(f != nullptr, "null operand in formula");
  bool group = holds<And>(f) || holds<Or>(f) || holds<Until>(f);
  return group ? "(" + to_string(f) + ")" : to_string(f);
}

std::string join(const std::vector<Formula>& operands, const char* sep) {
  CATLAS_CHECK(!operands.empty(), "And/Or without operands");
  std::string out;
  for (size_t i = 0; i < operands.size(); ++i)
    out += (i ? sep : "") + operand_text(operands[i]);
  return out;
}

long long wide_bound(const Formula& f) {
  CATLAS_CHECK(f != nullptr, "bound of a null formula");
  return std::visit(
      [](const auto& n) -> long long {
        using N = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<N, Task>) {
          return n.duration;
        } else if constexpr (std::is_same_v<N, And> || std::is_same_v<N, Or>) {
          long long m = 0;
          for (const Formula& o : n.operands) m = std::max(m, wide_bound(o));
          return m;
        } else if constexpr (std::is_same_v<N, Eventually> ||
                             std::is_same_v<N, Always>) {
          return n.interval.b + wide_bound(n.operand);
        } else if constexpr (std::is_same_v<N, Until>) {
          return n.interval.b +
                 std::max(wide_bound(n.left), wide_bound(n.right));
        } else if constexpr (std::is_same_v<N, TrueFormula>) {
          return 0;
        } else {
          static_assert(kUnhandledNode<N>,
                        "a formula node kind this visitor does not handle");
        }
      },
      f->value);
}

}  // namespace

Formula parse_formula(std::string_view text, const std::string& source) {
  Lexer lexer(text, source);
  std::vector<Token> tokens = lexer.tokenize();
  return Parser(lexer, std::move(tokens)).parse();
}

std::string to_string(const Formula& f) {
  CATLAS_CHECK(f != nullptr, "to_string of a null formula");
  struct Visitor {
    std::string operator()(const TrueFormula&) const { return "true"; }
    std::string operator()(const Task& t) const {
      std::string out =
          "T(" + std::to_string(t.duration) + ", " + t.label + ", " +
          set_text(t.capabilities, [](int n) { return std::to_string(n); });
      if (!t.resources.empty())
        out += ", " + set_text(t.resources, amount_text);
      return out + ")";
    }
    std::string operator()(const And& n) const {
      return join(n.operands, " && ");
    }
    std::string operator()(const Or& n) const {
      return join(n.operands, " || ");
    }
    std::string operator()(const Eventually& n) const {
      return "F" + interval_text(n.interval) + " " + operand_text(n.operand);
    }
    std::string operator()(const Always& n) const {
      return "G" + interval_text(n.interval) + " " + operand_text(n.operand);
    }
    std::string operator()(const Until& n) const {
      return operand_text(n.left) + " U" + interval_text(n.interval) + " " +
             operand_text(n.right);
    }
  };
  return std::visit(Visitor{}, f->value);
}

int bound(const Formula& f) {
  long long b = wide_bound(f);
  CATLAS_CHECK(b <= INT_MAX, "formula horizon overflows int");
  return static_cast<int>(b);
}

std::vector<const Task*> tasks(const Formula& f) {
  CATLAS_CHECK(f != nullptr, "null formula");
  std::vector<const Task*> out;
  for_each_task(f, [&](const Task& task) { out.push_back(&task); });
  std::stable_sort(out.begin(), out.end(),
                   [](const Task* a, const Task* b) { return a->id < b->id; });
  return out;
}

std::vector<Formula> top_level_operands(const Formula& f) {
  if (const auto* a = std::get_if<And>(&f->value)) return a->operands;
  if (const auto* o = std::get_if<Or>(&f->value)) return o->operands;
  return {f};
}

const Task* eventually_task(const Formula& f, Interval* window) {
  const auto* ev = std::get_if<Eventually>(&f->value);
  const Task* task = ev ? std::get_if<Task>(&ev->operand->value) : nullptr;
  if (task && window) *window = ev->interval;
  return task;
}

}  // namespace catlas
