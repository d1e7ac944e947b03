// Case 05: one element under a known moment (spinning between two squeezing frictional
// walls): angular acceleration M / I0; torque-free rotation keeps angular momentum
// (README.md).
#include <cmath>
#include <cstdio>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

struct Spin {
  double alpha;      // measured angular deceleration, rad/s^2
  double net_force;  // largest |F| on the element while sliding, N
};

Spin spin_between_walls(const rockdem::CaseConfig& cfg, double overlap, double omega0, int n1,
                        int n2) {
  rockdem::Simulation sim = rockdem::make_simulation(cfg, {Vec3::Zero()}, {}, {}, true);
  sim.walls[0].z += overlap;  // both walls pressed into the element by `overlap`, still
  sim.walls[1].z -= overlap;
  verif::set_angular_velocity(sim, 0, Vec3(omega0, 0, 0));
  double w1 = 0.0, w2 = 0.0, fmax = 0.0;
  for (int n = 1; n <= n2; ++n) {
    rockdem::advance(sim);
    if (n == n1) w1 = sim.el.omega[0].x();
    if (n >= n1) fmax = std::max(fmax, sim.el.force[0].norm());
  }
  w2 = sim.el.omega[0].x();
  return {-(w2 - w1) / ((n2 - n1) * cfg.loading.dt), fmax};
}

Vec3 angular_momentum(const rockdem::Simulation& sim) {
  const double m0 = sim.cfg.material.m0, I0 = 0.4 * m0 * sim.cfg.material.r0 * sim.cfg.material.r0;
  Vec3 L = Vec3::Zero();
  for (std::size_t e = 0; e < sim.el.size(); ++e)
    L += m0 * sim.el.u[e].cross(sim.el.v[e]) + I0 * sim.el.omega[e];
  return L;
}

// Free bonded cluster (fcc 3x3x3, 14 elements) from seeded random velocities and spins:
// |L_N - L_0 - sum_n dt tau_n| / |L_0|, tau_n the lever-arm torque of the pairs at t_n.
double cluster_identity(const rockdem::CaseConfig& cfg, int steps, double v, unsigned seed,
                        bool walls) {
  const double r0 = cfg.material.r0;
  const rockdem::FccBlock b = rockdem::fcc_block({3, 3, 3}, r0);
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, b.positions, b.bonds, std::vector<double>(b.bonds.size(), 1e12), walls);
  verif::Gaussian g(seed);
  for (std::size_t e = 0; e < b.positions.size(); ++e) {
    verif::set_velocity(sim, static_cast<int>(e), v * Vec3(g(), g(), g()));
    verif::set_angular_velocity(sim, static_cast<int>(e), v / r0 * Vec3(g(), g(), g()));
  }
  verif::bonds_at_rest_at_t(sim);
  // L_{n} = sum m u_n x v_{n+1/2} + I0 omega_{n+1/2}; before the first step that is L_{-1}
  // with u_{-1}: use u_prev, then L_n - L_{n-1} = dt tau(u_n) exactly (README)
  const double m0 = cfg.material.m0, I0 = 0.4 * m0 * r0 * r0;
  Vec3 L0 = Vec3::Zero();
  for (std::size_t e = 0; e < sim.el.size(); ++e)
    L0 += m0 * sim.el.u_prev[e].cross(sim.el.v[e]) + I0 * sim.el.omega[e];
  Vec3 impulse = Vec3::Zero();
  for (int n = 1; n <= steps; ++n) {
    rockdem::advance(sim);
    // the step's pair forces were computed at u_prev (t_n)
    for (std::size_t p = 0; p < sim.pairs.size(); ++p) {
      const Vec3 d = sim.el.u_prev[sim.pairs.j[p]] - sim.el.u_prev[sim.pairs.i[p]];
      const Vec3 f = sim.pairs.force[p].f_on_i;  // on i; the lever-arm torque of the pair:
      // u_i x f + u_j x (-f) + 2 m_ij = -d x f + 2 m_ij
      impulse += cfg.loading.dt * (-d.cross(f) + 2.0 * sim.pairs.force[p].m_on_ij);
    }
  }
  std::printf("cluster (%s, walls %d): |L_N - L_0| / |L_0| = %.3e, lever-arm impulse / |L_0| = %.3e\n",
              rockdem::to_string(cfg.model.rotation_slip), walls ? 1 : 0,
              (angular_momentum(sim) - L0).norm() / L0.norm(), impulse.norm() / L0.norm());
  return (angular_momentum(sim) - L0 - impulse).norm() / L0.norm();
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double overlap = check.param("overlap"), omega0 = check.param("omega0");
  const int n1 = static_cast<int>(check.param("n1")), n2 = static_cast<int>(check.param("n2"));

  const Spin s = spin_between_walls(cfg, overlap, omega0, n1, n2);
  check.compare("angular_acceleration", s.alpha);
  check.compare("net_force", s.net_force);

  // a free element: its spin is never changed
  {
    rockdem::Simulation sim = rockdem::make_simulation(cfg, {Vec3::Zero()}, {}, {}, false);
    const Vec3 w0(3.0, -2.0, 1.0);
    verif::set_angular_velocity(sim, 0, w0);
    for (int n = 0; n < static_cast<int>(check.param("free_steps")); ++n) rockdem::advance(sim);
    check.compare("free_omega_change", (sim.el.omega[0] - w0).norm());
  }

  const int steps = static_cast<int>(check.param("cluster_steps"));
  const double v = check.param("cluster_v");
  const unsigned seed = static_cast<unsigned>(check.param("seed"));
  check.compare("cluster_identity_residual", cluster_identity(cfg, steps, v, seed, false));
  rockdem::CaseConfig unb = cfg;
  unb.model.rotation_slip = rockdem::RotationSlip::unbonded_only;
  check.compare("cluster_identity_residual_unbonded_only",
                cluster_identity(unb, steps, v, seed, false));

  // negative controls: wall friction 1% high; the cluster touching the walls (an external
  // torque the identity does not contain)
  rockdem::CaseConfig wrong = cfg;
  wrong.walls.mu *= 1.01;
  check.control("angular_acceleration", spin_between_walls(wrong, overlap, omega0, n1, n2).alpha);
  check.control("cluster_identity_residual", cluster_identity(cfg, steps, v, seed, true));
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "05_moment_rotation", checks); }
