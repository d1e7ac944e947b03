// Case 01: two bonded elements, undamped normal oscillation (README.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "verify.hpp"

using rockdem::Vec3;

namespace {
struct Measured {
  double period, amplitude, energy_fluctuation, energy_drift;
};

Measured run(const rockdem::CaseConfig& cfg, double v_rel, int steps) {
  rockdem::Simulation sim = verif::make_pair(cfg, Vec3::UnitX(), true, 1e12);
  verif::set_velocity(sim, 0, Vec3(-0.5 * v_rel, 0, 0));
  verif::set_velocity(sim, 1, Vec3(+0.5 * v_rel, 0, 0));
  verif::bonds_at_rest_at_t(sim);
  const double dt = cfg.loading.dt, a = 2.0 * cfg.material.r0;
  std::vector<double> up_crossings, energy, shadow;
  double x_prev = 0.0, amp = 0.0;
  for (int n = 1; n <= steps; ++n) {
    rockdem::advance(sim);
    const double x = (sim.el.u[1] - sim.el.u[0]).norm() - a;  // x at t_n = n dt
    if (x_prev < 0.0 && x >= 0.0)  // upward zero crossing, linear interpolation
      up_crossings.push_back((n - 1 + x_prev / (x_prev - x)) * dt);
    x_prev = x;
    amp = std::max(amp, std::fabs(x));
    const rockdem::Observation o = rockdem::observe(sim);
    energy.push_back(o.kinetic_translation + o.kinetic_rotation + o.elastic_stored);
    // the leapfrog's exact invariant for a linear spring: KE(t + dt/2) + kn x(t) x(t + dt) / 2
    const double x_old = (sim.el.u_prev[1] - sim.el.u_prev[0]).norm() - a;
    shadow.push_back(o.kinetic_translation + 0.5 * cfg.material.kn * x_old * x);
  }
  Measured m{};
  m.period = (up_crossings.back() - up_crossings.front()) / (up_crossings.size() - 1.0);
  m.amplitude = amp;
  const auto [lo, hi] = std::minmax_element(energy.begin(), energy.end());
  m.energy_fluctuation = (*hi - *lo) / (*hi + *lo);
  // secular drift: the invariant at the end against the start
  m.energy_drift = (shadow.back() - shadow.front()) / shadow.front();
  return m;
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double v_rel = check.param("v_rel");
  const int steps = static_cast<int>(check.param("steps"));

  const Measured m = run(cfg, v_rel, steps);
  check.compare("period", m.period);
  check.compare("amplitude", m.amplitude);
  check.compare("energy_fluctuation", m.energy_fluctuation);
  check.compare("energy_drift", m.energy_drift);

  // negative control: kn 1% too stiff, compared with the expectations for the nominal kn
  rockdem::CaseConfig wrong = cfg;
  wrong.material.kn *= 1.01;
  const Measured w = run(wrong, v_rel, steps);
  check.control("period", w.period);
  check.control("amplitude", w.amplitude);
  check.control("energy_fluctuation", w.energy_fluctuation);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "01_pair_normal_oscillation", checks); }
