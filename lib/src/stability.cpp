#include "rockdem/stability.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "rockdem/sample.hpp"

namespace rockdem {

namespace {
using Mat3 = Eigen::Matrix3d;
Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}
}  // namespace

double gershgorin_omega2(const std::vector<Vec3>& positions,
                         const std::vector<std::pair<int, int>>& bonds, const Material& m,
                         const Walls& w, const std::vector<int>& wall_elements) {
  const std::size_t n = positions.size();
  std::vector<double> row(6 * n, 0.0);
  Eigen::Matrix<double, 6, 1> inv_sqrt_mass;
  inv_sqrt_mass << Vec3::Constant(1.0 / std::sqrt(m.m0)), Vec3::Constant(1.0 / std::sqrt(m.I0()));
  const double ks_max = std::max(m.ks, m.ks_rot());
  for (const auto& [i, j] : bonds) {
    const Vec3 nrm = (positions[j] - positions[i]).normalized();
    const Mat3 Pt = Mat3::Identity() - nrm * nrm.transpose();
    // rows: normal stretch (1) and slip (3) of j relative to i, columns (u_i, phi_i, u_j, phi_j)
    Eigen::Matrix<double, 4, 12> B = Eigen::Matrix<double, 4, 12>::Zero();
    B.block<1, 3>(0, 0) = -nrm.transpose();
    B.block<1, 3>(0, 6) = nrm.transpose();
    B.block<3, 3>(1, 0) = -Pt;
    B.block<3, 3>(1, 6) = Pt;
    B.block<3, 3>(1, 3) = m.r0 * skew(nrm);  // -r0 phi x n = r0 n x phi
    B.block<3, 3>(1, 9) = m.r0 * skew(nrm);
    Eigen::Matrix<double, 4, 4> D = Eigen::Matrix<double, 4, 4>::Zero();
    D.diagonal() << m.kn, ks_max, ks_max, ks_max;
    Eigen::Matrix<double, 12, 12> K = B.transpose() * D * B;
    Eigen::Matrix<double, 12, 1> s;
    s << inv_sqrt_mass, inv_sqrt_mass;
    K = s.asDiagonal() * K * s.asDiagonal();
    const int base[2] = {6 * i, 6 * j};
    for (int a = 0; a < 12; ++a) row[base[a / 6] + a % 6] += K.row(a).cwiseAbs().sum();
  }
  // a wall contact: normal kw along z, shear ksw with the contact point r0 from the centre
  const double kw = w.stiffness_factor * m.kn, ksw = w.stiffness_factor * m.ks;
  const Vec3 ez(0, 0, 1);
  Eigen::Matrix<double, 3, 6> Bw = Eigen::Matrix<double, 3, 6>::Zero();
  Bw.block<3, 3>(0, 0) = Mat3::Identity();
  Bw.block<3, 3>(0, 3) = m.r0 * skew(ez) * -1.0;
  Eigen::Matrix<double, 6, 6> Kw = Bw.transpose() * Vec3(ksw, ksw, kw).asDiagonal() * Bw;
  Kw = inv_sqrt_mass.asDiagonal() * Kw * inv_sqrt_mass.asDiagonal();
  for (int e : wall_elements)
    for (int a = 0; a < 6; ++a) row[6 * e + a] += Kw.row(a).cwiseAbs().sum();
  return *std::max_element(row.begin(), row.end());
}

double stable_time_step(const CaseConfig& cfg) {
  const FccBlock b = fcc_block(cfg.sample.grid, cfg.material.r0);
  double lo = b.positions[0].z(), hi = lo;
  for (const Vec3& p : b.positions) lo = std::min(lo, p.z()), hi = std::max(hi, p.z());
  std::vector<int> ends;
  for (std::size_t e = 0; e < b.positions.size(); ++e)
    if (b.positions[e].z() < lo + 1e-9 || b.positions[e].z() > hi - 1e-9) ends.push_back(static_cast<int>(e));
  return 2.0 / std::sqrt(gershgorin_omega2(b.positions, b.bonds, cfg.material, cfg.walls, ends));
}

}  // namespace rockdem
