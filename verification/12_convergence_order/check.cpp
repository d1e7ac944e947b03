// Case 12: convergence order of the step: error against dt over five halvings.
#include <cmath>
#include <cstdio>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {
// Least-squares slope of ln e against ln dt.
double fitted_order(const std::vector<double>& dt, const std::vector<double>& e) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < dt.size(); ++k) x.push_back(std::log(dt[k])), y.push_back(std::log(e[k]));
  return verif::line_fit(x, y).slope;
}

// Pair of case 01 (optionally damped): x at time T.
double pair_x(rockdem::CaseConfig cfg, double dt, double T, double v_rel) {
  cfg.loading.dt = dt;
  rockdem::Simulation sim = verif::make_pair(cfg, Vec3::UnitX(), true, 1e12);
  verif::set_velocity(sim, 0, Vec3(-0.5 * v_rel, 0, 0));
  verif::set_velocity(sim, 1, Vec3(+0.5 * v_rel, 0, 0));
  verif::bonds_at_rest_at_t(sim);
  const long steps = std::lround(T / dt);
  for (long n = 0; n < steps; ++n) rockdem::advance(sim);
  return (sim.el.u[1] - sim.el.u[0]).norm() - 2.0 * cfg.material.r0;
}

// 14-element bonded fcc cluster with seeded random velocities and spins: all positions and
// rotations at time T.
Eigen::VectorXd cluster_state(rockdem::CaseConfig cfg, double dt, double T) {
  cfg.loading.dt = dt;
  const rockdem::FccBlock b = rockdem::fcc_block({3, 3, 3}, cfg.material.r0);
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, b.positions, b.bonds, std::vector<double>(b.bonds.size(), 1e12), false);
  verif::Gaussian g(2024);
  for (std::size_t e = 0; e < b.positions.size(); ++e) {
    verif::set_velocity(sim, static_cast<int>(e), 1e-2 * Vec3(g(), g(), g()));
    verif::set_angular_velocity(sim, static_cast<int>(e), 1e-2 / cfg.material.r0 * Vec3(g(), g(), g()));
  }
  verif::bonds_at_rest_at_t(sim);
  const long steps = std::lround(T / dt);
  for (long n = 0; n < steps; ++n) rockdem::advance(sim);
  Eigen::VectorXd s(6 * b.positions.size());
  for (std::size_t e = 0; e < b.positions.size(); ++e) {
    s.segment<3>(6 * e) = sim.el.u[e];
    s.segment<3>(6 * e + 3) = cfg.material.r0 * sim.el.phi[e];
  }
  return s;
}

struct Orders {
  double pair, pair_damped, cluster;
};

Orders measure(const verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double dt0 = check.param("dt0"), T = check.param("T"), v_rel = check.param("v_rel");
  const int halvings = static_cast<int>(check.param("halvings"));
  const double kn = check.case_keys().at("material.kn").get<double>(), m0 = check.case_keys().at("sample.mass").get<double>();
  const double w = std::sqrt(2.0 * kn / m0);  // README
  std::vector<double> dts, e_pair, e_damped, e_cluster;
  rockdem::CaseConfig damped = cfg;
  damped.material.hn = check.param("hn_damped");
  std::vector<double> xd;
  std::vector<Eigen::VectorXd> sc;
  for (int k = 0; k <= halvings + 1; ++k) {
    const double dt = dt0 / std::pow(2.0, k);
    xd.push_back(pair_x(damped, dt, T, v_rel));
    sc.push_back(cluster_state(cfg, dt, T));
    if (k <= halvings) {
      dts.push_back(dt);
      e_pair.push_back(std::fabs(pair_x(cfg, dt, T, v_rel) - v_rel / w * std::sin(w * T)));
    }
  }
  for (int k = 0; k <= halvings; ++k) {  // successive differences: no reference solution needed
    e_damped.push_back(std::fabs(xd[k] - xd[k + 1]));
    e_cluster.push_back((sc[k] - sc[k + 1]).norm());
  }
  return {fitted_order(dts, e_pair), fitted_order(dts, e_damped), fitted_order(dts, e_cluster)};
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const Orders o = measure(check, cfg);
  check.compare("order_pair_undamped", o.pair);
  check.compare("order_pair_damped", o.pair_damped);
  check.compare("order_cluster_undamped", o.cluster);
  // negative control: the undamped orders claimed for the damped scheme, and vice versa
  check.control("order_pair_undamped", o.pair_damped);
  check.control("order_pair_damped", o.pair);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "12_convergence_order", checks); }
