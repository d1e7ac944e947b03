// Case 03: two bonded elements, undamped shear in y coupled with rotation about z, for each
// rotation reading (README.md). The 4-dof system (y0, y1, phi0_z, phi1_z): frequency from the
// zero crossings of the reading's slip, slip amplitude, mode shape and zero-mode drifts from a
// least-squares fit of each coordinate to a + b t + c sin(w t) + d cos(w t), energy, and the
// force of each zero mode run alone.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "verify.hpp"

using rockdem::RotationSlip;
using rockdem::Vec3;

namespace {

struct Init {  // velocities at t = -dt/2: y of each element, omega_z of each element
  double vy0 = 0, vy1 = 0, w0 = 0, w1 = 0;
};

rockdem::Simulation start(const rockdem::CaseConfig& cfg, const Init& in) {
  rockdem::Simulation sim = verif::make_pair(cfg, Vec3::UnitX(), true, 1e12);
  verif::set_velocity(sim, 0, Vec3(0, in.vy0, 0));
  verif::set_velocity(sim, 1, Vec3(0, in.vy1, 0));
  verif::set_angular_velocity(sim, 0, Vec3(0, 0, in.w0));
  verif::set_angular_velocity(sim, 1, Vec3(0, 0, in.w1));
  verif::bonds_at_rest_at_t(sim);
  return sim;
}

// The slip of the reading, from the README: contact_point y1 - y0 - r0 (phi0 + phi1);
// the two literal readings ignore rotations in a bond: y1 - y0.
double slip(RotationSlip r, double r0, const Vec3& u0, const Vec3& u1, const Vec3& p0, const Vec3& p1) {
  const double dy = u1.y() - u0.y();
  return r == RotationSlip::contact_point ? dy - r0 * (p0.z() + p1.z()) : dy;
}

using Fit = std::array<double, 4>;

// Least squares x_n ~ a + b t_n + c sin(w t_n) + d cos(w t_n); returns (a, b, c, d), by
// Eigen's Householder QR (time scaled by the record length T for a well-conditioned basis).
Fit fit(const std::vector<double>& x, double dt, double w) {
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  const double T = x.size() * dt;
  Eigen::MatrixXd G(n, 4);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = (k + 1) * dt;
    G.row(k) << 1.0, t / T, std::sin(w * t), std::cos(w * t);
  }
  const Eigen::Vector4d c = G.householderQr().solve(Eigen::Map<const Eigen::VectorXd>(x.data(), n));
  return {c[0], c[1] / T, c[2], c[3]};
}
// Projection of the oscillating part of `a` on that of `b` (signed amplitude ratio).
double osc_ratio(const Fit& a, const Fit& b) {
  return (a[2] * b[2] + a[3] * b[3]) / (b[2] * b[2] + b[3] * b[3]);
}

struct Measured {
  double omega, slip_amplitude, ratio_phi0_dy, ratio_phi1_phi0, spin_rate, gear_rate,
      centre_velocity, energy_fluctuation, energy_drift;
};

Measured run(const rockdem::CaseConfig& cfg, const Init& in, int steps) {
  rockdem::Simulation sim = start(cfg, in);
  const RotationSlip r = cfg.model.rotation_slip;
  const rockdem::Material& m = cfg.material;
  const double dt = cfg.loading.dt, r0 = m.r0;
  std::vector<double> ups, dy, p0, p1, spin, gear, centre, energy, shadow;
  double s_prev = 0.0, amp = 0.0;
  for (int n = 1; n <= steps; ++n) {
    rockdem::advance(sim);
    const auto& E = sim.el;
    const double s = slip(r, r0, E.u[0], E.u[1], E.phi[0], E.phi[1]);
    if (s_prev < 0.0 && s >= 0.0) ups.push_back((n - 1 + s_prev / (s_prev - s)) * dt);
    s_prev = s;
    amp = std::max(amp, std::fabs(s));
    dy.push_back(E.u[1].y() - E.u[0].y());
    p0.push_back(E.phi[0].z());
    p1.push_back(E.phi[1].z());
    spin.push_back(0.5 * (E.phi[0].z() + E.phi[1].z()));
    gear.push_back(0.5 * (E.phi[0].z() - E.phi[1].z()));
    centre.push_back(0.5 * (E.u[0].y() + E.u[1].y()));
    const rockdem::Observation o = rockdem::observe(sim);
    energy.push_back(o.kinetic_translation + o.kinetic_rotation + o.elastic_stored);
    // leapfrog invariant of the linear system: KE(t + dt/2) + k s(t) s(t + dt) / 2, for the
    // shear slip and for the (second-order) normal stretch
    const double s_old = slip(r, r0, E.u_prev[0], E.u_prev[1], E.phi_prev[0], E.phi_prev[1]);
    const double x = (E.u[1] - E.u[0]).norm() - 2 * r0, x_old = (E.u_prev[1] - E.u_prev[0]).norm() - 2 * r0;
    shadow.push_back(o.kinetic_translation + o.kinetic_rotation + 0.5 * m.ks * s_old * s +
                     0.5 * m.kn * x_old * x);
  }
  Measured out{};
  const double period = (ups.back() - ups.front()) / (ups.size() - 1.0);
  out.omega = 2 * M_PI / period;
  out.slip_amplitude = amp;
  const Fit fdy = fit(dy, dt, out.omega), f0 = fit(p0, dt, out.omega),
                        f1 = fit(p1, dt, out.omega);
  out.ratio_phi0_dy = osc_ratio(f0, fdy);
  out.ratio_phi1_phi0 = osc_ratio(f1, f0);
  out.spin_rate = fit(spin, dt, out.omega)[1];
  out.gear_rate = fit(gear, dt, out.omega)[1];
  out.centre_velocity = fit(centre, dt, out.omega)[1];
  const auto [lo, hi] = std::minmax_element(energy.begin(), energy.end());
  out.energy_fluctuation = (*hi - *lo) / (*hi + *lo);
  out.energy_drift = (shadow.back() - shadow.front()) / shadow.front();
  return out;
}

// Largest |force| and |moment| (times 1/r0, in N) of the pair over a run from `in`.
double max_force(const rockdem::CaseConfig& cfg, const Init& in, int steps) {
  rockdem::Simulation sim = start(cfg, in);
  double f = 0.0;
  for (int n = 1; n <= steps; ++n) {
    rockdem::advance(sim);
    f = std::max({f, sim.pairs.force[0].f_on_i.norm(), sim.pairs.force[0].m_on_ij.norm() / cfg.material.r0});
  }
  return f;
}

const char* name(RotationSlip r) { return rockdem::to_string(r); }

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const int steps = static_cast<int>(check.param("steps"));
  const double v = check.param("v"), g = check.param("gear");
  // the generic start of the README: element 1 moving in y, a gear (rolling) spin on top
  const Init generic{0.0, v, g, -g};

  auto compare_all = [&](const std::string& p, const Measured& m, bool control) {
    auto cmp = [&](const std::string& q, double x) {
      if (control) check.control(p + q, x);
      else check.compare(p + q, x);
    };
    cmp("omega", m.omega);
    cmp("slip_amplitude", m.slip_amplitude);
    if (control) return;
    cmp("ratio_phi0_over_dy", m.ratio_phi0_dy);
    cmp("ratio_phi1_over_phi0", m.ratio_phi1_phi0);
    cmp("spin_rate", m.spin_rate);
    cmp("gear_rate", m.gear_rate);
    cmp("centre_velocity", m.centre_velocity);
  };

  Measured cp{};
  for (RotationSlip r : {RotationSlip::contact_point, RotationSlip::unbonded_only,
                         RotationSlip::relative_rotation}) {
    rockdem::CaseConfig c = cfg;
    c.model.rotation_slip = r;
    const Measured m = run(c, generic, steps);
    compare_all(std::string(name(r)) + "_", m, false);
    if (r == RotationSlip::contact_point) cp = m;
  }
  check.compare("contact_point_energy_fluctuation", cp.energy_fluctuation);
  check.compare("contact_point_energy_drift", cp.energy_drift);

  // the three zero modes of the contact-point reading, each alone: no force
  const double r0 = cfg.material.r0, Om = check.param("zero_spin");
  check.compare("zero_translation_max_force", max_force(cfg, {v, v, 0, 0}, steps));
  check.compare("zero_gear_max_force", max_force(cfg, {0, 0, g, -g}, steps));
  check.compare("zero_rotation_max_force", max_force(cfg, {-r0 * Om, r0 * Om, Om, Om}, steps));

  // negative controls against the nominal contact_point expectations:
  // ks (and kr = 2 r0 ks with it) 1% stiffer; and the wrong reading (unbonded_only)
  rockdem::CaseConfig stiff = cfg;
  stiff.material.ks *= 1.01;
  stiff.material.kr *= 1.01;
  compare_all("contact_point_", run(stiff, generic, steps), true);
  rockdem::CaseConfig wrong = cfg;
  wrong.model.rotation_slip = RotationSlip::unbonded_only;
  const Measured w = run(wrong, generic, steps);
  compare_all("contact_point_", w, true);
  check.control("contact_point_spin_rate", w.spin_rate);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "03_pair_shear_rotation", checks); }
