#include <catch2/catch.hpp>
#include <random>
#include <string>

#include "catlas/error.hpp"
#include "catlas/formula.hpp"

using namespace catlas;

namespace {

const char* kCaseStudy =
    "F[0,30] T(2, red, {(a,1),(b,1)}, {(h1,15),(h2,15)}) && F[0,30] T(1, "
    "yellow, {(c,2),(a,1),(b,1)}, {(h1,15),(h2,15)}) && F[0,30] T(1, green, "
    "{(c,1),(a,1),(b,1)}, {(h1,10),(h2,10)})";

// A task without requirements, for structure tests: T(d, label, {}).
Formula task(int id, const std::string& label, int duration = 0) {
  Task t;
  t.duration = duration;
  t.label = label;
  t.id = id;
  return make_formula(t);
}
Formula f_op(int a, int b, Formula f) {
  return make_formula(Eventually{{a, b}, std::move(f)});
}
Formula g_op(int a, int b, Formula f) {
  return make_formula(Always{{a, b}, std::move(f)});
}
Formula u_op(int a, int b, Formula l, Formula r) {
  return make_formula(Until{{a, b}, std::move(l), std::move(r)});
}
Formula and_op(std::vector<Formula> ops) {
  return make_formula(And{std::move(ops)});
}
Formula or_op(std::vector<Formula> ops) {
  return make_formula(Or{std::move(ops)});
}

// The full diagnostic text of a rejected formula ("" if it parses).
std::string error_of(const std::string& text) {
  try {
    parse_formula(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
std::string error_id(const std::string& text) {
  try {
    parse_formula(text);
  } catch (const InputError& e) {
    return e.id();
  }
  return "";
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// A random formula whose tasks are numbered in text order from `next_id`.
Formula random_formula(std::mt19937_64& rng, int depth, int& next_id) {
  auto pick = [&](int n) {
    return std::uniform_int_distribution<int>(0, n - 1)(rng);
  };
  auto interval = [&] {
    int a = pick(5);
    return Interval{a, a + pick(6)};
  };
  int kind = depth <= 0 ? pick(2) : pick(7);
  if (kind == 0) return make_formula(TrueFormula{});
  if (kind == 1) {
    const char* names[] = {"a", "b", "camera", "_x1", "T", "F"};
    Task t;
    t.duration = pick(4);
    t.label = std::string("l") + std::to_string(pick(3));
    for (int i = 0, n = pick(3); i < n; ++i)
      t.capabilities.emplace_back(names[i * 2 + pick(2)], pick(4));
    std::uniform_real_distribution<double> amount(0, 100);
    // 1e9: the largest amount the parser accepts (kMaxMagnitude).
    const double special[] = {0, 15, 2.5, 0.1, 1e-7, 1e9, 1.0 / 3};
    for (int i = 0, n = pick(3); i < n; ++i)
      t.resources.emplace_back("h" + std::to_string(i),
                               pick(2) ? amount(rng) : special[pick(7)]);
    t.id = next_id++;
    return make_formula(t);
  }
  if (kind == 2 || kind == 3) {
    std::vector<Formula> ops;
    for (int i = 0, n = 2 + pick(3); i < n; ++i)
      ops.push_back(random_formula(rng, depth - 1, next_id));
    return kind == 2 ? and_op(ops) : or_op(ops);
  }
  Interval i = interval();
  if (kind == 4) return f_op(i.a, i.b, random_formula(rng, depth - 1, next_id));
  if (kind == 5) return g_op(i.a, i.b, random_formula(rng, depth - 1, next_id));
  Formula left = random_formula(rng, depth - 1, next_id);
  return u_op(i.a, i.b, left, random_formula(rng, depth - 1, next_id));
}

}  // namespace

TEST_CASE("case study formula parses into one And of three F tasks",
          "[formula]") {
  Formula f = parse_formula(kCaseStudy);
  const auto* conj = std::get_if<And>(&f->value);
  REQUIRE(conj);
  REQUIRE(conj->operands.size() == 3);
  for (const Formula& op : conj->operands) {
    const auto* ev = std::get_if<Eventually>(&op->value);
    REQUIRE(ev);
    CHECK(ev->interval == Interval{0, 30});
    CHECK(std::holds_alternative<Task>(ev->operand->value));
  }
  CHECK(bound(f) == 32);
  auto ts = tasks(f);
  REQUIRE(ts.size() == 3);
  CHECK(ts[0]->id == 0);
  CHECK(ts[0]->duration == 2);
  CHECK(ts[0]->label == "red");
  CHECK(ts[0]->capabilities ==
        std::vector<std::pair<std::string, int>>{{"a", 1}, {"b", 1}});
  CHECK(ts[0]->resources ==
        std::vector<std::pair<std::string, double>>{{"h1", 15}, {"h2", 15}});
  CHECK(ts[0]->column == 9);
  CHECK(ts[1]->id == 1);
  CHECK(ts[1]->label == "yellow");
  CHECK(ts[1]->capabilities ==
        std::vector<std::pair<std::string, int>>{{"c", 2}, {"a", 1}, {"b", 1}});
  CHECK(ts[2]->id == 2);
  CHECK(ts[2]->label == "green");
  CHECK(ts[2]->resources ==
        std::vector<std::pair<std::string, double>>{{"h1", 10}, {"h2", 10}});
  // The paper's text is already in canonical form.
  CHECK(to_string(f) == kCaseStudy);
}

TEST_CASE("top-level operands and F tasks", "[formula]") {
  // ∧ and ∨ chains give their operands; anything else is its own operand.
  Formula conj = parse_formula(kCaseStudy);
  CHECK(top_level_operands(conj).size() == 3);
  Formula disj = parse_formula(
      "F[0,3] T(1, a, {(x,1)}) || G[0,2] T(1, b, {(x,1)}) || "
      "(F[0,1] T(1, a, {(x,1)}) && F[0,1] T(1, b, {(x,1)}))");
  const auto ops = top_level_operands(disj);
  REQUIRE(ops.size() == 3);
  Formula single = parse_formula("F[2,5] T(1, a, {(x,1)})");
  REQUIRE(top_level_operands(single).size() == 1);
  CHECK(top_level_operands(single)[0] == single);
  // F T gives its task and window; G T and a group give none.
  Interval window;
  const Task* task = eventually_task(ops[0], &window);
  REQUIRE(task);
  CHECK(task->label == "a");
  CHECK(window == Interval{0, 3});
  CHECK(eventually_task(single) != nullptr);
  CHECK(eventually_task(ops[1]) == nullptr);
  CHECK(eventually_task(ops[2]) == nullptr);
}

TEST_CASE("scalability formulas parse with zero counts", "[formula]") {
  // N = 5, M = 1: ceil(1/2) = 1, floor(1/2) = 0, interval [0, 15].
  Formula small = parse_formula(
      "F[0,15] T(1, BottomRight, {(a,1),(c,1)}, {(h1,10)}) && F[0,15] T(1, "
      "TopRight, {(b,1),(c,0)}, {(h2,10)})");
  CHECK(bound(small) == 16);
  auto ts = tasks(small);
  REQUIRE(ts.size() == 2);
  CHECK(ts[1]->label == "TopRight");
  CHECK(ts[1]->capabilities ==
        std::vector<std::pair<std::string, int>>{{"b", 1}, {"c", 0}});
  CHECK(ts[1]->resources ==
        std::vector<std::pair<std::string, double>>{{"h2", 10}});
  // N = 8, M = 5: [0, 24], counts 5, 3, 2, amounts 50.
  Formula large = parse_formula(
      "F[0,24] T(1, BottomRight, {(a,5),(c,3)}, {(h1,50)}) && F[0,24] T(1, "
      "TopRight, {(b,5),(c,2)}, {(h2,50)})");
  CHECK(bound(large) == 25);
  CHECK(tasks(large)[0]->capabilities ==
        std::vector<std::pair<std::string, int>>{{"a", 5}, {"c", 3}});
}

TEST_CASE("task syntax variants", "[formula]") {
  SECTION("empty capability set and no resource set") {
    Formula f = parse_formula("T(0, red, {})");
    CHECK(equal(f, task(0, "red")));
  }
  SECTION("empty resource set is the same as none") {
    CHECK(equal(parse_formula("T(0, red, {}, {})"), task(0, "red")));
  }
  SECTION("amounts as integers, decimals and exponents") {
    Formula f = parse_formula(
        "T(3, r, {(camera, 0)}, {(h, 15), (g, 2.5), (k, 1e1), (m, 0.1)})");
    auto ts = tasks(f);
    REQUIRE(ts.size() == 1);
    CHECK(ts[0]->duration == 3);
    CHECK(ts[0]->resources ==
          std::vector<std::pair<std::string, double>>{
              {"h", 15}, {"g", 2.5}, {"k", 10}, {"m", 0.1}});
  }
  SECTION("keywords are plain names inside a task") {
    Formula f = parse_formula("T(1, T, {(U, 1), (F, 2)}, {(true, 1)})");
    auto ts = tasks(f);
    REQUIRE(ts.size() == 1);
    CHECK(ts[0]->label == "T");
    CHECK(ts[0]->capabilities ==
          std::vector<std::pair<std::string, int>>{{"U", 1}, {"F", 2}});
    CHECK(ts[0]->resources[0].first == "true");
  }
  SECTION("whitespace and newlines between all tokens, positions kept") {
    Formula f = parse_formula(
        "  F \n[ 0 ,\t3 ]\n\n   T ( 1 ,\nred , { ( a , 1 ) } )  &&\n"
        "T(0,_x9,{})\n");
    CHECK(equal(f, parse_formula("F[0,3] T(1, red, {(a,1)}) && T(0,_x9,{})")));
    auto ts = tasks(f);
    REQUIRE(ts.size() == 2);
    CHECK(ts[0]->line == 4);
    CHECK(ts[0]->column == 4);
    CHECK(ts[0]->capabilities ==
          std::vector<std::pair<std::string, int>>{{"a", 1}});
    CHECK(ts[1]->line == 6);
    CHECK(ts[1]->column == 1);
    CHECK(ts[1]->label == "_x9");
  }
}

TEST_CASE("precedence: prefix, then U, then &&, then ||", "[formula]") {
  const Formula a = task(0, "a"), b = task(1, "b"), c = task(2, "c"),
                d = task(3, "d");
  SECTION("prefix binds tighter than &&") {
    CHECK(equal(parse_formula("F[0,3] T(0,a,{}) && T(0,b,{})"),
                and_op({f_op(0, 3, a), b})));
  }
  SECTION("prefix operand may be another prefix") {
    CHECK(equal(parse_formula("F[0,1] G[2,3] T(0,a,{})"),
                f_op(0, 1, g_op(2, 3, a))));
  }
  SECTION("&& binds tighter than ||") {
    CHECK(equal(parse_formula("T(0,a,{}) || T(0,b,{}) && T(0,c,{})"),
                or_op({a, and_op({b, c})})));
    CHECK(
        equal(parse_formula("T(0,a,{}) && T(0,b,{}) || T(0,c,{}) && T(0,d,{})"),
              or_op({and_op({a, b}), and_op({c, d})})));
  }
  SECTION("U binds tighter than && and looser than prefixes") {
    CHECK(equal(parse_formula("T(0,a,{}) U[0,2] T(0,b,{}) && T(0,c,{})"),
                and_op({u_op(0, 2, a, b), c})));
    CHECK(equal(parse_formula("F[0,1] T(0,a,{}) U[0,2] T(0,b,{})"),
                u_op(0, 2, f_op(0, 1, a), b)));
    CHECK(equal(parse_formula("T(0,a,{}) U[0,2] G[1,1] T(0,b,{})"),
                u_op(0, 2, a, g_op(1, 1, b))));
  }
  SECTION("U is right-associative") {
    CHECK(equal(parse_formula("T(0,a,{}) U[0,1] T(0,b,{}) U[0,2] T(0,c,{})"),
                u_op(0, 1, a, u_op(0, 2, b, c))));
    CHECK(equal(parse_formula("(T(0,a,{}) U[0,1] T(0,b,{})) U[0,2] T(0,c,{})"),
                u_op(0, 2, u_op(0, 1, a, b), c)));
  }
  SECTION("parentheses around a prefix operand") {
    CHECK(equal(parse_formula("F[0,1](T(0,a,{}) && T(0,b,{}))"),
                f_op(0, 1, and_op({a, b}))));
    CHECK(equal(parse_formula("G[0,1] ((T(0,a,{})))"), g_op(0, 1, a)));
  }
}

TEST_CASE("chains are one n-ary node, groups stay their own", "[formula]") {
  const Formula a = task(0, "a"), b = task(1, "b"), c = task(2, "c");
  CHECK(equal(parse_formula("T(0,a,{}) && T(0,b,{}) && T(0,c,{})"),
              and_op({a, b, c})));
  CHECK(equal(parse_formula("(T(0,a,{}) && T(0,b,{})) && T(0,c,{})"),
              and_op({and_op({a, b}), c})));
  CHECK(equal(parse_formula("T(0,a,{}) && (T(0,b,{}) && T(0,c,{}))"),
              and_op({a, and_op({b, c})})));
  CHECK(equal(parse_formula("T(0,a,{}) || T(0,b,{}) || T(0,c,{})"),
              or_op({a, b, c})));
  CHECK(equal(parse_formula("(T(0,a,{}) || T(0,b,{})) || T(0,c,{})"),
              or_op({or_op({a, b}), c})));
  // The grouped and the flat chain are different formulas.
  CHECK_FALSE(equal(and_op({a, b, c}), and_op({and_op({a, b}), c})));
}

TEST_CASE("true and the & and | aliases", "[formula]") {
  const Formula t = make_formula(TrueFormula{});
  CHECK(equal(parse_formula("true"), t));
  CHECK(bound(parse_formula("true")) == 0);
  CHECK(
      equal(parse_formula("true && G[0,2] true"), and_op({t, g_op(0, 2, t)})));
  CHECK(equal(parse_formula("T(0,a,{}) & T(0,b,{}) | T(0,c,{})"),
              parse_formula("T(0,a,{}) && T(0,b,{}) || T(0,c,{})")));
  CHECK(equal(parse_formula("true & true & true"), and_op({t, t, t})));
}

TEST_CASE("tasks are numbered in text order", "[formula]") {
  Formula f = parse_formula(
      "(T(0,a,{}) U[0,1] (T(0,b,{}) || F[0,2] T(0,c,{}))) && G[0,1] "
      "T(0,d,{})");
  auto ts = tasks(f);
  REQUIRE(ts.size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(ts[i]->id == i);
    CHECK(ts[i]->label == std::string(1, static_cast<char>('a' + i)));
  }
  // tasks() sorts by id even when the tree order differs.
  Formula built = and_op({task(1, "second"), task(0, "first")});
  auto bt = tasks(built);
  REQUIRE(bt.size() == 2);
  CHECK(bt[0]->label == "first");
  CHECK(bt[1]->label == "second");
  CHECK(tasks(parse_formula("true")).empty());
}

TEST_CASE("bound of every operator", "[formula]") {
  CHECK(bound(parse_formula("true")) == 0);
  CHECK(bound(parse_formula("T(4, r, {})")) == 4);
  CHECK(bound(parse_formula("F[2,5] T(3, r, {})")) == 8);
  CHECK(bound(parse_formula("G[1,7] T(0, r, {})")) == 7);
  CHECK(bound(parse_formula("T(2, r, {}) U[0,4] T(6, r, {})")) == 10);
  CHECK(bound(parse_formula("T(9, r, {}) U[1,4] T(6, r, {})")) == 13);
  CHECK(bound(parse_formula("T(2, r, {}) && T(5, r, {}) && T(1, r, {})")) == 5);
  CHECK(bound(parse_formula("T(2, r, {}) || F[0,1] T(5, r, {})")) == 6);
  CHECK(bound(parse_formula("G[0,10] F[0,5] T(1, r, {})")) == 16);
}

TEST_CASE("to_string prints canonically", "[formula]") {
  const Formula a = task(0, "a"), b = task(1, "b"), c = task(2, "c");
  CHECK(to_string(a) == "T(0, a, {})");
  CHECK(to_string(and_op({a, or_op({b, c})})) ==
        "T(0, a, {}) && (T(0, b, {}) || T(0, c, {}))");
  CHECK(to_string(u_op(0, 1, a, u_op(0, 2, b, c))) ==
        "T(0, a, {}) U[0,1] (T(0, b, {}) U[0,2] T(0, c, {}))");
  CHECK(to_string(f_op(1, 2, and_op({a, b}))) ==
        "F[1,2] (T(0, a, {}) && T(0, b, {}))");
  CHECK(to_string(g_op(0, 3, f_op(1, 2, a))) == "G[0,3] F[1,2] T(0, a, {})");
  CHECK(to_string(parse_formula("true | true")) == "true || true");
  CHECK(to_string(parse_formula("T(1, r, {}, {(h,1e1),(g,2.5),(k,0.1)})")) ==
        "T(1, r, {}, {(h,10),(g,2.5),(k,0.1)})");
  Task t;
  t.label = "r";
  t.resources = {{"h", 0.1 + 0.2}, {"g", 1e21}, {"k", 1e-7}};
  CHECK(to_string(make_formula(t)) ==
        "T(0, r, {}, {(h,0.30000000000000004),(g,1e+21),(k,1e-07)})");
}

TEST_CASE("print then parse gives the same formula", "[formula]") {
  const char* texts[] = {
      "true",
      "T(0, a, {})",
      "T(2, red, {(a,1),(b,1)}, {(h1,15),(h2,15)})",
      "(T(0,a,{}) && T(0,b,{})) && T(0,c,{})",
      "T(0,a,{}) && (T(0,b,{}) || T(0,c,{})) && (T(0,d,{}) && T(0,e,{}))",
      "T(0,a,{}) U[0,1] T(0,b,{}) U[2,3] T(0,c,{})",
      "(T(0,a,{}) U[0,1] T(0,b,{})) U[2,3] T(0,c,{})",
      "F[0,1] (T(0,a,{}) U[1,2] T(0,b,{})) || G[3,3] (T(0,c,{}) || true)",
      "F[0,1] G[0,2] F[3,4] T(5, x, {(c,0)}, {(h,0.1),(g,123456.789)})",
      "(T(0,a,{}) || T(0,b,{})) U[0,9] (T(0,c,{}) && T(0,d,{}))",
  };
  for (const char* text : texts) {
    Formula f = parse_formula(text);
    INFO(text);
    CHECK(equal(parse_formula(to_string(f)), f));
  }
  CHECK(equal(parse_formula(to_string(parse_formula(kCaseStudy))),
              parse_formula(kCaseStudy)));
  std::mt19937_64 rng(20240607);
  for (int i = 0; i < 200; ++i) {
    int next_id = 0;
    Formula f = random_formula(rng, 5, next_id);
    std::string text = to_string(f);
    INFO(text);
    CHECK(equal(parse_formula(text), f));
  }
}

TEST_CASE("syntax errors name the position and what was expected",
          "[formula]") {
  CHECK(error_of("F[0,30 T(1, red, {})") ==
        "spec:1:8: expected ']', found 'T' [formula.syntax]\n"
        "F[0,30 T(1, red, {})\n"
        "       ^");
  CHECK(error_of("F[0,30] T 1, red, {})") ==
        "spec:1:11: expected '(' after 'T', found '1' [formula.syntax]\n"
        "F[0,30] T 1, red, {})\n"
        "          ^");
  CHECK(error_of("F[0,30]") ==
        "spec:1:8: unexpected end of formula, expected a formula "
        "[formula.syntax]\n"
        "F[0,30]\n"
        "       ^");
  CHECK(error_of("T(0, a, {}) &&\n") ==
        "spec:1:15: unexpected end of formula, expected a formula "
        "[formula.syntax]\n"
        "T(0, a, {}) &&\n"
        "              ^");
  CHECK(error_of("") == "spec:1:1: empty formula [formula.syntax]");
  CHECK(error_of(" \n\t ") == "spec:1:1: empty formula [formula.syntax]");
  CHECK(error_of("T(1, red, {}) )") ==
        "spec:1:15: unexpected trailing input ')', expected an operator or "
        "the end of the formula [formula.syntax]\n"
        "T(1, red, {}) )\n"
        "              ^");
  CHECK(error_of("T(1, red, {}) T(1, red, {})") ==
        "spec:1:15: unexpected trailing input 'T', expected an operator or "
        "the end of the formula [formula.syntax]\n"
        "T(1, red, {}) T(1, red, {})\n"
        "              ^");
  CHECK(error_of("(T(1, red, {})") ==
        "spec:1:15: unexpected end of formula, expected ')' "
        "[formula.syntax]\n"
        "(T(1, red, {})\n"
        "              ^");
  CHECK(error_of("A && B") ==
        "spec:1:1: expected a formula, found 'A' [formula.syntax]\n"
        "A && B\n"
        "^");
  CHECK(error_of("T(1, red)") ==
        "spec:1:9: expected ',' after the task label, found ')' "
        "[formula.syntax]\n"
        "T(1, red)\n"
        "        ^");
  CHECK(error_of("T(1, red, )") ==
        "spec:1:11: expected '{' to start the capability set, found ')' "
        "[formula.syntax]\n"
        "T(1, red, )\n"
        "          ^");
  CHECK(error_of("T(1, red, {(a 1)})") ==
        "spec:1:15: expected ',' after the capability name, found '1' "
        "[formula.syntax]\n"
        "T(1, red, {(a 1)})\n"
        "              ^");
  CHECK(error_of("T(1, red, {(a,1)(b,1)})") ==
        "spec:1:17: expected ',' or '}' in the capability set, found '(' "
        "[formula.syntax]\n"
        "T(1, red, {(a,1)(b,1)})\n"
        "                ^");
  CHECK(error_of("T(1, red, {}) ! true") ==
        "spec:1:15: unexpected character '!' [formula.syntax]\n"
        "T(1, red, {}) ! true\n"
        "              ^");
  // The context shows control characters as '?' (no raw bytes on a terminal).
  CHECK(error_of("true \x01") ==
        "spec:1:6: unexpected character byte 0x01 [formula.syntax]\n"
        "true ?\n"
        "     ^");
  CHECK(error_of("T(1, r\xC3\xA9"
                 "d, {})") ==
        "spec:1:7: unexpected character byte 0xC3 [formula.syntax]\n"
        "T(1, r\xC3\xA9"
        "d, {})\n"
        "      ^");
  CHECK(error_of("F[0 1] true") ==
        "spec:1:5: expected ',' between the interval bounds, found '1' "
        "[formula.syntax]\n"
        "F[0 1] true\n"
        "    ^");
  CHECK(error_of("F(0,1) true") ==
        "spec:1:2: expected '[' to start the interval, found '(' "
        "[formula.syntax]\n"
        "F(0,1) true\n"
        " ^");
}

TEST_CASE("errors on later lines point into that line", "[formula]") {
  // Line 3 is "  T(1, blue, {(b,x)})": x is at column 18.
  CHECK(error_of("F[0,10] T(1, red, {(a,1)})\n  && G[0,5]\n"
                 "  T(1, blue, {(b,x)})") ==
        "spec:3:18: expected a non-negative integer capability count, found "
        "'x' [formula.syntax]\n"
        "  T(1, blue, {(b,x)})\n"
        "                 ^");
  // A tab before the column is kept in the caret line; CRLF is trimmed.
  CHECK(error_of("true &&\r\n\tF[0,1 true") ==
        "spec:2:8: expected ']', found 'true' [formula.syntax]\n"
        "\tF[0,1 true\n"
        "\t      ^");
  // The source name given by the caller appears in the location.
  try {
    parse_formula("G[0,1]", "mission.yaml");
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    const Diagnostic& d = e.diagnostics()[0];
    CHECK(d.id == "formula.syntax");
    CHECK(d.location.file == "mission.yaml");
    CHECK(d.location.line == 1);
    CHECK(d.location.column == 7);
    CHECK(d.message == "unexpected end of formula, expected a formula");
    CHECK(d.context == "G[0,1]\n      ^");
  }
}

TEST_CASE("bad intervals are rejected", "[formula]") {
  CHECK(error_of("F[5,3] T(1, red, {})") ==
        "spec:1:2: empty interval [5,3]: need a <= b [formula.interval]\n"
        "F[5,3] T(1, red, {})\n"
        " ^");
  CHECK(error_id("G[1,0] true") == "formula.interval");
  CHECK(error_id("true U[4,2] true") == "formula.interval");
  CHECK(error_of("F[0,2.5] true") ==
        "spec:1:5: expected a non-negative integer interval bound, found "
        "'2.5' [formula.interval]\n"
        "F[0,2.5] true\n"
        "    ^");
  CHECK(error_of("F[-1,2] true") ==
        "spec:1:3: expected a non-negative integer interval bound, found "
        "'-1' [formula.interval]\n"
        "F[-1,2] true\n"
        "  ^");
  CHECK(error_of("F[0,3000000000] true") ==
        "spec:1:5: interval bound '3000000000' is too large (at most "
        "2147483647) [formula.interval]\n"
        "F[0,3000000000] true\n"
        "    ^");
  CHECK(error_of("F[0,2000000000] F[0,2000000000] true") ==
        "spec:1:1: the horizon of this formula exceeds 2147483647 "
        "[formula.interval]\n"
        "F[0,2000000000] F[0,2000000000] true\n"
        "^");
  // The same bounds alone are fine.
  CHECK(bound(parse_formula("F[0,2000000000] true")) == 2000000000);
  CHECK(bound(parse_formula("F[7,7] true")) == 7);
}

TEST_CASE("bad numbers are rejected", "[formula]") {
  CHECK(error_of("T(1, red, {(a,-1)})") ==
        "spec:1:15: expected a non-negative integer capability count, found "
        "'-1' [formula.number]\n"
        "T(1, red, {(a,-1)})\n"
        "              ^");
  CHECK(error_of("T(-2, red, {})") ==
        "spec:1:3: expected a non-negative integer duration, found '-2' "
        "[formula.number]\n"
        "T(-2, red, {})\n"
        "  ^");
  CHECK(error_id("T(1.5, red, {})") == "formula.number");
  CHECK(error_id("T(1, red, {(a,1e1)})") == "formula.number");
  CHECK(error_of("T(1, red, {}, {(h1,-2.5)})") ==
        "spec:1:20: expected a non-negative resource amount, found '-2.5' "
        "[formula.number]\n"
        "T(1, red, {}, {(h1,-2.5)})\n"
        "                   ^");
  CHECK(error_of("T(1, red, {}, {(h1,1.5.2)})") ==
        "spec:1:20: malformed number '1.5.2' [formula.number]\n"
        "T(1, red, {}, {(h1,1.5.2)})\n"
        "                   ^");
  CHECK(error_id("T(1, red, {}, {(h1,2x)})") == "formula.number");
  CHECK(error_of("T(1, red, {}, {(h1,1e999)})") ==
        "spec:1:20: resource amount '1e999' is out of range "
        "[formula.number]\n"
        "T(1, red, {}, {(h1,1e999)})\n"
        "                   ^");
  CHECK(error_of("T(1, red, {}, {(h1,1.5e9)})") ==
        "spec:1:20: resource amount '1.5e9' is too large (at most 1e9, the "
        "range the solver takes) [formula.number]\n"
        "T(1, red, {}, {(h1,1.5e9)})\n"
        "                   ^");
  CHECK_NOTHROW(parse_formula("T(1, red, {}, {(h1,1e9)})"));
  CHECK(error_of("T(1, red, {}, {(h1,h2)})") ==
        "spec:1:20: expected a non-negative resource amount, found 'h2' "
        "[formula.syntax]\n"
        "T(1, red, {}, {(h1,h2)})\n"
        "                   ^");
}

TEST_CASE("several value errors are reported together", "[formula]") {
  try {
    parse_formula("F[3,1] T(1, red, {(a,1),(a,2)}, {(h,1),(h,-1)})");
    FAIL("no error");
  } catch (const InputError& e) {
    const auto& ds = e.diagnostics();
    REQUIRE(ds.size() == 4);
    CHECK(ds[0].id == "formula.interval");
    CHECK(ds[0].location.column == 2);
    CHECK(ds[1].id == "formula.duplicate");
    CHECK(ds[1].message == "capability 'a' appears twice in this task");
    CHECK(ds[1].location.column == 26);
    CHECK(ds[2].id == "formula.duplicate");
    CHECK(ds[2].message == "resource 'h' appears twice in this task");
    CHECK(ds[2].location.column == 41);
    CHECK(ds[3].id == "formula.number");
    CHECK(ds[3].location.column == 43);
  }
  // Value errors before a syntax error are reported with it, in text order.
  try {
    parse_formula("G[2,1] true && ! true");
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 2);
    CHECK(e.diagnostics()[0].id == "formula.interval");
    CHECK(e.diagnostics()[1].message == "unexpected character '!'");
    CHECK(e.diagnostics()[1].location.column == 16);
  }
  // The same names in different tasks are fine.
  CHECK(tasks(parse_formula("T(0,r,{(a,1)}) && T(0,r,{(a,1)})")).size() == 2);
}

TEST_CASE("nesting deeper than 1000 is rejected, not a crash", "[formula]") {
  const std::string task = "T(0, r, {})";
  Formula prefixes = parse_formula(repeat("F[0,1] ", 1000) + "true");
  CHECK(bound(prefixes) == 1000);
  CHECK(equal(parse_formula(to_string(prefixes)), prefixes));
  // The outermost operator is the 1001st level.
  CHECK(error_of(repeat("G[0,1] ", 1001) + "true")
            .rfind("spec:1:1: formula nested too deeply (more than 1000 nested "
                   "operators) [formula.depth]\n",
                   0) == 0);
  // Redundant parentheses cost no operator depth, but are limited too.
  CHECK(equal(parse_formula(repeat("(", 2000) + task + repeat(")", 2000)),
              parse_formula(task)));
  CHECK(error_of(repeat("(", 2001) + task + repeat(")", 2001))
            .rfind("spec:1:2001: formula nested too deeply (more than 2000 "
                   "nested parentheses and operators) [formula.depth]\n",
                   0) == 0);
  // A right-nested U chain at the limit prints with a parenthesis per level
  // and still parses back.
  Formula chain = parse_formula(repeat(task + " U[0,1] ", 1000) + task);
  CHECK(bound(chain) == 1000);
  CHECK(equal(parse_formula(to_string(chain)), chain));
  CHECK(error_id(repeat(task + " U[0,1] ", 1001) + task) == "formula.depth");
  // Alternating F and grouped && at the limit round-trips as well.
  Formula mixed = make_formula(TrueFormula{});
  for (int i = 0; i < 500; ++i)
    mixed = f_op(0, 1, and_op({mixed, make_formula(TrueFormula{})}));
  CHECK(equal(parse_formula(to_string(mixed)), mixed));
  // Long flat chains do not nest.
  Formula flat = parse_formula(repeat(task + " && ", 5000) + task);
  CHECK(std::get<And>(flat->value).operands.size() == 5001);
}

namespace {

// One letter per node kind, for traversal orders.
struct Kinds {
  std::string& out;
  void operator()(const TrueFormula&) const { out += "1"; }
  void operator()(const Task& t) const { out += "T" + std::to_string(t.id); }
  void operator()(const And&) const { out += "&"; }
  void operator()(const Or&) const { out += "|"; }
  void operator()(const Eventually&) const { out += "F"; }
  void operator()(const Always&) const { out += "G"; }
  void operator()(const Until&) const { out += "U"; }
};

}  // namespace

TEST_CASE("traverse visits every node kind, parents first, in text order",
          "[formula][traverse]") {
  const Formula f = parse_formula(
      "F[0,2] (T(0, a, {}) && true) || G[1,2] (T(0, b, {}) U[0,1] "
      "(T(0, c, {}) || F[0,1] T(0, d, {})))");
  std::string order;
  traverse(f, Kinds{order});
  CHECK(order == "|F&T01GUT1|T2FT3");

  std::vector<int> ids;
  for_each_task(f, [&](const Task& t) { ids.push_back(t.id); });
  CHECK(ids == std::vector<int>{0, 1, 2, 3});
  std::vector<const Task*> listed = tasks(f);
  REQUIRE(listed.size() == 4);
  CHECK(listed[2]->label == "c");

  // Until: the left operand before the right one, also when ids say
  // otherwise (a formula built in code).
  const Formula until = make_formula(Until{{0, 1}, task(5, "x"), task(4, "y")});
  std::string u;
  traverse(until, Kinds{u});
  CHECK(u == "UT5T4");
  CHECK(tasks(until).front()->id == 4);  // tasks() sorts by id

  // A single leaf, and the empty formula.
  std::string leaf;
  traverse(make_formula(TrueFormula{}), Kinds{leaf});
  CHECK(leaf == "1");
  std::string none;
  traverse(Formula{}, Kinds{none});
  CHECK(none.empty());
}

TEST_CASE("traverse prunes where the visitor returns true",
          "[formula][traverse]") {
  // Skip the operands of every F: only the tasks outside an F are reached.
  const Formula f =
      parse_formula("T(0, a, {}) && F[0,3] T(0, b, {}) && G[0,1] T(0, c, {})");
  std::vector<std::string> labels;
  int visited = 0;
  traverse(f, Overloaded{[&](const Eventually&) {
                           ++visited;
                           return true;
                         },
                         [&](const Task& t) {
                           ++visited;
                           labels.push_back(t.label);
                           return false;
                         },
                         [&](const auto&) {
                           ++visited;
                           return false;
                         }});
  CHECK(labels == std::vector<std::string>{"a", "c"});
  CHECK(visited == 5);  // &&, a, F, G, c
}

TEST_CASE("traverse follows deep nesting", "[formula][traverse]") {
  Formula f = task(0, "leaf");
  for (int i = 0; i < 1000; ++i)
    f = i % 2 ? f_op(0, 1, f) : and_op({f, make_formula(TrueFormula{})});
  int nodes = 0;
  int tasks_seen = 0;
  traverse(f, [&](const auto& n) {
    ++nodes;
    if constexpr (std::is_same_v<std::decay_t<decltype(n)>, Task>) ++tasks_seen;
  });
  // 1000 operators, 500 `true`s and the task.
  CHECK(nodes == 1501);
  CHECK(tasks_seen == 1);

  std::vector<std::string> children;
  for_each_child(*parse_formula("T(0, a, {}) U[0,2] T(0, b, {})"),
                 [&](const Formula& c) {
                   children.push_back(std::get<Task>(c->value).label);
                 });
  CHECK(children == std::vector<std::string>{"a", "b"});
  int leaf_children = 0;
  for_each_child(*task(0, "x"), [&](const Formula&) { ++leaf_children; });
  CHECK(leaf_children == 0);
}
