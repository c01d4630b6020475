#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "catlas/milp.hpp"
#include "catlas/solver.hpp"
#include "temp_dir.hpp"

using namespace catlas;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using catlas_test::TempDir;

// Runs the stand-alone cbc program on `file` and returns the objective it
// prints ("Objective value: ..."); its solution goes to `solution`.
double cbc_objective(const std::string& file, const std::string& extra,
                     const std::string& solution) {
  std::string log = solution + ".log";
  std::string cmd = "cbc '" + file + "' " + extra + " -solve -solu '" +
                    solution + "' -quit > '" + log + "' 2>&1";
  REQUIRE(std::system("command -v cbc > /dev/null 2>&1") == 0);
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::string text = read_text(log);
  INFO(text);
  // A MIP prints "Objective value: v", an LP or empty model "Optimal -
  // objective value v".
  for (std::string key : {"Objective value:", "Optimal - objective value"}) {
    auto at = text.find(key);
    if (at != std::string::npos) return std::stod(text.substr(at + key.size()));
  }
  FAIL("no objective value in the cbc output");
  return 0;
}

// max 3a + 2b + 4c + d + 5 (offset), with a ranged row, an equality, a
// fixed binary, a free column, a column in no row and awkward names.
MilpModel writer_model(Sense sense) {
  MilpModel m;
  int a = m.add_variable("x[e=q1>q46,g=a,k=3]", VarType::kInteger, 0, 10, 3);
  int b = m.add_variable("b", VarType::kInteger, -3, kInf, 2);
  int c = m.add_variable("with space", VarType::kBinary, 0, 1, 4);
  int d = m.add_variable("d", VarType::kContinuous, -kInf, kInf, 1);
  int f = m.add_variable("fixed", VarType::kBinary, 1, 1, -1);
  m.add_variable("lone", VarType::kContinuous, 0, 5, 1);
  m.add_variable("free", VarType::kInteger, 0, 4, 0);  // LP keyword, no row
  m.add_row("cap", LinExpr().add(a, 1).add(b, 1).add(c, 2), -kInf, 7.5);
  m.add_row("range", LinExpr().add(a, 1).add(b, -1), -2, 1);
  m.add_row("link", LinExpr().add(d, 1).add(a, -0.5).add(f, 1), 0, 0);
  m.add_row("obj", LinExpr().add(d, 1), -100, 100);  // clashes with "obj"
  m.add_row("nothing", LinExpr(), -1, 1);
  m.add_row("loose", LinExpr().add(b, 1), -kInf, kInf);
  m.set_sense(sense);
  m.set_objective_offset(5);
  return m;
}

}  // namespace

TEST_CASE("add_row merges duplicate columns and drops zeros", "[milp]") {
  MilpModel m;
  int x = m.add_variable("x", VarType::kContinuous, 0, 1);
  int y = m.add_variable("y", VarType::kContinuous, 0, 1);
  int z = m.add_variable("z", VarType::kContinuous, 0, 1);
  LinExpr e;
  e.terms = {{z, 1}, {x, 2}, {y, 0}, {z, 3}, {x, -2}, {y, 1.5}};
  int r = m.add_row("r", e, -1, 4);
  CHECK(r == 0);
  const Row& row = m.rows()[0];
  CHECK(row.index == std::vector<int>{y, z});
  CHECK(row.coef == std::vector<double>{1.5, 4});
  CHECK(row.lo == -1);
  CHECK(row.hi == 4);
  CHECK(m.num_rows() == 1);
  // Already in column order (no sort): duplicates still merge.
  LinExpr sorted;
  sorted.terms = {{x, 1}, {x, 2}, {y, 0}, {z, -1}, {z, 1}};
  m.add_row("sorted", sorted, 0, 1);
  CHECK(m.rows()[1].index == std::vector<int>{x});
  CHECK(m.rows()[1].coef == std::vector<double>{3});
}

TEST_CASE("num_integer counts integer and binary columns", "[milp]") {
  MilpModel m;
  m.add_variable("a", VarType::kContinuous, 0, 1);
  int b = m.add_variable("b", VarType::kBinary, -3, 7);
  m.add_variable("c", VarType::kInteger, 0, 9);
  CHECK(m.num_integer() == 2);
  CHECK(m.variable(b).lb == 0);  // binary bounds clipped to [0, 1]
  CHECK(m.variable(b).ub == 1);
}

TEST_CASE("objective_value and max_violation", "[milp]") {
  MilpModel m;
  int x = m.add_variable("x", VarType::kInteger, 0, 4, 2);
  int y = m.add_variable("y", VarType::kContinuous, -1, 1, -3);
  m.add_row("r", LinExpr().add(x, 1).add(y, 2), 1, 3);
  m.set_objective_offset(0.5);
  CHECK(m.objective_value({2, 0.5}) == Approx(2 * 2 - 3 * 0.5 + 0.5));
  CHECK(m.max_violation({2, 0.5}) == 0);              // 2 + 1 = 3 <= 3
  CHECK(m.max_violation({1, -0.25}) == Approx(0.5));  // row: 0.5 < 1
  CHECK(m.max_violation({3, 0}) == 0);
  CHECK(m.max_violation({3, 1.5}) == Approx(3));      // row 6 > 3; y > 1 by 0.5
  CHECK(m.max_violation({5, -1}) == Approx(1));       // x > 4 by 1
  CHECK(m.max_violation({2.25, 0}) == Approx(0.25));  // integrality
}

TEST_CASE("validate_names reports duplicates", "[milp]") {
  MilpModel m;
  int x = m.add_variable("x", VarType::kContinuous, 0, 1);
  m.add_variable("y", VarType::kContinuous, 0, 1);
  m.add_row("x", LinExpr().add(x, 1), 0, 1);  // rows are another namespace
  CHECK_NOTHROW(m.validate_names());
  m.add_row("r", LinExpr().add(x, 1), 0, 1);
  m.add_row("r", LinExpr().add(x, 1), 0, 1);
  CHECK_THROWS_WITH(m.validate_names(), Catch::Contains("'r'"));
  MilpModel v;
  v.add_variable("dup", VarType::kContinuous, 0, 1);
  v.add_variable("dup", VarType::kInteger, 0, 1);
  CHECK_THROWS_AS(v.validate_names(), InternalError);
}

TEST_CASE("LP and MPS files solve in the cbc program like the library",
          "[milp]") {
  TempDir dir;
  for (Sense sense : {Sense::kMaximize, Sense::kMinimize}) {
    MilpModel m = writer_model(sense);
    SolverOptions options;
    options.time_limit_s = 10;
    options.mip_gap = 0;
    SolveResult r = make_cbc_solver()->solve(m, options);
    REQUIRE(r.status == SolveStatus::kOptimal);
    // d = a/2 - 1, so the objective is 3.5a + 2b + 4c - 2 + lone + 5 with
    // a + b + 2c <= 7 and a - 1 <= b <= a + 2.
    // max: a=4 b=3 c=0 lone=5: 14 + 6 - 2 + 5 + 5 = 28
    // min: a=0 b=-1 c=0 lone=0: -2 - 2 + 5 = 1
    double expected = sense == Sense::kMaximize ? 28 : 1;
    CHECK(r.objective == Approx(expected));

    write_lp(m, dir.file("m.lp"));
    std::string lp = read_text(dir.file("m.lp"));
    CHECK(lp.find(sense == Sense::kMaximize ? "Maximize" : "Minimize") !=
          std::string::npos);
    CHECK(cbc_objective(dir.file("m.lp"), "", dir.file("lp.sol")) ==
          Approx(expected));
    // Names CoinLpIO rejects are rewritten, and it read ours (no defaults).
    std::string sol = read_text(dir.file("lp.sol"));
    CHECK(sol.find("x(e_q1_q46,g_a,k_3)") != std::string::npos);
    CHECK(sol.find("with_space") != std::string::npos);

    write_mps(m, dir.file("m.mps"));
    std::string mps = read_text(dir.file("m.mps"));
    CHECK(mps.find(sense == Sense::kMaximize
                       ? "OBJSENSE\n    MAX"
                       : "OBJSENSE\n    MIN") != std::string::npos);
    CHECK(mps.find("RANGES") != std::string::npos);
    // CoinMpsIO ignores OBJSENSE ("MAX found after OBJSENSE - Coin
    // ignores"): the cbc program needs -max.
    std::string extra = sense == Sense::kMaximize ? "-max" : "";
    CHECK(cbc_objective(dir.file("m.mps"), extra, dir.file("mps.sol")) ==
          Approx(expected));
    sol = read_text(dir.file("mps.sol"));
    CHECK(sol.find("x[e=q1>q46,g=a,k=3]") != std::string::npos);
    CHECK(sol.find("with_space") != std::string::npos);
  }
}

TEST_CASE("MPS integer columns carry explicit bounds", "[milp]") {
  TempDir dir;
  MilpModel m;
  int x = m.add_variable("x", VarType::kInteger, 0, kInf, 1);
  int y = m.add_variable("y", VarType::kInteger, -2, 6, 1);
  m.add_row("r", LinExpr().add(x, 1).add(y, 1), -kInf, 10.5);
  m.set_sense(Sense::kMaximize);
  write_mps(m, dir.file("i.mps"));
  std::string mps = read_text(dir.file("i.mps"));
  CHECK(mps.find(" LO bnd x 0\n PL bnd x\n") != std::string::npos);
  CHECK(mps.find(" LO bnd y -2\n UP bnd y 6\n") != std::string::npos);
  CHECK(mps.find("'INTORG'") != std::string::npos);
  // Read as binary, x would give 1 + 6: x is really unbounded above.
  CHECK(cbc_objective(dir.file("i.mps"), "-max", dir.file("i.sol")) ==
        Approx(10));
}

TEST_CASE("writers fail with io.write on an unwritable path", "[milp]") {
  MilpModel m;
  m.add_variable("x", VarType::kContinuous, 0, 1, 1);
  std::string path = "/nonexistent-dir-catlas/model.lp";
  for (auto writer : {&write_lp, &write_mps}) {
    try {
      writer(m, path);
      FAIL("no exception");
    } catch (const InputError& e) {
      CHECK(e.id() == "io.write");
      CHECK(std::string(e.what()).find(path) != std::string::npos);
    }
  }
}

TEST_CASE("writers handle a model without columns", "[milp]") {
  TempDir dir;
  MilpModel m;
  m.set_objective_offset(4);
  m.set_sense(Sense::kMinimize);
  write_lp(m, dir.file("e.lp"));
  CHECK(cbc_objective(dir.file("e.lp"), "", dir.file("e.sol")) == Approx(4));
  write_mps(m, dir.file("e.mps"));
  std::string mps = read_text(dir.file("e.mps"));
  CHECK(mps.find("rhs obj -4") != std::string::npos);
  CHECK(cbc_objective(dir.file("e.mps"), "", dir.file("e.sol")) == Approx(4));
}
