// Case 15: objectivity. A bonded cluster moved rigidly (translation; finite rotation in many
// small increments, positions and rotations set consistently) develops no force beyond the
// derived second-order artifact of the incremental law (README.md).
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

struct Measured {
  double max_force;    // largest |force on i| over all pairs and increments, N
  double max_moment;   // largest |moment| over all pairs and increments, N m
  double fn_residual;  // max over pairs |fn - fn_pred| at the end, N
  double max_fs;       // largest |fs| at the end, N
  double max_fs_pred;  // largest predicted |fs| at the end, N (README)
  double fs_residual;  // max over pairs | |fs| - predicted | / max_fs_pred
};

// theta: total angle about `axis` through the centroid; shift: total translation; K increments.
Measured rigid(const rockdem::CaseConfig& cfg, const Vec3& axis, double theta, const Vec3& shift,
               int K) {
  const double r0 = cfg.material.r0, dt = cfg.loading.dt;
  const rockdem::FccBlock b = rockdem::fcc_block({3, 3, 3}, r0);
  const std::size_t ne = b.positions.size();
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, b.positions, b.bonds, std::vector<double>(b.bonds.size(), 1e12), false);
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : b.positions) c += x / static_cast<double>(ne);
  const double alpha = theta / K;
  auto at = [&](int k, std::size_t e) {
    return Vec3(c + shift * (double(k) / K) +
                Eigen::AngleAxisd(k * alpha, axis) * (b.positions[e] - c));
  };
  Measured m{0, 0, 0, 0, 0, 0};
  std::vector<double> fs_pred;
  for (int k = 1; k <= K; ++k) {
    for (std::size_t e = 0; e < ne; ++e) {
      sim.el.u_prev[e] = at(k - 1, e);
      sim.el.u[e] = at(k, e);
      sim.el.v[e] = (sim.el.u[e] - sim.el.u_prev[e]) / dt;
      sim.el.phi_prev[e] = (k - 1) * alpha * axis;
      sim.el.phi[e] = k * alpha * axis;
      sim.el.omega[e] = alpha / dt * axis;
    }
    rockdem::advance(sim);  // the pair law on (u_k, u_{k-1}, dphi = alpha axis)
    for (std::size_t p = 0; p < sim.pairs.size(); ++p) {
      m.max_force = std::max(m.max_force, sim.pairs.force[p].f_on_i.norm());
      m.max_moment = std::max(m.max_moment, sim.pairs.force[p].m_on_ij.norm());
    }
  }
  const double kn = cfg.material.kn, ks = cfg.material.ks;
  for (std::size_t p = 0; p < sim.pairs.size(); ++p) {
    const Vec3 n = (b.positions[sim.pairs.j[p]] - b.positions[sim.pairs.i[p]]).normalized();
    const double cb = n.dot(axis), sb2 = 1.0 - cb * cb;
    // eq. (2) at |d| = |d'| = 2 r0: dn = 2 r0 (1 - n'.n), n'.n = cos^2 b + sin^2 b cos alpha
    const double fn_pred = -kn * 2 * r0 * K * sb2 * (1.0 - std::cos(alpha));
    m.fn_residual = std::max(m.fn_residual, std::fabs(sim.pairs.fn[p] - fn_pred));
    m.max_fs = std::max(m.max_fs, sim.pairs.fs[p].norm());
    fs_pred.push_back(ks * r0 * theta * alpha * std::sqrt(sb2) * std::fabs(cb));
    m.max_fs_pred = std::max(m.max_fs_pred, fs_pred.back());
  }
  for (std::size_t p = 0; p < sim.pairs.size(); ++p)
    m.fs_residual = std::max(m.fs_residual, std::fabs(sim.pairs.fs[p].norm() - fs_pred[p]));
  if (m.max_fs_pred > 0.0) m.fs_residual /= m.max_fs_pred;
  return m;
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const Vec3 axis = Vec3(check.param("axis_x"), check.param("axis_y"), check.param("axis_z")).normalized();
  const Vec3 shift(check.param("shift_x"), check.param("shift_y"), check.param("shift_z"));
  const double theta = check.param("theta");
  const int K = static_cast<int>(check.param("increments"));

  const Measured t = rigid(cfg, axis, 0.0, shift, K);
  check.compare("translation_max_force", t.max_force);
  check.compare("translation_max_moment", t.max_moment);
  const Measured r = rigid(cfg, axis, theta, shift, K);
  std::printf("rotation: max |fs| %.6g N, predicted %.6g N\n", r.max_fs, r.max_fs_pred);
  check.compare("rotation_fn_residual", r.fn_residual);
  check.compare("rotation_max_fs", r.max_fs);
  check.compare("rotation_fs_residual", r.fs_residual);
  check.compare("rotation_max_force", r.max_force);
  const Measured r2 = rigid(cfg, axis, theta, shift, 2 * K);
  check.compare("rotation_max_force_ratio_halved_increment", r2.max_force / r.max_force);

  // negative controls: the two readings in which bonds ignore rotations
  for (const auto reading : {rockdem::RotationSlip::relative_rotation, rockdem::RotationSlip::unbonded_only}) {
    rockdem::CaseConfig wrong = cfg;
    wrong.model.rotation_slip = reading;
    check.control("rotation_max_force", rigid(wrong, axis, theta, shift, K).max_force);
  }
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "15_objectivity", checks); }
