#include "rockdem/stability.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "rockdem/sample.hpp"

namespace rockdem {

namespace {
using Mat3 = Eigen::Matrix3d;
using Triplets = std::vector<Eigen::Triplet<double>>;

Mat3 skew(const Vec3& a) {  // skew(a) x = a x x
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Adds B^T diag(k) B, scaled on both sides by s = M^-1/2, to the rows and columns of the six
// dofs (u, phi) of each element in `elements` (B has 6 columns per element).
template <int Cols>
void add_block(Triplets& t, const Eigen::Matrix<double, 4, Cols>& B, const Eigen::Vector4d& k,
                 const int (&elements)[Cols / 6], const Eigen::Matrix<double, 6, 1>& s) {
  Eigen::Matrix<double, Cols, 1> sc;
  for (int e = 0; e < Cols / 6; ++e) sc.template segment<6>(6 * e) = s;
  const Eigen::Matrix<double, Cols, Cols> a =
      sc.asDiagonal() * (B.transpose() * k.asDiagonal() * B) * sc.asDiagonal();
  for (int r = 0; r < Cols; ++r)
    for (int c = 0; c < Cols; ++c)
      if (a(r, c) != 0.0) t.emplace_back(6 * elements[r / 6] + r % 6, 6 * elements[c / 6] + c % 6, a(r, c));
}

// The four coefficients of a network matrix: per bond, along the normal stretch and the
// slip; per wall contact, along its normal and its slip.
struct Coefficients {
  double normal, slip, wall_normal, wall_slip;
};

// M^-1/2 X M^-1/2 of the bonds and wall contacts, X = sum B^T diag(coefficients) B. Per bond,
// rows n.(u_j - u_i) and P (u_j - u_i) + r0 n x (phi_i + phi_j) (the slip of the contact point,
// MODEL.md); per wall contact, e toward the wall, rows e.u and P_e u - r0 e x phi (wall_law.hpp).
Eigen::SparseMatrix<double> scaled_network(const std::vector<Vec3>& positions,
                                           const std::vector<std::pair<int, int>>& bonds,
                                           const std::vector<WallTouch>& walls,
                                           const Material& m, const Coefficients& k) {
  Eigen::Matrix<double, 6, 1> s;
  s << Vec3::Constant(1.0 / std::sqrt(m.m0)), Vec3::Constant(1.0 / std::sqrt(m.I0()));
  Triplets t;
  t.reserve(144 * bonds.size() + 36 * walls.size());
  for (const auto& [i, j] : bonds) {
    const Vec3 n = (positions[j] - positions[i]).normalized();
    const Mat3 P = Mat3::Identity() - n * n.transpose();
    Eigen::Matrix<double, 4, 12> B = Eigen::Matrix<double, 4, 12>::Zero();
    B.block<1, 3>(0, 0) = -n.transpose();
    B.block<1, 3>(0, 6) = n.transpose();
    B.block<3, 3>(1, 0) = -P;
    B.block<3, 3>(1, 3) = m.r0 * skew(n);
    B.block<3, 3>(1, 6) = P;
    B.block<3, 3>(1, 9) = m.r0 * skew(n);
    add_block<12>(t, B, Eigen::Vector4d(k.normal, k.slip, k.slip, k.slip), {i, j}, s);
  }
  for (const WallTouch& c : walls) {
    const Vec3& e = c.normal;
    Eigen::Matrix<double, 4, 6> B = Eigen::Matrix<double, 4, 6>::Zero();
    B.block<1, 3>(0, 0) = e.transpose();
    B.block<3, 3>(1, 0) = Mat3::Identity() - e * e.transpose();
    B.block<3, 3>(1, 3) = -m.r0 * skew(e);
    add_block<6>(t, B, Eigen::Vector4d(k.wall_normal, k.wall_slip, k.wall_slip, k.wall_slip), {c.element}, s);
  }
  const Eigen::Index dofs = 6 * static_cast<Eigen::Index>(positions.size());
  Eigen::SparseMatrix<double> A(dofs, dofs);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// Largest eigenvalue of a symmetric positive semi-definite A by Lanczos (no reorthogonalisation:
// lost orthogonality only duplicates Ritz values). Fixed start vector (splitmix64 numbers), so
// the result is deterministic. Every 10 steps the largest Ritz value is taken; it rises
// monotonically to lambda_max and is accepted when it moved by less than kTol relative over
// the last 10 steps, or when the Krylov space is exhausted.
constexpr double kTol = 1e-7;
constexpr int kMaxIterations = 1000;

double largest_eigenvalue(const Eigen::SparseMatrix<double>& A, int& iterations) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd q(n), q_old = Eigen::VectorXd::Zero(n), r;
  std::uint64_t x = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    q[k] = static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53 - 0.5;
  }
  q.normalize();
  std::vector<double> alpha, beta;
  double theta = 0.0, b = 0.0;
  const int cap = static_cast<int>(std::min<Eigen::Index>(n, kMaxIterations));
  for (int k = 1; k <= cap; ++k) {
    r = A * q - b * q_old;
    alpha.push_back(q.dot(r));
    r -= alpha.back() * q;
    b = r.norm();
    const bool exhausted = b <= 1e-10 * std::max(theta, std::fabs(alpha.back())) || k == cap;
    if (k % 10 == 0 || exhausted) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
      es.computeFromTridiagonal(Eigen::Map<Eigen::VectorXd>(alpha.data(), k),
                                Eigen::Map<Eigen::VectorXd>(beta.data(), k - 1), Eigen::EigenvaluesOnly);
      const double t = es.eigenvalues().maxCoeff();
      const bool converged = t - theta <= kTol * t;
      theta = t;
      if (converged || exhausted) {
        iterations = k;
        return theta;
      }
    }
    beta.push_back(b);
    q_old.swap(q);
    q = r / b;
  }
  iterations = 0;  // not reached: the loop ends with exhausted at k == cap
  return theta;
}

}  // namespace

StabilityBound stability_bound(const std::vector<Vec3>& positions,
                               const std::vector<std::pair<int, int>>& bonds, const Material& m,
                               const Walls& w, const std::vector<WallTouch>& walls) {
  // springs and dampers on the same rows; where the law has two shear constants (ks on the
  // translational slip, kr / 2 r0 on the rotational one; a_s and b / r0) the larger acts on
  // the whole slip (equal for Table 2: kr = 2 r0 ks, hr = hs)
  const PairConstants p(m);
  const WallConstants wc(m, w);
  const Coefficients springs{p.kn, std::max(p.ks, p.ks_rot), wc.kw, wc.ksw};
  const Coefficients dampers{p.an, std::max(p.as, p.b_over_r0), wc.an, wc.as};
  StabilityBound out{};
  out.omega2_max = largest_eigenvalue(scaled_network(positions, bonds, walls, m, springs), out.iterations);
  // dt^2 M^-1 K + 2 dt M^-1 C < 4 (MODEL.md) holds if w_max^2 dt^2 + 2 c_max dt < 4 with
  // c_max the largest eigenvalue of M^-1 C. With one ratio r = a/k for every damper C = r K,
  // c_max = r w_max^2 on the same mode, and the bound is the exact limit (no second solve)
  const double r = springs.normal > 0.0 ? dampers.normal / springs.normal : 0.0;
  auto same_ratio = [r](double a, double k) { return std::fabs(a - r * k) <= 1e-12 * std::fabs(a); };
  if (same_ratio(dampers.slip, springs.slip) &&
      (walls.empty() || (same_ratio(dampers.wall_normal, springs.wall_normal) &&
                         same_ratio(dampers.wall_slip, springs.wall_slip)))) {
    out.damping_rate = r * out.omega2_max;
  } else {
    int more = 0;
    out.damping_rate = largest_eigenvalue(scaled_network(positions, bonds, walls, m, dampers), more);
    out.iterations += more;
  }
  const double w2 = out.omega2_max, c = out.damping_rate;
  out.undamped_dt = 2.0 / std::sqrt(w2);
  out.dt = 4.0 / (c + std::sqrt(c * c + 4.0 * w2));  // w2 dt^2 + 2 c dt = 4, without cancellation
  return out;
}

StabilityBound stability_bound(const CaseConfig& cfg) {
  const FccBlock b = fcc_block(cfg.sample.grid, cfg.material.r0);
  double lo = b.positions[0].z(), hi = lo;
  for (const Vec3& p : b.positions) lo = std::min(lo, p.z()), hi = std::max(hi, p.z());
  std::vector<WallTouch> walls;
  for (std::size_t e = 0; e < b.positions.size(); ++e) {
    const int el = static_cast<int>(e);
    if (b.positions[e].z() < lo + 1e-9) walls.push_back({el, Vec3(0, 0, -1)});
    if (b.positions[e].z() > hi - 1e-9) walls.push_back({el, Vec3(0, 0, 1)});
  }
  return stability_bound(b.positions, b.bonds, cfg.material, cfg.walls, walls);
}

}  // namespace rockdem
