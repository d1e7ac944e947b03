// Curve features on synthetic curves with known answers; the stability bound against an
// eigenvalue solve of the same stiffness.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "rockdem/curve_analysis.hpp"
#include "rockdem/sample.hpp"
#include "rockdem/stability.hpp"

using namespace rockdem;
using Catch::Matchers::WithinRel;

TEST_CASE("modulus - peak and drop of a synthetic elastic-brittle curve", "[curve]") {
  std::vector<double> e, s;
  for (int k = 0; k <= 1000; ++k) {
    const double x = 1e-5 * k;  // linear at E = 2e7 up to 0.006, then a drop to 10%
    e.push_back(x);
    s.push_back(x <= 0.006 ? 2e7 * x : 0.1 * 2e7 * 0.006);
  }
  const CurveFeatures f = analyse_curve(e, s);
  CHECK_THAT(f.youngs_modulus, WithinRel(2e7, 1e-9));
  CHECK_THAT(f.peak_stress, WithinRel(1.2e5, 1e-12));
  CHECK_THAT(f.strain_at_peak, WithinRel(0.006, 1e-12));
  CHECK_THAT(f.strain_at_drop, WithinRel(0.00601, 1e-9));
  // a 1% softer curve must not pass as 2e7 (negative control of the fit)
  for (auto& x : s) x *= 0.99;
  CHECK(std::abs(analyse_curve(e, s).youngs_modulus - 2e7) > 1e-3 * 2e7);
}

TEST_CASE("one pair: the Gershgorin bound is the exact w^2 = 2 k/m of the normal mode", "[stability]") {
  // Two free spheres on a spring: w^2 = 2 kn/m0 for the stretch. With rotations the
  // shear-rotation modes are stiffer; the bound must lie above the largest eigenvalue.
  Material m;
  Walls w;
  const std::vector<Vec3> p{Vec3::Zero(), Vec3(2 * m.r0, 0, 0)};
  const double bound = gershgorin_omega2(p, {{0, 1}}, m, w, {});
  CHECK(bound >= 2 * m.kn / m.m0);
}

TEST_CASE("the Gershgorin bound lies above the true w_max^2 of a small block - within 4x", "[stability]") {
  Material m;
  Walls w;
  const FccBlock b = fcc_block({3, 3, 4}, m.r0);
  const std::size_t n = b.positions.size();
  // independent assembly: energy 1/2 kn (n.du)^2 + 1/2 ks |P du + r0 n x (phi_i + phi_j)|^2
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (const auto& [i, j] : b.bonds) {
    const Vec3 nn = (b.positions[j] - b.positions[i]).normalized();
    Eigen::Matrix<double, 4, 12> B = Eigen::Matrix<double, 4, 12>::Zero();
    for (int a = 0; a < 3; ++a) {
      Vec3 ea = Vec3::Zero();
      ea[a] = 1;
      const Vec3 t = ea - nn * nn[a];      // slip from translation along a
      const Vec3 r = m.r0 * nn.cross(ea);  // slip from rotation about a (either sphere)
      B(0, a) = -nn[a];
      B(0, 6 + a) = nn[a];
      B.block<3, 1>(1, a) = -t;
      B.block<3, 1>(1, 6 + a) = t;
      B.block<3, 1>(1, 3 + a) = r;
      B.block<3, 1>(1, 9 + a) = r;
    }
    const Eigen::Vector4d D(m.kn, m.ks, m.ks, m.ks);
    const Eigen::Matrix<double, 12, 12> k = B.transpose() * D.asDiagonal() * B;
    const int idx[2] = {6 * i, 6 * j};
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 2; ++c) K.block<6, 6>(idx[a], idx[c]) += k.block<6, 6>(6 * a, 6 * c);
  }
  Eigen::VectorXd inv(6 * n);
  for (std::size_t e = 0; e < n; ++e)
    inv.segment<6>(6 * e) << Vec3::Constant(1 / std::sqrt(m.m0)), Vec3::Constant(1 / std::sqrt(m.I0()));
  const Eigen::MatrixXd A = inv.asDiagonal() * K * inv.asDiagonal();
  const double w2max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().maxCoeff();
  const double bound = gershgorin_omega2(b.positions, b.bonds, m, w, {});
  CHECK(bound >= w2max * (1 - 1e-12));
  // Gershgorin counts every off-diagonal coupling at full weight; for the fcc block with
  // rotations it overestimates w_max^2 by ~3.4, so 4x is the sanity bound on it.
  CHECK(bound <= 4.0 * w2max);
}
