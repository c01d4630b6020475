// Uses the installed catlas library; exits 0 when the answers are right.
// It touches the three parts with external dependencies: the headers (Eigen,
// nlohmann-json), the LOMAP reader (yaml-cpp) and the CBC backend.
#include <catlas/environment.hpp>
#include <catlas/lomap.hpp>
#include <catlas/milp.hpp>
#include <catlas/solver.hpp>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

// q0 -(2)-> q1 -(1)-> q2, q0 -(5)-> q2; q3 is isolated.
constexpr const char* kLomap = R"(!Ts
directed: true
graph:
  nodes:
    q0: {prop: !!set {base: null}}
    q1:
    q2:
    q3:
  edges:
  - [q0, q1, {weight: 2}]
  - [q1, q2, {weight: 1}]
  - [q0, q2, {weight: 5}]
)";

int fail(const char* what) {
  std::fprintf(stderr, "consumer: wrong %s\n", what);
  return 1;
}

}  // namespace

int main() {
  catlas::Environment env = catlas::parse_lomap(kLomap, "consumer.yaml");
  if (env.num_states() != 4 || env.states_with_label("base").size() != 1)
    return fail("LOMAP environment");
  if (catlas::shortest_times(env, {0}) != std::vector<int>{0, 2, 3, -1})
    return fail("shortest times");

  // max 2x + 3y  s.t.  x + 2y <= 4,  x, y integer in [0, 3]: 7 at (2, 1).
  catlas::MilpModel model;
  int x = model.add_variable("x", catlas::VarType::kInteger, 0, 3, 2);
  int y = model.add_variable("y", catlas::VarType::kInteger, 0, 3, 3);
  model.add_row("r", catlas::LinExpr{}.add(x, 1).add(y, 2), -catlas::kInf, 4);
  model.set_sense(catlas::Sense::kMaximize);
  catlas::SolveResult result =
      catlas::make_cbc_solver()->solve(model, catlas::SolverOptions{});
  if (result.status != catlas::SolveStatus::kOptimal ||
      std::fabs(result.objective - 7) > 1e-6)
    return fail("MILP solution");
  std::printf("consumer: ok\n");
  return 0;
}
