#include "rockdem/model/stability.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "rockdem/model/sample.hpp"

namespace rockdem {

namespace {

// The four coefficients of a network matrix: per bond, along the normal stretch and the
// slip; per wall contact, along its normal and its slip.
struct Coefficients {
  double normal, slip, wall_normal, wall_slip;
  double bend = 0.0, twist = 0.0;  // the bond moment's, on phi_j - phi_i (bond_moment_law.hpp)
};

// A = M^-1/2 X M^-1/2 of the bonds and wall contacts, X = sum B^T diag(coefficients) B, applied
// to a vector without forming it (the geometry is kept, the coefficients come with each call,
// so the springs' and the dampers' solves share it). Per bond, rows n.(u_j - u_i) and P (u_j - u_i) +
// r0 n x (phi_i + phi_j) (the slip of the contact point, MODEL.md); per wall contact, e toward
// the wall, rows e.u and P_e u - r0 e x phi (wall_law.hpp). Each bond's B^T D B z is computed
// once (in parallel), then each element adds its bonds' terms in bond order and its wall terms:
// the same result for any number of threads.
class Network {
 public:
  Network(const std::vector<Vec3>& positions, const std::vector<std::pair<int, int>>& bonds,
          const std::vector<WallTouch>& walls, const Material& m)
      : r0_(m.r0), su_(1.0 / std::sqrt(m.m0)), sphi_(1.0 / std::sqrt(m.I0())),
        n_elements_(static_cast<long>(positions.size())), bonds_(bonds), walls_(walls) {
    for (const auto& [i, j] : bonds) normal_.push_back((positions[j] - positions[i]).normalized());
    start_.assign(n_elements_ + 1, 0);
    for (const auto& [i, j] : bonds) ++start_[i + 1], ++start_[j + 1];
    for (long e = 0; e < n_elements_; ++e) start_[e + 1] += start_[e];
    entry_.resize(start_[n_elements_]);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t b = 0; b < bonds.size(); ++b) {  // +(b + 1) on the i side, -(b + 1) on j
      entry_[fill[bonds[b].first]++] = static_cast<int>(b) + 1;
      entry_[fill[bonds[b].second]++] = -(static_cast<int>(b) + 1);
    }
    wall_start_.assign(n_elements_ + 1, 0);
    for (const WallTouch& c : walls) ++wall_start_[c.element + 1];
    for (long e = 0; e < n_elements_; ++e) wall_start_[e + 1] += wall_start_[e];
    wall_entry_.resize(walls.size());
    std::vector<int> wall_fill(wall_start_.begin(), wall_start_.end() - 1);
    for (std::size_t c = 0; c < walls.size(); ++c)
      wall_entry_[wall_fill[walls[c].element]++] = static_cast<int>(c);
    force_.resize(bonds.size());
    moment_.resize(bonds.size());
    bond_moment_.resize(bonds.size());
  }
  long dofs() const { return 6 * n_elements_; }

  // y = A x with the coefficients k
  void apply(const Coefficients& k, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    const auto u = [&](long e) { return Vec3(su_ * x.segment<3>(6 * e)); };      // M^-1/2 x
    const auto phi = [&](long e) { return Vec3(sphi_ * x.segment<3>(6 * e + 3)); };
    const long nb = static_cast<long>(bonds_.size());
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (long b = 0; b < nb; ++b) {  // B^T D B z of bond b: on u_i (u_j: minus), on phi_i and phi_j
        const auto [i, j] = bonds_[b];
        const Vec3& n = normal_[b];
        const Vec3 du = u(j) - u(i);
        const double stretch = k.normal * n.dot(du);
        const Vec3 slip = k.slip * (du - n * n.dot(du) + r0_ * n.cross(Vec3(phi(i) + phi(j))));
        force_[b] = -n * stretch - (slip - n * n.dot(slip));
        moment_[b] = -r0_ * n.cross(slip);
        if (k.bend != 0.0 || k.twist != 0.0) {  // on phi_i; phi_j gets minus it
          const Vec3 turn = phi(j) - phi(i);
          const double t = n.dot(turn);
          bond_moment_[b] = -(k.bend * (turn - n * t) + k.twist * t * n);
        }
      }
#pragma omp for schedule(static)
      for (long e = 0; e < n_elements_; ++e) {
        Vec3 f = Vec3::Zero(), m = Vec3::Zero();
        for (int q = start_[e]; q < start_[e + 1]; ++q) {
          const int g = entry_[q], b = std::abs(g) - 1;
          f += g > 0 ? force_[b] : Vec3(-force_[b]);
          m += moment_[b];
          if (k.bend != 0.0 || k.twist != 0.0) m += g > 0 ? bond_moment_[b] : Vec3(-bond_moment_[b]);
        }
        for (int q = wall_start_[e]; q < wall_start_[e + 1]; ++q) {
          const Vec3& w = walls_[wall_entry_[q]].normal;
          const double push = k.wall_normal * w.dot(u(e));
          const Vec3 slip = k.wall_slip * (u(e) - w * w.dot(u(e)) - r0_ * w.cross(phi(e)));
          f += w * push + (slip - w * w.dot(slip));
          m += r0_ * w.cross(slip);
        }
        y.segment<3>(6 * e) = su_ * f;
        y.segment<3>(6 * e + 3) = sphi_ * m;
      }
    }
  }

 private:
  double r0_, su_, sphi_;
  long n_elements_;
  const std::vector<std::pair<int, int>>& bonds_;
  const std::vector<WallTouch>& walls_;
  std::vector<Vec3> normal_, force_, moment_, bond_moment_;
  std::vector<int> start_, entry_, wall_start_, wall_entry_;
};

// Largest eigenvalue of the symmetric positive semi-definite A by Lanczos, written here because
// Eigen has no sparse eigensolver and Spectra is not a Debian package (no reorthogonalisation:
// lost orthogonality only duplicates Ritz values). Fixed start vector (splitmix64 numbers), so
// the result is deterministic. Every 10 steps the largest Ritz value is taken; it rises
// monotonically to lambda_max and is accepted when it moved by less than kTol relative over
// the last 10 steps, or when the Krylov space is exhausted.
constexpr double kTol = 1e-7;
constexpr int kMaxIterations = 1000;

double largest_eigenvalue(Network& A, const Coefficients& coefficients, int& iterations) {
  const Eigen::Index n = A.dofs();
  Eigen::VectorXd q(n), q_old = Eigen::VectorXd::Zero(n), r(n);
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
    A.apply(coefficients, q, r);
    r -= b * q_old;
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
                               const Walls& w, const std::vector<WallTouch>& walls,
                               bool bond_moments) {
  // springs and dampers on the same rows; where the law has two shear constants (ks on the
  // translational slip, kr / 2 r0 on the rotational one; a_s and b / r0) the larger acts on
  // the whole slip (equal for Table 2: kr = 2 r0 ks, hr = hs)
  const PairConstants p(m);
  const WallConstants wc(m, w);
  Coefficients springs{p.kn, std::max(p.ks, p.ks_rot), wc.kw, wc.ksw};
  Coefficients dampers{p.an, std::max(p.as, p.b_over_r0), wc.an, wc.as};
  if (bond_moments) {
    springs.bend = p.k_bend, springs.twist = p.k_twist;
    dampers.bend = p.c_bend, dampers.twist = p.c_twist;
  }
  StabilityBound out{};
  Network network(positions, bonds, walls, m);
  out.omega2_max = largest_eigenvalue(network, springs, out.iterations);
  // dt^2 M^-1 K + 2 dt M^-1 C < 4 (MODEL.md) holds if w_max^2 dt^2 + 2 c_max dt < 4 with
  // c_max the largest eigenvalue of M^-1 C. With one ratio r = a/k for every damper C = r K,
  // c_max = r w_max^2 on the same mode, and the bound is the exact limit (no second solve)
  const double r = springs.normal > 0.0 ? dampers.normal / springs.normal : 0.0;
  auto same_ratio = [r](double a, double k) { return std::fabs(a - r * k) <= 1e-12 * std::fabs(a); };
  if (same_ratio(dampers.slip, springs.slip) && same_ratio(dampers.bend, springs.bend) &&
      same_ratio(dampers.twist, springs.twist) &&
      (walls.empty() || (same_ratio(dampers.wall_normal, springs.wall_normal) &&
                         same_ratio(dampers.wall_slip, springs.wall_slip)))) {
    out.damping_rate = r * out.omega2_max;
  } else {
    int more = 0;
    out.damping_rate = largest_eigenvalue(network, dampers, more);
    out.iterations += more;
  }
  const double w2 = out.omega2_max, c = out.damping_rate;
  out.undamped_dt = 2.0 / std::sqrt(w2);
  out.dt = 4.0 / (c + std::sqrt(c * c + 4.0 * w2));  // w2 dt^2 + 2 c dt = 4, without cancellation
  return out;
}

StabilityBound stability_bound(const CaseConfig& cfg, const std::vector<Vec3>& positions,
                               const std::vector<std::pair<int, int>>& bonds) {
  double lo = positions[0].z(), hi = lo;
  for (const Vec3& p : positions) lo = std::min(lo, p.z()), hi = std::max(hi, p.z());
  std::vector<WallTouch> walls;
  for (std::size_t e = 0; e < positions.size(); ++e) {
    const int el = static_cast<int>(e);
    if (positions[e].z() < lo + 1e-9) walls.push_back({el, Vec3(0, 0, -1)});
    if (positions[e].z() > hi - 1e-9) walls.push_back({el, Vec3(0, 0, 1)});
  }
  return stability_bound(positions, bonds, cfg.material, cfg.walls, walls,
                         cfg.model.rotation_constraint == RotationConstraint::bond_moment);
}

StabilityBound stability_bound(const CaseConfig& cfg) {
  const FccBlock b = case_sample(cfg);
  return stability_bound(cfg, b.positions, b.bonds);
}

std::string time_step_refusal(const CaseConfig& cfg, double bound) {
  if (!(cfg.loading.dt > bound)) return "";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "loading.time_step: %.4g s is above the stability bound %.4g s (leapfrog with the "
                "lagged dampers included: w_max^2 dt^2 + 2 c_max dt < 4)",
                cfg.loading.dt, bound);
  return buf;
}

}  // namespace rockdem
