// Case 06: Mohr-Coulomb failure envelope of a bond, driven kinematically through the pure
// pair law (README.md).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rockdem/laws/pair_law.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

struct Break {
  bool broke = false;
  double fn = 0.0, fs = 0.0;
};

struct Drive {
  rockdem::PairConstants m;
  double cohesion, dt;
  rockdem::RotationSlip reading;
  rockdem::PairState state = rockdem::PairState::bonded;
  double fn = 0.0;
  Vec3 fs = Vec3::Zero();
  Vec3 d_prev = Vec3::Zero();
  // one step of the law with j (relative to i) moved to d, no rotations; true on the break
  bool to(const Vec3& d, Break& b) {
    const rockdem::PairStep r = rockdem::pair_law(d, d_prev, {Vec3::Zero(), Vec3::Zero()},
                                                  {state, cohesion, fn, fs}, m, reading, dt);
    state = r.state;
    fn = r.fn;
    fs = r.fs;
    d_prev = d;
    if (r.broke) b = {true, r.break_fn, r.break_fs};
    return r.broke;
  }
};

// Hold the bond at normal force fn_target (centre distance a = 2 r0 - fn/kn, reached in
// `preload` steps along x), then turn j about i at constant |d| = a by ds per step.
Break envelope_point(const rockdem::CaseConfig& cfg, double fn_target, int preload, double ds) {
  const rockdem::Material& mat = cfg.material;
  Drive drv{rockdem::PairConstants(mat), mat.c, cfg.loading.dt, cfg.model.rotation_slip, rockdem::PairState::bonded, 0.0, Vec3::Zero(), Vec3::Zero()};
  const double a0 = 2 * mat.r0, a = a0 - fn_target / mat.kn;
  drv.d_prev = Vec3(a0, 0, 0);
  Break b;
  for (int k = 1; k <= preload; ++k)
    if (drv.to(Vec3(a0 + (a - a0) * k / preload, 0, 0), b)) return b;  // must not break here
  const double dtheta = ds / a;
  const long max_steps = std::lround(10 * (mat.c + mat.mu * std::fabs(fn_target)) / (mat.ks * ds));
  for (long k = 1; k <= max_steps; ++k)
    if (drv.to(a * Vec3(std::cos(k * dtheta), std::sin(k * dtheta), 0), b)) return b;
  return b;
}

// Pull the pair apart along x by dn per step, no shear.
Break tension(const rockdem::CaseConfig& cfg, double dn) {
  const rockdem::Material& mat = cfg.material;
  Drive drv{rockdem::PairConstants(mat), mat.c, cfg.loading.dt, cfg.model.rotation_slip, rockdem::PairState::bonded, 0.0, Vec3::Zero(), Vec3::Zero()};
  drv.d_prev = Vec3(2 * mat.r0, 0, 0);
  Break b;
  const long max_steps = std::lround(10 * mat.c / mat.mu / (mat.kn * dn));
  for (long k = 1; k <= max_steps; ++k)
    if (drv.to(Vec3(2 * mat.r0 + k * dn, 0, 0), b)) return b;
  return b;
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const int preload = static_cast<int>(check.param("preload_steps"));
  const double ds = check.param("ds_per_step"), dn = check.param("dn_per_step");
  const nlohmann::json& targets = check.params().at("fn_targets");
  const double inc = cfg.material.ks * ds;

  rockdem::CaseConfig wrong = cfg;  // negative control: cohesion 1% low
  wrong.material.c *= 0.99;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    char key[32];
    std::snprintf(key, sizeof key, "envelope_%02zu_", k);
    const std::string base(key);
    const Break b = envelope_point(cfg, targets[k].get<double>(), preload, ds);
    const double nan = std::nan("");
    check.compare(base + "fs", b.broke ? b.fs : nan);
    check.compare(base + "fn", b.broke ? b.fn : nan);
    check.compare(base + "overshoot",
                  b.broke ? (b.fs - (cfg.material.c + cfg.material.mu * b.fn)) / inc : nan);
    const Break w = envelope_point(wrong, targets[k].get<double>(), preload, ds);
    check.control(base + "fs", w.broke ? w.fs : nan);
  }
  const Break t = tension(cfg, dn);
  check.compare("tension_fn", t.broke ? t.fn : std::nan(""));
  const Break tw = tension(wrong, dn);
  check.control("tension_fn", tw.broke ? tw.fn : std::nan(""));
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "06_bond_failure_envelope", checks); }
