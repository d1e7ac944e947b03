// Case 07: Coulomb friction of a broken pair and of an element on a wall, driven
// kinematically through the pure laws (README.md).
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "rockdem/laws/pair_law.hpp"
#include "rockdem/laws/wall_law.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

struct StepOut {
  Vec3 fs, moment;
  double friction;  // J this step
  double slip;      // |tangential slip| imposed this step, m
};

struct Result {
  double stick_fs_over_ks_slip, stick_friction, slide_fs_over_mu_fn, moment_over_r0_mu_fn,
      friction_energy, plastic_sum_energy;
};

// Runs `steps` steps of a driver (the travel is three elastic ranges, README); limit = mu fn
// and k = shear stiffness of the nominal case.
Result drive(const std::function<StepOut()>& step, long steps, double limit, double k,
             double r0) {
  Result r{};
  double slip = 0.0, friction = 0.0, plastic = 0.0, fs_old = 0.0;
  const long stick_end = static_cast<long>(0.99 * steps / 3.0);  // 99% of the elastic range
  const long stick_half = steps / 6;                               // half of it
  StepOut o{Vec3::Zero(), Vec3::Zero(), 0.0, 0.0};
  for (long n = 1; n <= steps; ++n) {
    o = step();
    slip += o.slip;
    friction += o.friction;
    plastic += limit * (o.slip - (o.fs.norm() - fs_old) / k);
    fs_old = o.fs.norm();
    if (n == stick_half) r.stick_fs_over_ks_slip = o.fs.norm() / (k * slip);
    if (n == stick_end) r.stick_friction = friction;
  }
  r.slide_fs_over_mu_fn = o.fs.norm() / limit;
  r.moment_over_r0_mu_fn = o.moment.norm() / (r0 * limit);
  r.friction_energy = friction;
  r.plastic_sum_energy = plastic;
  return r;
}

// `law` is the configuration the laws use; `nominal` sets the drive (fn, steps, expectations).
Result run(const std::string& where, const rockdem::CaseConfig& law,
           const rockdem::CaseConfig& nominal, double fn, double ds, double travel) {
  const rockdem::Material& mat = nominal.material;
  const rockdem::PairConstants pc(law.material);
  const rockdem::WallConstants wc(law.material, law.walls);
  const double dt = nominal.loading.dt, r0 = mat.r0;
  const bool pair = where.rfind("pair", 0) == 0, spin = where.find("spin") != std::string::npos;
  const double k = pair ? mat.ks : nominal.walls.stiffness_factor * mat.ks;
  const double limit = (pair ? mat.mu : nominal.walls.mu) * fn;
  const long steps = std::lround(travel * limit / k / ds);
  const double kn = pair ? mat.kn : nominal.walls.stiffness_factor * mat.kn;
  const double a = 2 * r0 - fn / kn;  // pair: centre distance; wall: r0 - overlap below
  rockdem::PairState state = rockdem::PairState::broken;
  double fn_hist = 0.0;
  Vec3 fs = Vec3::Zero(), d_prev(a, 0, 0);
  long n = 0;
  std::function<StepOut()> step;
  if (pair) {
    step = [&]() {
      ++n;
      Vec3 d = d_prev, dphi = Vec3::Zero();
      if (spin) dphi = Vec3(0, 0, ds / (2 * r0));  // both elements: contact slip 2 r0 dphi
      else d = a * Vec3(std::cos(n * ds / a), std::sin(n * ds / a), 0);  // |d| constant
      const rockdem::PairStep s = rockdem::pair_law(
          d, d_prev, {dphi, dphi}, {state, 0.0, fn_hist, fs}, pc, law.model.rotation_slip, dt);
      const Vec3 nrm = d.normalized(), g = d - d_prev;
      const double slip = spin ? 2 * r0 * dphi.norm() : (g - g.dot(nrm) * nrm).norm();
      state = s.state;
      fn_hist = s.fn;
      fs = s.fs;
      d_prev = d;
      return StepOut{s.fs, s.moment, s.friction, slip};
    };
  } else {
    const double gap = r0 - fn / kn;
    step = [&, gap]() {
      const Vec3 du = spin ? Vec3::Zero() : Vec3(ds, 0, 0);
      const Vec3 dphi = spin ? Vec3(0, ds / r0, 0) : Vec3::Zero();
      const rockdem::WallStep s = rockdem::wall_law(gap, 0.0, Vec3::UnitZ(), du, dphi, fs, wc, dt);
      fs = s.fs;
      return StepOut{s.fs, s.moment, s.friction, ds};
    };
  }
  return drive(step, steps, limit, k, r0);
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double fn = check.param("fn"), ds = check.param("ds_per_step"),
               travel = check.param("travel_over_elastic");
  rockdem::CaseConfig wrong = cfg;  // negative control: mu (elements and wall) 1% high
  wrong.material.mu *= 1.01;
  wrong.walls.mu *= 1.01;
  for (const std::string where : {"pair_translate", "pair_spin", "wall_translate", "wall_spin"}) {
    const Result r = run(where, cfg, cfg, fn, ds, travel);
    check.compare(where + "_stick_fs_over_ks_slip", r.stick_fs_over_ks_slip);
    check.compare(where + "_stick_friction", r.stick_friction);
    check.compare(where + "_slide_fs_over_mu_fn", r.slide_fs_over_mu_fn);
    check.compare(where + "_moment_over_r0_mu_fn", r.moment_over_r0_mu_fn);
    check.compare(where + "_friction_energy", r.friction_energy);
    check.compare(where + "_plastic_sum_energy", r.plastic_sum_energy);
    const Result w = run(where, wrong, cfg, fn, ds, travel);
    check.control(where + "_slide_fs_over_mu_fn", w.slide_fs_over_mu_fn);
    check.control(where + "_friction_energy", w.friction_energy);
  }
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "07_friction", checks); }
