// Case 09: energy conservation of an undamped free bonded fcc block from seeded random
// velocities and spins: bounded, no secular drift (README.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

struct Measured {
  double fluctuation;  // max |E_n - mean| / mean
  double drift;        // fitted change over the run of the window means / mean
};

Measured run(const rockdem::CaseConfig& cfg, int grid, long steps, int windows, double v,
             unsigned seed) {
  const double r0 = cfg.material.r0;
  const rockdem::FccBlock b = rockdem::fcc_block({grid, grid, grid}, r0);
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, b.positions, b.bonds, std::vector<double>(b.bonds.size(), 1e12), false);
  verif::Gaussian g(seed);
  const std::size_t ne = b.positions.size();
  std::vector<Vec3> vel(ne);
  Vec3 mean = Vec3::Zero();
  for (auto& x : vel) {
    x = v * Vec3(g(), g(), g());
    mean += x / static_cast<double>(ne);
  }
  for (std::size_t e = 0; e < ne; ++e) {
    verif::set_velocity(sim, static_cast<int>(e), vel[e] - mean);  // zero momentum
    verif::set_angular_velocity(sim, static_cast<int>(e), v / r0 * Vec3(g(), g(), g()));
  }
  verif::bonds_at_rest_at_t(sim);
  const long per = steps / windows;
  std::vector<double> E(steps), wmean(windows, 0.0);
  for (long n = 0; n < steps; ++n) {
    rockdem::advance(sim);
    const rockdem::Observation o = rockdem::observe(sim);
    E[n] = o.kinetic_translation + o.kinetic_rotation + o.elastic_stored;
    wmean[n / per] += E[n] / per;
  }
  double all = 0.0;
  for (double x : E) all += x / steps;
  Measured m{0.0, 0.0};
  for (double x : E) m.fluctuation = std::max(m.fluctuation, std::fabs(x - all) / all);
  // least-squares line through the window means; its change from the first to the last window
  std::vector<double> window(windows);
  for (int k = 0; k < windows; ++k) window[k] = k;
  m.drift = verif::line_fit(window, wmean).slope * (windows - 1) / all;
  return m;
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const int grid = static_cast<int>(check.param("grid"));
  const long steps = static_cast<long>(check.param("steps"));
  const int windows = static_cast<int>(check.param("windows"));
  const double v = check.param("v");
  const unsigned seed = static_cast<unsigned>(check.param("seed"));
  const auto t0 = std::chrono::steady_clock::now();
  const Measured m = run(cfg, grid, steps, windows, v, seed);
  std::printf("run: %.2f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  check.compare("energy_fluctuation", m.fluctuation);
  check.compare("energy_drift", m.drift);
  // negative control: a trace of damping (hn = hs = hr = 1e-4) must show as drift
  rockdem::CaseConfig wrong = cfg;
  wrong.material.hn = wrong.material.hs = wrong.material.hr = check.param("control_h");
  // (over a tenth of the run, to save time: the decay is e-fold within it)
  check.control("energy_drift", run(wrong, grid, steps / 10, windows, v, seed).drift);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "09_energy_conservation", checks); }
