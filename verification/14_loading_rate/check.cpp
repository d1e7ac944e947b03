// Case 14: loading rate. A small damped bonded fcc block compressed by the walls beyond its
// peak at the paper's strain rate and at half of it: the peak stresses agree within 2%
// (quasi-static regime); 50 times faster they do not (README.md).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

struct Peak {
  double stress = 0.0, strain = 0.0;  // largest wall stress (top wall / envelope area), its strain
  double strain_end = 0.0;            // strain when the run stopped
  long steps = 0, broken = 0;
  double seconds = 0.0;
};

// Compress the block at `rate` until the stress has fallen below `drop` x the peak (or the
// strain reaches `max_strain`). Stress and strain as in the runner's headline numbers
// (stress_area = envelope, strain_definition = wall_gap), read every step.
Peak run(rockdem::CaseConfig cfg, const std::array<int, 3>& grid, double rate, double drop,
         double max_strain) {
  const auto t0 = std::chrono::steady_clock::now();
  cfg.loading.strain_rate = rate;
  const rockdem::FccBlock blk = rockdem::fcc_block(grid, cfg.material.r0);
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, blk.positions, blk.bonds, std::vector<double>(blk.bonds.size(), cfg.material.c), true);
  const double area = sim.ref.area_envelope, gap0 = sim.ref.gap0;
  const std::size_t ne = blk.positions.size();
  Peak p;
  for (;;) {
    rockdem::advance(sim);
    ++p.steps;
    double f_top = 0.0;
    for (std::size_t e = 0; e < ne; ++e) f_top -= sim.wall_contacts[1].f[e].z();
    const double stress = f_top / area;
    const double strain = (gap0 - (sim.walls[1].z - sim.walls[0].z)) / gap0;
    if (stress > p.stress) {
      p.stress = stress;
      p.strain = strain;
    }
    p.strain_end = strain;
    if ((p.stress > 0.0 && stress < drop * p.stress) || strain > max_strain) break;
  }
  for (std::size_t q = 0; q < sim.pairs.size(); ++q)
    if (sim.pairs.state[q] != rockdem::PairState::bonded) ++p.broken;
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("rate %.3g /s: %zu elements, peak %.6g Pa at strain %.6g, stopped at %.6g after "
              "%ld steps, %ld bonds broken, %.2f s\n",
              rate, ne, p.stress, p.strain, p.strain_end, p.steps, p.broken, p.seconds);
  return p;
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const std::array<int, 3> grid = check.grid("grid");
  const double rate = check.param("strain_rate"), drop = check.param("drop_fraction");
  const double max_strain = check.param("max_strain");

  const Peak a = run(cfg, grid, rate, drop, max_strain);
  const Peak b = run(cfg, grid, check.param("slow_factor") * rate, drop, max_strain);
  check.compare("peak_stress_ratio_half_over_rate", b.stress / a.stress);
  check.compare("strain_at_peak_ratio_half_over_rate", b.strain / a.strain);
  // the same two comparisons as rows of the peak values themselves (for the report): the
  // half rate's peak measured against the paper rate's, with the ratio's tolerance
  const verif::Tol ts = check.tol("peak_stress_ratio_half_over_rate");
  const verif::Tol te = check.tol("strain_at_peak_ratio_half_over_rate");
  check.compare("peak_stress_half_rate_vs_rate_pa", b.stress, {a.stress, ts.abs_tol, 0.0});
  check.compare("strain_at_peak_half_rate_vs_rate", b.strain, {a.strain, te.abs_tol, 0.0});
  const double Ta = check.param("axial_period");
  std::printf("time to peak / lowest excited period T_a = %.4g s: %.0f (rate), %.0f (half rate)\n",
              Ta, a.strain / rate / Ta, b.strain / (check.param("slow_factor") * rate) / Ta);

  // negative control: 50x the rate, its peak against the paper rate's
  const Peak c = run(cfg, grid, check.param("fast_factor") * rate, drop, max_strain);
  check.control("peak_stress_ratio_half_over_rate", c.stress / a.stress);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "14_loading_rate", checks); }
