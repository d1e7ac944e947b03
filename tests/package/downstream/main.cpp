// Reads a case through the installed library and prints what the paper fixes from Table 2
// (kr = 2 r0 ks, I0 = 2/5 m0 r0^2) and the case's stability bound.
#include <cstdio>

#include "rockdem/io/case_file.hpp"
#include "rockdem/kernel/stability.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const rockdem::CaseConfig c = rockdem::read_case_file(argv[1]);
  std::printf("kr %.17g\nI0 %.17g\nbound %.17g\n", c.material.kr, c.material.I0(),
              rockdem::stable_time_step(c));
  return 0;
}
