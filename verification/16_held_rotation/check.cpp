// Case 16: held rotation (model.rotation_constraint, MODEL.md "constrained rotation"): a bonded
// pair's shear mode is a translational spring without rotation, with the analytic period; an
// element keeps spinning freely once its bonds have broken, as each reading says (README.md).
#include <cmath>
#include <cstdio>
#include <vector>

#include "verify.hpp"

using rockdem::RotationConstraint;
using rockdem::Vec3;

namespace {

struct Shear {
  double period;        // s, mean over the upward zero crossings of the relative y
  double max_rotation;  // largest |phi| of either element over the run, rad
};

// A bonded pair along x, element 1 started at v along y: the relative y oscillates in the
// shear mode. Period from linear interpolation of the upward zero crossings of y - mean.
Shear shear_mode(const rockdem::CaseConfig& cfg, double v, long steps) {
  rockdem::Simulation sim = verif::make_pair(cfg, Vec3::UnitX(), true, 1e12);
  verif::set_velocity(sim, 1, Vec3(0, v, 0));
  std::vector<double> y(steps);
  Shear out{0.0, 0.0};
  for (long n = 0; n < steps; ++n) {
    rockdem::advance(sim);
    y[n] = sim.el.u[1].y() - sim.el.u[0].y();
    for (int e = 0; e < 2; ++e) out.max_rotation = std::max(out.max_rotation, sim.el.phi[e].norm());
  }
  double mean = 0.0;
  for (double x : y) mean += x / static_cast<double>(steps);
  std::vector<double> up;  // crossing times in steps
  for (long n = 1; n < steps; ++n)
    if (y[n - 1] - mean < 0.0 && y[n] - mean >= 0.0)
      up.push_back(n - 1 + (mean - y[n - 1]) / (y[n] - y[n - 1]));
  out.period = up.size() > 1 ? (up.back() - up.front()) / (up.size() - 1) * cfg.loading.dt : 0.0;
  return out;
}

struct Spins {
  Vec3 broken_once;   // phi of element 1 (one bond broken, one intact), rad
  Vec3 fully_broken;  // phi of element 0 (its only bond broken), rad
  Vec3 intact;        // phi of element 2 (its only bond intact), rad
};

// Chain 0 - 1 - 2 along x; bond (0, 1) broken with element 0 apart (gap 0.5 r0), bond (1, 2)
// intact at rest. Spins at t - dt/2: element 0 about y, element 1 about x (the axis of its
// intact bond: no slip of its contact point, so nothing resists it), element 2 about z with
// phi(t - dt) = phi(t) (so that its first step's slip on bond (1, 2) is zero: only the
// constraint decides whether it turns).
Spins spins(rockdem::CaseConfig cfg, RotationConstraint c, double w0, long steps) {
  cfg.model.rotation_constraint = c;
  const double r0 = cfg.material.r0;
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, {Vec3(-2.5 * r0, 0, 0), Vec3::Zero(), Vec3(2.0 * r0, 0, 0)}, {{0, 1}, {1, 2}},
      {1e12, 1e12}, false);
  sim.pairs.state[0] = rockdem::PairState::broken;
  rockdem::rebuild_pair_lists(sim);  // the bond counts follow the edited state
  verif::set_angular_velocity(sim, 0, Vec3(0, w0, 0));
  verif::set_angular_velocity(sim, 1, Vec3(w0, 0, 0));
  sim.el.omega[2] = Vec3(0, 0, w0);
  for (long n = 0; n < steps; ++n) rockdem::advance(sim);
  return {sim.el.phi[1], sim.el.phi[0], sim.el.phi[2]};
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double v = check.param("v"), w0 = check.param("omega0");
  const long steps = static_cast<long>(check.param("shear_steps"));
  const long spin_steps = static_cast<long>(check.param("spin_steps"));

  rockdem::CaseConfig held = cfg, free = cfg;
  held.model.rotation_constraint = RotationConstraint::held_while_bonded;
  const Shear h = shear_mode(held, v, steps);
  std::printf("shear mode, held_while_bonded: period %.9g s, max |phi| %.3g rad\n", h.period,
              h.max_rotation);
  check.compare("held_shear_period", h.period);
  check.compare("held_pair_max_rotation", h.max_rotation);
  held.model.rotation_constraint = RotationConstraint::held_until_first_break;
  check.compare("held_shear_period_until_first_break", shear_mode(held, v, steps).period);

  const Spins sb = spins(cfg, RotationConstraint::held_while_bonded, w0, spin_steps);
  const Spins sf = spins(cfg, RotationConstraint::held_until_first_break, w0, spin_steps);
  std::printf("spins after %ld steps: while_bonded phi1 %.12g phi0 %.12g phi2 %.3g; "
              "until_first_break phi1 %.12g phi0 %.12g phi2 %.3g\n",
              spin_steps, sb.broken_once.norm(), sb.fully_broken.y(), sb.intact.norm(),
              sf.broken_once.x(), sf.fully_broken.y(), sf.intact.norm());
  check.compare("while_bonded_partly_broken_rotation", sb.broken_once.norm());
  check.compare("until_first_break_partly_broken_spin", sf.broken_once.x());
  check.compare("while_bonded_fully_broken_spin", sb.fully_broken.y());
  check.compare("until_first_break_fully_broken_spin", sf.fully_broken.y());
  check.compare("while_bonded_intact_rotation", sb.intact.norm());
  check.compare("until_first_break_intact_rotation", sf.intact.norm());

  // negative controls: without the constraint the pair's shear mode couples to the spins
  // (period 2 pi sqrt(m0 / 7 ks)) and they turn; each reading's partly broken element
  // behaves as the other reading says it must not
  const Shear f = shear_mode(free, v, steps);
  check.control("held_shear_period", f.period);
  check.control("held_pair_max_rotation", f.max_rotation);
  check.control("while_bonded_partly_broken_rotation", sf.broken_once.norm());
  check.control("until_first_break_partly_broken_spin", sb.broken_once.x());
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "16_held_rotation", checks); }
