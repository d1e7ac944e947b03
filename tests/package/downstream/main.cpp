// Reads a case through the installed library and prints what the paper fixes from Table 2
// (kr = 2 r0 ks, I0 = 2/5 m0 r0^2) and the case's stability bound; then runs a small block of
// it into a run folder that does not exist yet (argv[2]), which run_case makes.
#include <cstdio>
#include <string>

#include "rockdem/io/case_file.hpp"
#include "rockdem/io/run.hpp"
#include "rockdem/kernel/stability.hpp"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const rockdem::CaseConfig c = rockdem::read_case_file(argv[1]);
  std::printf("kr %.17g\nI0 %.17g\nbound %.17g\n", c.material.kr, c.material.I0(),
              rockdem::stable_time_step(c));
  const rockdem::CaseConfig small = rockdem::read_case_file(
      argv[1], {"sample.grid=[3, 3, 5]", "loading.final_strain=0.0001", "output.snapshot_strains=[0.0001]"});
  rockdem::RunOptions opt;
  opt.out_dir = std::string(argv[2]) + "/made/by/run_case";
  const rockdem::RunResult r = rockdem::run_case(small, opt);
  std::printf("steps %ld\ntotal %ld\n", r.steps, small.total_steps());
  return r.status == rockdem::RunStatus::completed ? 0 : 1;
}
