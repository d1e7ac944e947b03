// Case 02: two bonded elements, damped normal motion: log decrement and over-damped decay.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "verify.hpp"

using rockdem::Vec3;

namespace {
// x_n = |d| - 2 r0 after each of `steps` steps from x = 0, relative velocity v_rel.
std::vector<double> response(rockdem::CaseConfig cfg, double h, double v_rel, int steps) {
  cfg.material.hn = h;
  rockdem::Simulation sim = verif::make_pair(cfg, Vec3::UnitX(), true, 1e12);
  verif::set_velocity(sim, 0, Vec3(-0.5 * v_rel, 0, 0));
  verif::set_velocity(sim, 1, Vec3(+0.5 * v_rel, 0, 0));
  verif::bonds_at_rest_at_t(sim);
  std::vector<double> x;
  x.reserve(steps);
  for (int n = 0; n < steps; ++n) {
    rockdem::advance(sim);
    x.push_back((sim.el.u[1] - sim.el.u[0]).norm() - 2.0 * cfg.material.r0);
  }
  return x;
}

// Log decrement: ln(first positive peak / positive peak k+1) / k, the peaks located by a
// parabola through the three samples around each local maximum.
double log_decrement(const std::vector<double>& x, int periods) {
  std::vector<double> peaks;
  for (std::size_t n = 1; n + 1 < x.size() && static_cast<int>(peaks.size()) <= periods; ++n)
    if (x[n] > 0.0 && x[n] >= x[n - 1] && x[n] > x[n + 1]) {
      const double a = x[n - 1], b = x[n], c = x[n + 1];
      peaks.push_back(b + 0.125 * (a - c) * (a - c) / (2.0 * b - a - c));
    }
  if (static_cast<int>(peaks.size()) <= periods) return NAN;
  return std::log(peaks.front() / peaks[periods]) / periods;
}

// Late-time decay rate -d ln x / dt between steps n1 and n2 (over-damped: one real mode left).
double decay_rate(const std::vector<double>& x, int n1, int n2, double dt) {
  if (x[n1] <= 0.0 || x[n2] <= 0.0) return NAN;
  return std::log(x[n1] / x[n2]) / ((n2 - n1) * dt);
}

int sign_changes(const std::vector<double>& x) {
  int c = 0;
  for (std::size_t n = 1; n < x.size(); ++n) c += (x[n] > 0.0) != (x[n - 1] > 0.0);
  return c;
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double dt = cfg.loading.dt, v_rel = check.param("v_rel");
  const double under[] = {0.05, 0.2, 0.5};
  const int periods[] = {4, 2, 1};
  for (int k = 0; k < 3; ++k) {
    const double h = under[k];
    const int steps = static_cast<int>(check.param("steps_underdamped"));
    const std::string q = "log_decrement_h" + std::to_string(h).substr(0, 4);
    check.compare(q, log_decrement(response(cfg, h, v_rel, steps), periods[k]));
    // control: hn 1% too large
    check.control(q, log_decrement(response(cfg, 1.01 * h, v_rel, steps), periods[k]));
  }
  {
    const double h = 1.0;
    const int n1 = static_cast<int>(check.param("overdamped_n1"));
    const int n2 = static_cast<int>(check.param("overdamped_n2"));
    const std::vector<double> x = response(cfg, h, v_rel, n2 + 1);
    check.compare("decay_rate_h1.00", decay_rate(x, n1, n2, dt));
    check.compare("sign_changes_h1.00", sign_changes(x));
    check.control("decay_rate_h1.00", decay_rate(response(cfg, 1.01 * h, v_rel, n2 + 1), n1, n2, dt));
    // the wrong reduced mass (damping ratio h instead of sqrt(2) h) would be critical
    // damping, rate w; the expected value is not that, so this row documents the distinction
    check.control("decay_rate_h1.00", std::sqrt(2.0 * cfg.material.kn / cfg.material.m0));
  }
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "02_pair_normal_damped", checks); }
