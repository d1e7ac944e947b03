// Case 08: impact of an unbonded element on an element and on a wall: coefficient of
// restitution and contact duration against the linear spring-dashpot oscillator.
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>

#include "verify.hpp"

using rockdem::Vec3;

namespace {
struct Impact {
  double restitution, duration;
};

// The overlap after each step; the contact interval by linear interpolation of its sign
// changes; restitution from the separating over the approaching normal velocity.
template <class Overlap, class NormalVelocity>
Impact collide(rockdem::Simulation& sim, Overlap overlap, NormalVelocity vn, int max_steps) {
  const double dt = sim.cfg.loading.dt, v_in = vn();
  double prev = overlap(), t_in = NAN, t_out = NAN;
  for (int n = 1; n <= max_steps && std::isnan(t_out); ++n) {
    rockdem::advance(sim);
    const double o = overlap();
    if (prev <= 0.0 && o > 0.0 && std::isnan(t_in)) t_in = (n - 1 + prev / (prev - o)) * dt;
    if (prev > 0.0 && o <= 0.0 && !std::isnan(t_in)) t_out = (n - 1 + prev / (prev - o)) * dt;
    prev = o;
  }
  rockdem::advance(sim);  // one more step: no force acts once apart
  return {-vn() / v_in, t_out - t_in};
}

Impact pair_impact(rockdem::CaseConfig cfg, double h, double v, double gap, int max_steps) {
  cfg.material.hn = h;
  rockdem::Simulation sim = verif::make_pair(cfg, Vec3::UnitX(), false, 0.0, gap);
  verif::set_velocity(sim, 0, Vec3(+0.5 * v, 0, 0));
  verif::set_velocity(sim, 1, Vec3(-0.5 * v, 0, 0));
  const double a = 2.0 * cfg.material.r0;
  return collide(sim, [&] { return a - (sim.el.u[1] - sim.el.u[0]).norm(); },
                 [&] { return sim.el.v[0].x() - sim.el.v[1].x(); }, max_steps);
}

Impact wall_impact(rockdem::CaseConfig cfg, double h, double v, double gap, int max_steps) {
  cfg.material.hn = h;
  rockdem::Simulation sim =
      rockdem::make_simulation(cfg, {Vec3::Zero()}, {}, {}, false);
  sim.walls[0] = rockdem::Wall{-cfg.material.r0 - gap, 0.0, -1.0};  // still bottom wall
  verif::set_velocity(sim, 0, Vec3(0, 0, -v));
  const double zw = sim.walls[0].z, r0 = cfg.material.r0;
  return collide(sim, [&] { return r0 - (sim.el.u[0].z() - zw); },
                 [&] { return -sim.el.v[0].z(); }, max_steps);
}

std::string tag(double h) { return std::to_string(h).substr(0, 4); }

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double v = check.param("v"), gap = check.param("gap");
  const int max_steps = static_cast<int>(check.param("max_steps"));
  rockdem::CaseConfig stiff = cfg;
  stiff.material.kn *= 1.01;
  using Run = Impact (*)(rockdem::CaseConfig, double, double, double, int);
  auto impacts = [&](const std::string& where, Run impact, std::initializer_list<double> damping) {
    for (double h : damping) {
      const std::string at = "_h" + tag(h);
      const Impact r = impact(cfg, h, v, gap, max_steps);
      check.compare(where + "_restitution" + at, r.restitution);
      check.compare(where + "_duration" + at, r.duration);
      // negative controls: hn 1% too large for the restitution, kn 1% too stiff for the duration
      check.control(where + "_restitution" + at, impact(cfg, 1.01 * h, v, gap, max_steps).restitution);
      check.control(where + "_duration" + at, impact(stiff, h, v, gap, max_steps).duration);
    }
  };
  impacts("pair", pair_impact, {0.05, 0.2, 0.5});
  impacts("wall", wall_impact, {0.05, 0.2, 0.5, 0.7});
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "08_impact_restitution", checks); }
