// Case 11: largest stable time step by bisection against 2 / w_max from the eigenvalues of
// M^-1 K (assembled here, independently of stability.cpp), for the pair, the chain and the
// paper's 4163-element block; and the damped block (Table 2's h = 0.2) against the library's
// bound (stability.hpp), the root of w_max^2 dt^2 + 2 c_max dt = 4.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "rockdem/model/stability.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {
struct Arrangement {
  std::vector<Vec3> positions;
  std::vector<std::pair<int, int>> bonds;
};

// A = M^-1/2 K M^-1/2 over (u, phi) of every element. Per bond, the energy is
// kn/2 (n.(u_j - u_i))^2 + ks/2 |P (u_j - u_i) + r0 n x (phi_i + phi_j)|^2 (README).
Eigen::SparseMatrix<double> scaled_stiffness(const Arrangement& a, double kn, double ks,
                                             double m0, double I0, double r0) {
  const int n = static_cast<int>(a.positions.size());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::Matrix<double, 12, 1> s;
  s << Eigen::Vector3d::Constant(1 / std::sqrt(m0)), Eigen::Vector3d::Constant(1 / std::sqrt(I0)),
      Eigen::Vector3d::Constant(1 / std::sqrt(m0)), Eigen::Vector3d::Constant(1 / std::sqrt(I0));
  for (const auto& [i, j] : a.bonds) {
    const Vec3 nrm = (a.positions[j] - a.positions[i]).normalized();
    Eigen::Matrix3d cross;  // cross * x = n x x
    cross << 0, -nrm.z(), nrm.y(), nrm.z(), 0, -nrm.x(), -nrm.y(), nrm.x(), 0;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - nrm * nrm.transpose();
    Eigen::Matrix<double, 1, 12> bn = Eigen::Matrix<double, 1, 12>::Zero();
    bn << -nrm.transpose(), Eigen::RowVector3d::Zero(), nrm.transpose(), Eigen::RowVector3d::Zero();
    Eigen::Matrix<double, 3, 12> bs;
    bs << -P, r0 * cross, P, r0 * cross;
    Eigen::Matrix<double, 12, 12> k = kn * bn.transpose() * bn + ks * bs.transpose() * bs;
    k = s.asDiagonal() * k * s.asDiagonal();
    const int base[2] = {6 * i, 6 * j};
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        if (k(r, c) != 0.0) t.emplace_back(base[r / 6] + r % 6, base[c / 6] + c % 6, k(r, c));
  }
  Eigen::SparseMatrix<double> A(6 * n, 6 * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

double largest_dense(const Eigen::SparseMatrix<double>& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es{Eigen::MatrixXd(A), Eigen::EigenvaluesOnly};
  return es.eigenvalues().maxCoeff();
}

// Lanczos (no reorthogonalisation: lost orthogonality makes copies of Ritz values, not wrong
// extreme ones) from a seeded random start; the largest Ritz value of the tridiagonal.
double largest_lanczos(const Eigen::SparseMatrix<double>& A, int iterations, unsigned seed) {
  verif::Gaussian g(seed);
  Eigen::VectorXd q(A.rows()), q_old = Eigen::VectorXd::Zero(A.rows());
  for (Eigen::Index k = 0; k < q.size(); ++k) q[k] = g();
  q.normalize();
  std::vector<double> alpha, beta;
  double b = 0.0;
  for (int it = 0; it < iterations; ++it) {
    Eigen::VectorXd w = A * q - b * q_old;
    const double a = q.dot(w);
    w -= a * q;
    alpha.push_back(a);
    b = w.norm();
    if (b < 1e-14 * std::fabs(a)) break;
    beta.push_back(b);
    q_old = q;
    q = w / b;
  }
  const int m = static_cast<int>(alpha.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
  for (int k = 0; k < m; ++k) {
    T(k, k) = alpha[k];
    if (k + 1 < m) T(k, k + 1) = T(k + 1, k) = beta[k];
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es{T, Eigen::EigenvaluesOnly};
  return es.eigenvalues().maxCoeff();
}

// Does the undamped run from seeded random velocities stay bounded over `steps` steps?
// Unstable: kinetic energy grows by more than 1e8 (README: a stable run near the limit
// amplifies it by at most ~1/(8 eps), an unstable one by exp(4 sqrt(2 eps) steps)).
bool stable(const rockdem::CaseConfig& base, const Arrangement& a, double dt, int steps) {
  rockdem::CaseConfig cfg = base;
  cfg.loading.dt = dt;
  std::vector<double> coh(a.bonds.size(), 1e12);
  rockdem::Simulation sim = rockdem::make_simulation(cfg, a.positions, a.bonds, coh, false);
  verif::Gaussian g(12345);
  for (std::size_t e = 0; e < a.positions.size(); ++e) {
    verif::set_velocity(sim, static_cast<int>(e), 1e-3 * Vec3(g(), g(), g()));
    verif::set_angular_velocity(sim, static_cast<int>(e), 1e-3 / cfg.material.r0 * Vec3(g(), g(), g()));
  }
  const rockdem::Observation o0 = rockdem::observe(sim);
  const double ke0 = o0.kinetic_translation + o0.kinetic_rotation;
  // checked every 10 steps and stopped at once: an exploding run must not reach coordinates
  // that the contact search cannot bin (it crashes on them; see the case README)
  for (int n = 1; n <= steps; ++n) {
    rockdem::advance(sim);
    if (sim.non_finite.found) return false;
    if (n % 10 == 0 || n == steps) {
      const rockdem::Observation o = rockdem::observe(sim);
      if (!(o.kinetic_translation + o.kinetic_rotation < 1e8 * ke0)) return false;
    }
  }
  return true;
}

// Bisection on [lo, hi] (lo stable, hi unstable, checked), to a relative width `rel`.
double bisect(const rockdem::CaseConfig& cfg, const Arrangement& a, double lo, double hi,
              double rel, int steps) {
  if (!stable(cfg, a, lo, steps)) return lo;  // bracket wrong: the comparison then fails
  if (stable(cfg, a, hi, steps)) return hi;
  while (hi - lo > rel * lo) {
    const double mid = 0.5 * (lo + hi);
    (stable(cfg, a, mid, steps) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Arrangement line(int n, double r0) {
  Arrangement a;
  for (int k = 0; k < n; ++k) a.positions.push_back(Vec3(2.0 * r0 * k, 0, 0));
  for (int k = 0; k + 1 < n; ++k) a.bonds.push_back({k, k + 1});
  return a;
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const rockdem::Material& m = cfg.material;
  const double I0 = 0.4 * m.m0 * m.r0 * m.r0;  // solid sphere, as MODEL.md states
  const int steps = static_cast<int>(check.param("steps"));
  const double rel = check.param("bisection_rel_width");
  rockdem::CaseConfig stiff = cfg;  // negative control: every stiffness 1% up
  stiff.material.kn *= 1.01;
  stiff.material.ks *= 1.01;
  stiff.material.kr *= 1.01;

  // pair: expected value analytic (README); the eigen-solve is compared with it too
  const Arrangement pair = line(2, m.r0), chain = line(3, m.r0);
  const double pair_eig = 2.0 / std::sqrt(largest_dense(scaled_stiffness(pair, m.kn, m.ks, m.m0, I0, m.r0)));
  check.compare("pair_dt_eigen", pair_eig);
  const double pair_dt = check.tol("pair_dt_bisection").expected;
  check.compare("pair_dt_bisection", bisect(cfg, pair, 0.98 * pair_dt, 1.02 * pair_dt, rel, steps));
  check.control("pair_dt_bisection", bisect(stiff, pair, 0.98 * pair_dt, 1.02 * pair_dt, rel, steps));

  // chain: expected from the dense eigen-solve; Lanczos checked against it
  const Eigen::SparseMatrix<double> Ac = scaled_stiffness(chain, m.kn, m.ks, m.m0, I0, m.r0);
  const double chain_eig = 2.0 / std::sqrt(largest_dense(Ac));
  check.compare("chain_lanczos_vs_dense", 2.0 / std::sqrt(largest_lanczos(Ac, 18, 7)) / chain_eig,
                {1.0, 1e-9, 0.0});
  check.compare("chain_dt_bisection_over_eigen", bisect(cfg, chain, 0.98 * chain_eig, 1.02 * chain_eig, rel, steps) / chain_eig,
                check.tol("chain_dt_bisection_over_eigen"));
  check.control("chain_dt_bisection_over_eigen",
                bisect(stiff, chain, 0.98 * chain_eig, 1.02 * chain_eig, rel, steps) / chain_eig);

  // the paper's block, no walls (free surfaces)
  const rockdem::FccBlock fb = rockdem::fcc_block({15, 15, 37}, m.r0);
  const Arrangement block{fb.positions, fb.bonds};
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::SparseMatrix<double> Ab = scaled_stiffness(block, m.kn, m.ks, m.m0, I0, m.r0);
  const double block_eig = 2.0 / std::sqrt(largest_lanczos(Ab, static_cast<int>(check.param("lanczos_iterations")), 7));
  const double block_eig2 = 2.0 / std::sqrt(largest_lanczos(Ab, static_cast<int>(check.param("lanczos_iterations")), 99));
  check.compare("block_lanczos_seed_independence", block_eig2 / block_eig, {1.0, 1e-6, 0.0});
  check.compare("block_elements", static_cast<double>(block.positions.size()));
  const double block_bis = bisect(cfg, block, 0.98 * block_eig, 1.02 * block_eig, rel, steps);
  check.compare("block_dt_bisection_over_eigen", block_bis / block_eig);
  check.control("block_dt_bisection_over_eigen",
                bisect(stiff, block, 0.98 * block_eig, 1.02 * block_eig, rel, steps) / block_eig);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // the damped block: the library's bound on the same network (no walls) against this case's
  // eigenvalue, against the closed-form root (README), and against bisection on real runs
  rockdem::CaseConfig damped = cfg;
  const double h = check.param("h_damped");
  damped.material.hn = damped.material.hs = damped.material.hr = h;
  const auto t1 = std::chrono::steady_clock::now();
  const rockdem::StabilityBound lib =
      rockdem::stability_bound(block.positions, block.bonds, damped.material, damped.walls, {});
  const double lib_secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  check.compare("library_undamped_over_block_limit", lib.undamped_dt / block_eig);
  const double ratio = 2.0 * h * std::sqrt(m.m0 / m.ks);  // a/k of every damper (kn = ks)
  const double w2 = 4.0 / (block_eig * block_eig);
  check.compare("library_damped_over_closed_form", lib.dt / (-ratio + std::sqrt(ratio * ratio + 4.0 / w2)));
  const auto t2 = std::chrono::steady_clock::now();
  const double damped_bis = bisect(damped, block, 0.99 * lib.dt, 1.03 * lib.dt,
                                   check.param("damped_bisection_rel_width"),
                                   static_cast<int>(check.param("damped_steps")));
  const double damped_secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
  check.compare("block_damped_dt_bisection_over_bound", damped_bis / lib.dt);
  // control: dampers 2% stronger in the runs (the limit moves by -1.6%), same bound
  rockdem::CaseConfig more = damped;
  more.material.hn = more.material.hs = more.material.hr = 1.02 * h;
  check.control("block_damped_dt_bisection_over_bound",
                bisect(more, block, 0.99 * lib.dt, 1.03 * lib.dt, check.param("damped_bisection_rel_width"),
                       static_cast<int>(check.param("damped_steps"))) / lib.dt);

  // where the numbers sit (reported, and checked as orderings)
  const double paper_bound = 2.0 * std::sqrt(m.m0 / m.ks), paper_dt = 1e-4;
  rockdem::CaseConfig paper = damped;
  paper.sample.grid = {15, 15, 37};
  const rockdem::StabilityBound with_walls = rockdem::stability_bound(paper);
  std::printf("block: 2/w_max = %.6e s (Lanczos), bisection %.6e s; paper dt %.1e s = %.3f of it;\n"
              "       paper bound 2 sqrt(m0/ks) = %.4e s = %.2f x the limit (%.1f s)\n"
              "damped (h = %.2f): library bound %.6e s (%d Lanczos steps, %.3f s; undamped %.6e s), bisection %.6e s = %.5f x (%.1f s)\n"
              "paper's sample with walls: undamped %.6e s, damped %.6e s; paper dt = %.3f of the damped bound\n",
              block_eig, block_bis, paper_dt, paper_dt / block_eig, paper_bound, paper_bound / block_eig,
              secs, h, lib.dt, lib.iterations, lib_secs, lib.undamped_dt, damped_bis, damped_bis / lib.dt, damped_secs,
              with_walls.undamped_dt, with_walls.dt, paper_dt / with_walls.dt);
  check.compare("block_dt_eigen", block_eig);
  check.compare("paper_bound_over_block_limit", paper_bound / block_eig);
  check.compare("paper_dt_over_damped_bound", paper_dt / with_walls.dt);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "11_time_step_stability", checks); }
