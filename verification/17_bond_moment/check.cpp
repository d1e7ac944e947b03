// Case 17: the bond moment (model.rotation_constraint = "bond_moment", MODEL.md "bond moment"):
// a bonded pair under an imposed relative rotation carries the analytic bending and twisting
// moments; a cantilever of bonded elements bent by a rotation imposed at its tip takes the
// closed form of a beam in pure bending (README.md).
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "rockdem/model/stability.hpp"
#include "verify.hpp"

using rockdem::RotationConstraint;
using rockdem::Vec3;

namespace {

// The bonded pair along x held in place, element 1 turned by `step` (rad, a vector) every time
// step for `steps` steps: the bond moment on element 0, (M_0 - M_1) / 2 (the moment r0 n x fs
// of eq. 19 is the same on both and drops out), after the last step.
Vec3 imposed_turn(const rockdem::CaseConfig& cfg, const Vec3& step, long steps) {
  rockdem::Simulation sim = verif::make_pair(cfg, Vec3::UnitX(), true, 1e12);
  const std::vector<Vec3> at = {sim.el.u[0], sim.el.u[1]};
  for (long n = 0; n < steps; ++n) {
    for (int e = 0; e < 2; ++e) {
      sim.el.u[e] = sim.el.u_prev[e] = at[e];
      sim.el.v[e] = sim.el.omega[e] = Vec3::Zero();
    }
    sim.el.phi[0] = sim.el.phi_prev[0] = Vec3::Zero();
    sim.el.phi_prev[1] = static_cast<double>(n) * step;
    sim.el.phi[1] = static_cast<double>(n + 1) * step;
    rockdem::advance(sim);
  }
  return 0.5 * (sim.el.moment[0] - sim.el.moment[1]);
}

struct Beam {
  double moment;        // mean |bending moment| of the bonds, N m
  double moment_spread; // largest deviation of a bond's |moment| from the mean, relative
  double deflection;    // tip displacement along y, m
  double rotation_error;  // largest |phi_k - k Phi / N| of the inner elements, rad
  double speed;         // largest element speed at the end, m/s
};

// A chain of N + 1 elements along x, element 0 clamped (position and rotation reset every
// step), the tip's rotation about z imposed on a smooth ramp to Phi over `ramp` steps, then
// held for `hold` steps; the tip is free to move.
Beam cantilever(const rockdem::CaseConfig& cfg, int N, double Phi, long ramp, long hold) {
  const double r0 = cfg.material.r0;
  std::vector<Vec3> pos;
  std::vector<std::pair<int, int>> bonds;
  for (int k = 0; k <= N; ++k) pos.emplace_back(2.0 * r0 * k, 0, 0);
  for (int k = 0; k < N; ++k) bonds.push_back({k, k + 1});
  rockdem::Simulation sim =
      rockdem::make_simulation(cfg, pos, bonds, std::vector<double>(N, 1e12), false);
  auto target = [&](long n) {  // the tip's rotation at step n, rad
    const double s = std::min(1.0, static_cast<double>(n) / static_cast<double>(ramp));
    return Phi * 0.5 * (1.0 - std::cos(M_PI * s));
  };
  for (long n = 0; n < ramp + hold; ++n) {
    sim.el.u[0] = sim.el.u_prev[0] = pos[0];
    sim.el.v[0] = sim.el.omega[0] = sim.el.phi[0] = sim.el.phi_prev[0] = Vec3::Zero();
    sim.el.phi_prev[N] = Vec3(0, 0, target(n));
    sim.el.phi[N] = Vec3(0, 0, target(n + 1));
    sim.el.omega[N] = Vec3::Zero();
    rockdem::advance(sim);
  }
  Beam b{0, 0, sim.el.u[N].y(), 0, 0};
  if (sim.pairs.moments) {  // under another reading the bonds carry no moment
    for (int k = 0; k < N; ++k) b.moment += sim.pairs.bend[k].norm() / N;
    for (int k = 0; k < N; ++k)
      b.moment_spread = std::max(b.moment_spread, std::fabs(sim.pairs.bend[k].norm() / b.moment - 1.0));
  }
  for (int k = 1; k < N; ++k)
    b.rotation_error = std::max(b.rotation_error, std::fabs(sim.el.phi[k].z() - k * Phi / N));
  for (int k = 0; k <= N; ++k) b.speed = std::max(b.speed, sim.el.v[k].norm());
  return b;
}

void checks(verif::Check& check, const rockdem::CaseConfig& base) {
  rockdem::CaseConfig cfg = base;
  cfg.model.rotation_constraint = RotationConstraint::bond_moment;
  const long steps = static_cast<long>(check.param("turn_steps"));
  const double theta = check.param("theta");
  const Vec3 bend_step(0, theta / steps, 0), twist_step(theta / steps, 0, 0);

  const Vec3 mb = imposed_turn(cfg, bend_step, steps), mt = imposed_turn(cfg, twist_step, steps);
  std::printf("imposed turn %g rad: bending moment %.12g N m (off-axis %.3g), twisting %.12g N m "
              "(off-axis %.3g)\n", theta, mb.y(), Vec3(mb.x(), 0, mb.z()).norm(), mt.x(),
              Vec3(0, mt.y(), mt.z()).norm());
  check.compare("bending_moment", mb.y());
  check.compare("bending_moment_off_axis", Vec3(mb.x(), 0, mb.z()).norm());
  check.compare("twisting_moment", mt.x());
  check.compare("twisting_moment_off_axis", Vec3(0, mt.y(), mt.z()).norm());

  const int N = static_cast<int>(check.param("beam_bonds"));
  const double Phi = check.param("beam_tip_rotation");
  rockdem::CaseConfig beam_cfg = cfg;
  beam_cfg.material.hr = check.param("beam_hr");
  {  // the beam's damping is raised to settle it; its step must stay below the bound
    std::vector<Vec3> pos;
    std::vector<std::pair<int, int>> bonds;
    for (int k = 0; k <= N; ++k) pos.emplace_back(2.0 * cfg.material.r0 * k, 0, 0);
    for (int k = 0; k < N; ++k) bonds.push_back({k, k + 1});
    const double bound = rockdem::stability_bound(pos, bonds, beam_cfg.material, beam_cfg.walls, {}, true).dt;
    std::printf("beam: stability bound %.4g s, time step %.4g s\n", bound, beam_cfg.loading.dt);
    if (!(beam_cfg.loading.dt < bound)) throw std::runtime_error("beam: time step not below the stability bound");
  }
  const long ramp = static_cast<long>(check.param("beam_ramp_steps"));
  const long hold = static_cast<long>(check.param("beam_hold_steps"));
  const Beam b = cantilever(beam_cfg, N, Phi, ramp, hold);
  std::printf("beam of %d bonds, tip rotation %g rad: moment %.9g N m (spread %.2e), tip "
              "deflection %.9g m, inner rotations off by %.2e rad, largest speed %.2e m/s\n",
              N, Phi, b.moment, b.moment_spread, b.deflection, b.rotation_error, b.speed);
  check.compare("beam_moment", b.moment);
  check.compare("beam_moment_spread", b.moment_spread);
  check.compare("beam_tip_deflection", b.deflection);
  check.compare("beam_rotation_error", b.rotation_error);

  // negative controls: kr 1% off; the same runs without the bond moment (rotation_constraint
  // none: the pair carries no moment, the chain is a mechanism)
  rockdem::CaseConfig off = cfg, none = cfg;
  off.material.kr *= 1.01;
  none.model.rotation_constraint = RotationConstraint::none;
  check.control("bending_moment", imposed_turn(off, bend_step, steps).y());
  check.control("twisting_moment", imposed_turn(off, twist_step, steps).x());
  check.control("twisting_moment", imposed_turn(none, twist_step, steps).x());
  rockdem::CaseConfig beam_off = beam_cfg, beam_none = beam_cfg;
  beam_off.material.kr *= 1.01;
  beam_none.model.rotation_constraint = RotationConstraint::none;
  check.control("beam_moment", cantilever(beam_off, N, Phi, ramp, hold).moment);
  check.control("beam_tip_deflection", cantilever(beam_none, N, Phi, ramp, hold).deflection);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "17_bond_moment", checks); }
