#include "verify.hpp"

#include "rockdem/io/case_file.hpp"

#include <gsl/gsl_fit.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace verif {

namespace {
// expected.json; a parse error names the file and the offset.
nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}
}  // namespace

bool within(double measured, const Tol& t) {
  if (!std::isfinite(measured)) return false;
  return std::fabs(measured - t.expected) <= std::max(t.abs_tol, t.rel_tol * std::fabs(t.expected));
}

Check::Check(std::string case_name, const std::string& expected_path, std::string csv_path)
    : case_(std::move(case_name)), csv_(std::move(csv_path)), doc_(read_json(expected_path)) {}

Tol Check::tol(const std::string& quantity) const {
  const nlohmann::json& q = doc_.at("quantities").at(quantity);
  return {q.at("expected").get<double>(), q.at("rel_tol").get<double>(), q.at("abs_tol").get<double>()};
}

std::array<int, 3> Check::grid(const std::string& key) const {
  const nlohmann::json& g = params().at(key);
  if (!g.is_array() || g.size() != 3) throw std::runtime_error("parameter '" + key + "': expected [nx, ny, nz]");
  return {g[0].get<int>(), g[1].get<int>(), g[2].get<int>()};
}

bool Check::compare(const std::string& quantity, double measured) {
  return compare(quantity, measured, tol(quantity));
}
bool Check::compare(const std::string& quantity, double measured, const Tol& t) {
  const bool ok = within(measured, t);
  rows_.push_back({quantity, measured, t, ok});
  return ok;
}
bool Check::control(const std::string& quantity, double measured) {
  const Tol t = tol(quantity);
  const bool rejected = !within(measured, t);
  rows_.push_back({"control:" + quantity, measured, t, rejected});
  ++controls_;
  return rejected;
}

int Check::finish() {
  std::ofstream f(csv_);
  f << "case,quantity,measured,expected,rel_tol,abs_tol,pass\n";
  bool all = true;
  for (const Row& r : rows_) {
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%.12g,%.12g,%.3g,%.3g,%d\n", case_.c_str(),
                  r.quantity.c_str(), r.measured, r.tol.expected, r.tol.rel_tol, r.tol.abs_tol,
                  r.pass ? 1 : 0);
    f << line;
    std::printf("%-4s %-44s measured %-14.8g expected %-14.8g rel %.1e abs %.1e\n",
                r.pass ? "ok" : "FAIL", r.quantity.c_str(), r.measured, r.tol.expected,
                r.tol.rel_tol, r.tol.abs_tol);
    all = all && r.pass;
  }
  if (!f) {
    std::printf("FAIL cannot write %s\n", csv_.c_str());
    return 1;
  }
  if (controls_ == 0) {
    std::printf("FAIL no negative control ran\n");
    return 1;
  }
  std::printf("%s: %s\n", case_.c_str(), all ? "passed" : "FAILED");
  return all ? 0 : 1;
}

int case_main(int argc, char** argv, const char* case_name, Checks checks) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s expected.json out.csv\n", argc > 0 ? argv[0] : case_name);
    return 2;
  }
  try {
    Check check(case_name, argv[1], argv[2]);
    checks(check, config_from(check.case_keys()));
    return check.finish();
  } catch (const std::exception& e) {
    std::printf("FAIL %s: %s\n", case_name, e.what());
    return 1;
  }
}

rockdem::CaseConfig config_from(const nlohmann::json& case_keys) {
  rockdem::CaseConfig cfg;
  cfg.loading.strain_rate = 0.0;
  for (const auto& [key, value] : case_keys.items()) rockdem::set_number(cfg, key, value.get<double>());
  return cfg;
}

void set_velocity(rockdem::Simulation& sim, int e, const rockdem::Vec3& v) {
  sim.el.v[e] = v;
  sim.el.u_prev[e] = sim.el.u[e] - sim.cfg.loading.dt * v;
}
void set_angular_velocity(rockdem::Simulation& sim, int e, const rockdem::Vec3& w) {
  sim.el.omega[e] = w;
  sim.el.phi_prev[e] = sim.el.phi[e] - sim.cfg.loading.dt * w;
}

}  // namespace verif

namespace verif {
rockdem::Simulation make_pair(const rockdem::CaseConfig& cfg, const rockdem::Vec3& axis,
                              bool bonded, double c, double gap) {
  const double a = 2.0 * cfg.material.r0 + gap;
  const std::vector<rockdem::Vec3> pos{rockdem::Vec3::Zero(), a * axis};
  std::vector<std::pair<int, int>> bonds;
  std::vector<double> coh;
  if (bonded) {
    bonds.push_back({0, 1});
    coh.push_back(c);
  }
  return rockdem::make_simulation(cfg, pos, bonds, coh, false);
}
}  // namespace verif

#include "rockdem/laws/pair_kinematics.hpp"

namespace verif {
void bonds_at_rest_at_t(rockdem::Simulation& sim) {
  const rockdem::Material& m = sim.cfg.material;
  auto& P = sim.pairs;
  const auto& E = sim.el;
  for (std::size_t p = 0; p < P.size(); ++p) {
    if (P.state[p] != rockdem::PairState::bonded) continue;
    const int i = P.i[p], j = P.j[p];
    const rockdem::PairKinematics k =
        rockdem::pair_kinematics<rockdem::Vec3>(E.u[j] - E.u[i], E.u_prev[j] - E.u_prev[i]);
    const rockdem::Vec3 ds_rot = rockdem::rotational_slip<rockdem::Vec3>(
        sim.cfg.model.rotation_slip, true, E.phi[i] - E.phi_prev[i], E.phi[j] - E.phi_prev[j], k.n, m.r0);
    P.fn[p] = m.kn * k.dn;                       // fn(t) = fn(t - dt) - kn dn = 0
    P.fs[p] = -(m.ks * k.ds + m.ks_rot() * ds_rot);  // fs(t) = fs(t - dt) + ks ds + ... = 0
  }
}
Line line_fit(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) throw std::runtime_error("line_fit: needs two or more (x, y) points");
  Line l{};
  double cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &l.intercept, &l.slope, &cov00, &cov01, &cov11, &sumsq);
  return l;
}

Gaussian::Gaussian(unsigned long seed)
    : rng_(gsl_rng_alloc(gsl_rng_mt19937), [](void* r) { gsl_rng_free(static_cast<gsl_rng*>(r)); }) {
  gsl_rng_set(static_cast<gsl_rng*>(rng_.get()), seed);
}
double Gaussian::operator()() { return gsl_ran_gaussian_ziggurat(static_cast<gsl_rng*>(rng_.get()), 1.0); }

}  // namespace verif
