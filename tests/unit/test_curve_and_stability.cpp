// Curve features on synthetic curves with known answers; the stability bound against the
// pair's analytic modes, a dense eigen-solve of a small block, and real damped runs.
#include <catch2/catch.hpp>
#include <omp.h>

#include <Eigen/Dense>
#include <random>

#include "rockdem/analysis/curve_analysis.hpp"
#include "rockdem/model/sample.hpp"
#include "rockdem/model/simulation.hpp"
#include "rockdem/model/stability.hpp"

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

namespace {
// The positive root of w2 dt^2 + 2 c dt = 4 (MODEL.md, stability).
double damped_root(double w2, double c) { return (-c + std::sqrt(c * c + 4.0 * w2)) / w2; }
}  // namespace

TEST_CASE("stability bound of one bonded pair: w^2 = 7 ks/m0 or 2 kn/m0 and the damped root", "[stability]") {
  Material m;  // Table 2: kr = 2 r0 ks, h = 0.2 for all three dampers
  Walls w;
  const std::vector<Vec3> p{Vec3::Zero(), Vec3(2 * m.r0, 0, 0)};
  // shear with rotation: slip Y - r0 Theta over inertias m0/2 and I0/2: w^2 = 7 ks/m0
  StabilityBound b = stability_bound(p, {{0, 1}}, m, w, {});
  CHECK_THAT(b.omega2_max, WithinRel(7 * m.ks / m.m0, 1e-10));
  CHECK_THAT(b.undamped_dt, WithinRel(2 * std::sqrt(m.m0 / (7 * m.ks)), 1e-10));
  // C = r K with r = a/k = 2 h sqrt(m0/k) for every damper: c = r w^2 on the same mode
  const double r = 2 * 0.2 * std::sqrt(m.m0 / m.ks);
  CHECK_THAT(b.damping_rate, WithinRel(r * 7 * m.ks / m.m0, 1e-10));
  CHECK_THAT(b.dt, WithinRel(damped_root(7 * m.ks / m.m0, r * 7 * m.ks / m.m0), 1e-10));
  CHECK_THAT(b.dt, WithinRel(4.8178e-4, 1e-4));
  // a stiffer normal spring: the stretch w^2 = 2 kn/m0 is the top of M^-1 K, while the
  // shear-rotation mode keeps the top of M^-1 C, 7 a_s/m0 > 2 a_n/m0 = 2 sqrt(5) a_s/m0
  m.kn = 5 * m.ks;
  b = stability_bound(p, {{0, 1}}, m, w, {});
  CHECK_THAT(b.omega2_max, WithinRel(2 * m.kn / m.m0, 1e-10));
  CHECK_THAT(b.damping_rate, WithinRel(7 * m.as() / m.m0, 1e-10));
  CHECK_THAT(b.dt, WithinRel(damped_root(2 * m.kn / m.m0, 7 * m.as() / m.m0), 1e-10));
  // no damping: the undamped 2 / w_max
  m.hn = m.hs = m.hr = 0.0;
  b = stability_bound(p, {{0, 1}}, m, w, {});
  CHECK_THAT(b.dt, WithinRel(2 / std::sqrt(2 * m.kn / m.m0), 1e-12));
}

TEST_CASE("stability bound of one element on a wall: w^2 = 3.5 ksw/m0", "[stability]") {
  // slip u_x + r0 phi_y at the contact point, inertias m0 and I0: ksw (1/m0 + r0^2/I0)
  Material m;
  Walls w;
  w.stiffness_factor = 2.0;
  for (const double side : {1.0, -1.0}) {
    const StabilityBound b = stability_bound({Vec3::Zero()}, {}, m, w, {{0, Vec3(0, 0, side)}});
    CHECK_THAT(b.omega2_max, WithinRel(3.5 * 2.0 * m.ks / m.m0, 1e-10));
    // the wall's dampers use its own stiffness: a/k = 2 h sqrt(m0 / ksw) on both rows
    CHECK_THAT(b.damping_rate, WithinRel(2 * 0.2 * std::sqrt(m.m0 / (2.0 * m.ks)) * b.omega2_max, 1e-10));
  }
}

TEST_CASE("stability bound of a small block equals the dense eigen-solve of M^-1 K", "[stability]") {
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
  const StabilityBound s = stability_bound(b.positions, b.bonds, m, w, {});
  CHECK_THAT(s.omega2_max, WithinRel(w2max, 1e-6));  // Lanczos converged to 1e-7 per 10 steps
  CHECK(s.iterations <= 6 * static_cast<int>(n));
  // the case's own sample: walls add springs, so the bound can only be lower
  CaseConfig cfg;
  cfg.sample.grid = {3, 3, 4};
  const StabilityBound sw = stability_bound(cfg);
  CHECK(sw.omega2_max >= s.omega2_max * (1 - 1e-6));
  CHECK(sw.dt <= s.dt * (1 + 1e-6));
  // the operator is applied in parallel, each element summing its terms in a fixed order:
  // the same bits for any number of threads (3 leaves uneven shares)
  const int threads = omp_get_max_threads();
  for (int t : {1, 3}) {
    omp_set_num_threads(t);
    const StabilityBound st = stability_bound(cfg);
    CHECK(st.omega2_max == sw.omega2_max);
    CHECK(st.dt == sw.dt);
    CHECK(st.iterations == sw.iterations);
  }
  omp_set_num_threads(threads);
}

namespace {
// Largest total energy (kinetic + elastic) over `steps` of a free damped block from seeded
// random velocities and spins, relative to its start; stops once it passed 1e8.
double energy_growth(const CaseConfig& cfg, const FccBlock& b, int steps) {
  Simulation sim = make_simulation(cfg, b.positions, b.bonds, std::vector<double>(b.bonds.size(), 1e12), false);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dt = cfg.loading.dt, r0 = cfg.material.r0;
  for (std::size_t e = 0; e < b.positions.size(); ++e) {
    sim.el.v[e] = 1e-3 * Vec3(u(rng), u(rng), u(rng));
    sim.el.omega[e] = 1e-3 / r0 * Vec3(u(rng), u(rng), u(rng));
    sim.el.u_prev[e] = sim.el.u[e] - dt * sim.el.v[e];
    sim.el.phi_prev[e] = sim.el.phi[e] - dt * sim.el.omega[e];
  }
  auto energy = [&] {
    const Observation o = observe(sim);
    return o.kinetic_translation + o.kinetic_rotation + o.elastic_stored;
  };
  const double e0 = energy();
  double growth = 1.0;
  for (int n = 0; n < steps && growth < 1e8 && !sim.non_finite.found; ++n) {
    advance(sim);
    growth = std::max(growth, energy() / e0);
  }
  return sim.non_finite.found ? 1e300 : growth;
}
}  // namespace

TEST_CASE("stability bound is sharp for a damped block run: 0.98 x stays bounded and 1.05 x blows up", "[stability]") {
  // Table 2's dampers (h = 0.2 throughout, kr = 2 r0 ks) are proportional to the springs,
  // C = r K: the top mode of M^-1 K meets the Jury limit first, so the bound is the limit
  CaseConfig cfg;
  cfg.loading.strain_rate = 0.0;
  const FccBlock b = fcc_block({3, 3, 4}, cfg.material.r0);
  const double bound = stability_bound(b.positions, b.bonds, cfg.material, cfg.walls, {}).dt;
  cfg.loading.dt = 0.98 * bound;
  const double below = energy_growth(cfg, b, 600);
  CHECK(below < 10.0);
  cfg.loading.dt = 1.05 * bound;
  const double above = energy_growth(cfg, b, 600);
  CHECK(above > 1e6);
  INFO("damped bound " << bound << " s");
  // the undamped 2 / w_max, a bound that leaves the dampers out, accepts this blow-up
  CHECK(1.05 * bound < stability_bound(b.positions, b.bonds, cfg.material, cfg.walls, {}).undamped_dt);

  // unequal dampers: w_max and c_max on different modes, so the bound is safe (not sharp)
  cfg.material.hn = 0.6;
  cfg.material.hs = cfg.material.hr = 0.1;
  cfg.loading.dt = 0.98 * stability_bound(b.positions, b.bonds, cfg.material, cfg.walls, {}).dt;
  CHECK(energy_growth(cfg, b, 600) < 10.0);
}
