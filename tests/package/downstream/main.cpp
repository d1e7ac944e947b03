// A program built on the installed library through its facade header alone: reads a case and
// prints what the paper fixes from Table 2 (kr = 2 r0 ks, I0 = 2/5 m0 r0^2) and the case's
// stability bound; steps a small block of it, saves it and continues a copy loaded from the
// file, printing whether the two end in the same bits; runs the block into a run folder that
// does not exist yet (argv[2]/made/by/run_into_folder).
#include <cstdio>
#include <cstring>
#include <string>

#include "rockdem/rockdem.hpp"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const rockdem::CaseConfig c = rockdem::read_case(argv[1]);
  std::printf("kr %.17g\nI0 %.17g\nbound %.17g\n", c.material.kr, c.material.I0(), rockdem::time_step_bound(c));
  const rockdem::CaseConfig small = rockdem::read_case(
      argv[1], {"sample.grid=[3, 3, 5]", "loading.final_strain=0.0001", "output.snapshot_strains=[0.0001]"});
  rockdem::SimulationHandle sim(small, 2);
  sim.advance(300);
  const std::string saved = std::string(argv[2]) + "/sim.bin";
  sim.save(saved);
  sim.advance(300);
  rockdem::SimulationHandle copy = rockdem::SimulationHandle::load(saved, small, 1);
  copy.advance(300);
  const rockdem::Reading r = sim.observe();
  std::printf("step %ld\ntime %.17g\nforce %.17g\nstress %.17g\n", r.step, r.time_s, r.force_top_n, r.stress_pa);
  std::printf("same_bits %d\n",
              copy.step() == sim.step() &&
                  std::memcmp(copy.positions(), sim.positions(), 3 * sizeof(double) * sim.elements()) == 0);
  const rockdem::RunSummary s = rockdem::run_into_folder(small, std::string(argv[2]) + "/made/by/run_into_folder");
  std::printf("status %s\nsteps %ld\ntotal %ld\n", s.status.c_str(), s.steps, small.total_steps());
  return s.status == "completed" ? 0 : 1;
}
