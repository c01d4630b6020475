// Uses the installed catlas library; exits 0 when the answers are right.
#include <catlas/environment.hpp>
#include <cstdio>
#include <vector>

int main() {
  // q0 -(2)-> q1 -(1)-> q2, and q0 -(5)-> q2; q3 is unreachable.
  catlas::Environment env({{"q0", {}, {}, {}},
                           {"q1", {}, {}, {}},
                           {"q2", {}, {}, {}},
                           {"q3", {}, {}, {}}},
                          {{0, 1, 2}, {1, 2, 1}, {0, 2, 5}});
  std::vector<int> times = catlas::shortest_times(env, {0});
  if (times != std::vector<int>{0, 2, 3, -1}) {
    std::fprintf(stderr, "consumer: wrong shortest times\n");
    return 1;
  }
  std::printf("consumer: ok\n");
  return 0;
}
