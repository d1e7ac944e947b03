// generators.hpp: rapidcheck generators of random valid rockdem states, for property tests.
//
// Reproducing a failure: rapidcheck prints "Using configuration: seed=..." on its first use
// and the shrunk counterexample on failure; rerun with
//   RC_PARAMS="seed=<that seed>" ./property_tests "<test name>"
// (RC_PARAMS="max_success=1000" searches harder; "verbose_progress=1" shows progress).
//
// Every generator returns a state that satisfies the library's preconditions: unit normals
// well defined (|d| near 2 r0), shear histories tangent to the previous normal, bonds sorted
// (i < j) as fcc_block gives them, damping factors in [0, 1], stable time steps.
#pragma once
#include <rapidcheck.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "rockdem/model/case_config.hpp"
#include "rockdem/io/case_file.hpp"
#include "rockdem/model/sample.hpp"
#include "rockdem/model/simulation.hpp"
#include "rockdem/model/stability.hpp"
#include "rockdem/model/state.hpp"

namespace rockdem::prop {

// ---- scalars and vectors -------------------------------------------------------------------

// Uniform in [lo, hi] on a grid of 2^30 points (shrinks toward lo).
inline rc::Gen<double> real(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange<long>(0, (1L << 30) + 1), [lo, hi](long k) {
    return lo + (hi - lo) * (static_cast<double>(k) / static_cast<double>(1L << 30));
  });
}
// Log-uniform in [lo, hi], lo > 0.
inline rc::Gen<double> log_real(double lo, double hi) {
  return rc::gen::map(real(std::log(lo), std::log(hi)), [](double x) { return std::exp(x); });
}
// Components uniform in [-a, a].
inline rc::Gen<Vec3> vec(double a) {
  return rc::gen::apply([](double x, double y, double z) { return Vec3(x, y, z); }, real(-a, a),
                        real(-a, a), real(-a, a));
}
// Unit vector: a normalised point of the cube (not uniform on the sphere, which the
// properties do not need; near-zero points are rejected).
inline rc::Gen<Vec3> unit_vec() {
  return rc::gen::map(rc::gen::suchThat(vec(1.0), [](const Vec3& v) { return v.norm() > 1e-3; }),
                      [](const Vec3& v) { return Vec3(v.normalized()); });
}
// The part of v tangent to the unit vector n.
inline Vec3 tangent_part(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

// A proper rotation (axis uniform-ish, angle in [0, pi]).
inline rc::Gen<Eigen::Matrix3d> rotation() {
  return rc::gen::apply(
      [](const Vec3& axis, double angle) {
        return Eigen::Matrix3d(Eigen::AngleAxisd(angle, axis));
      },
      unit_vec(), real(0.0, M_PI));
}

// ---- parameters ----------------------------------------------------------------------------

// Material around the paper's Table 2, each value drawn over a decade or its whole range.
// paper_ratios: kr = 2 r0 ks and hr = hs (the paper's own values; needed for objectivity of the
// contact-point reading and for a definite viscous power, MODEL.md).
inline rc::Gen<Material> material(bool paper_ratios) {
  return rc::gen::exec([paper_ratios] {
    Material m;
    m.r0 = *real(0.02, 0.08);
    m.m0 = *real(0.5, 2.0);
    m.ks = *log_real(1e5, 1e7);
    m.kn = *log_real(1e5, 1e7);
    m.kr = paper_ratios ? 2.0 * m.r0 * m.ks : *log_real(1e3, 1e6);
    m.c = *real(10.0, 500.0);
    m.mu = *real(0.0, 1.0);
    m.hn = *real(0.0, 1.0);
    m.hs = *real(0.0, 1.0);
    m.hr = paper_ratios ? m.hs : *real(0.0, 1.0);
    return m;
  });
}

inline rc::Gen<RotationConstraint> rotation_constraint() {
  return rc::gen::element(RotationConstraint::none, RotationConstraint::held_while_bonded,
                          RotationConstraint::held_until_first_break, RotationConstraint::bond_moment);
}
inline rc::Gen<RotationSlip> rotation_reading() {
  return rc::gen::element(RotationSlip::contact_point, RotationSlip::unbonded_only,
                          RotationSlip::relative_rotation);
}

// ---- one pair ------------------------------------------------------------------------------

// The inputs of pair_law() for one step: geometry at t - dt and t, rotation increments and
// the stored history (fs tangent to n(t - dt)), with the parameters.
struct PairCase {
  Material m;
  double dt;
  Vec3 d_prev, d, dphi_i, dphi_j;
  PairState state;
  double cohesion, fn_prev;
  Vec3 fs_prev;
};

inline void showValue(const PairCase& p, std::ostream& os) {
  os << "PairCase{r0=" << p.m.r0 << " kn=" << p.m.kn << " ks=" << p.m.ks << " kr=" << p.m.kr
     << " mu=" << p.m.mu << " hn=" << p.m.hn << " hs=" << p.m.hs << " hr=" << p.m.hr
     << " dt=" << p.dt << " d_prev=" << p.d_prev.transpose() << " d=" << p.d.transpose()
     << " dphi_i=" << p.dphi_i.transpose() << " dphi_j=" << p.dphi_j.transpose()
     << " state=" << static_cast<int>(p.state) << " c=" << p.cohesion << " fn_prev=" << p.fn_prev
     << " fs_prev=" << p.fs_prev.transpose() << "}";
}

// Distances within 3% of 2 r0 (so pairs both overlap and separate; one in five exactly 2 r0),
// one step's increments up to 1% of r0 in translation and 1e-2 rad in rotation, and a history
// valid for its state: a bond inside its Mohr-Coulomb envelope, a contact inside its cap.
inline rc::Gen<PairCase> pair_case(bool paper_ratios) {
  return rc::gen::exec([paper_ratios] {
    PairCase p;
    p.m = *material(paper_ratios);
    p.dt = *log_real(1e-5, 1e-3);
    const double r0 = p.m.r0;
    const bool exact = *rc::gen::weightedElement<int>({{1, 1}, {4, 0}});  // |d'| = 2 r0
    p.d_prev = *unit_vec() * (exact ? 2.0 * r0 : *real(1.97 * r0, 2.03 * r0));
    p.d = p.d_prev + *vec(0.01 * r0);
    p.dphi_i = *vec(1e-2);
    p.dphi_j = *vec(1e-2);
    p.state = *rc::gen::element(PairState::bonded, PairState::broken, PairState::contact);
    const Vec3 n_prev = p.d_prev.normalized();
    const Vec3 t = tangent_part(*unit_vec(), n_prev);
    const Vec3 dir = t.norm() > 1e-9 ? Vec3(t.normalized()) : Vec3(n_prev.unitOrthogonal());
    const double frac = *real(0.0, 0.999);
    if (p.state == PairState::bonded) {
      // a bond that survived the last step: |fs| < c + mu fn (eq. 12 not met)
      p.cohesion = *real(1.0, 2.0 * p.m.c);
      p.fn_prev = *real(-1.0, 2.0) * p.cohesion;
      if (p.cohesion + p.m.mu * p.fn_prev <= 0.0) p.fn_prev = -0.5 * p.cohesion / p.m.mu;
      p.fs_prev = frac * (p.cohesion + p.m.mu * p.fn_prev) * dir;
    } else {
      // a contact after the last step: fn from the overlap, |fs| <= mu fn, nothing if apart
      p.cohesion = 0.0;
      p.fn_prev = std::max(0.0, p.m.kn * (2.0 * r0 - p.d_prev.norm()));
      p.fs_prev = frac * p.m.mu * p.fn_prev * dir;
    }
    return p;
  });
}

// ---- small clusters ------------------------------------------------------------------------

// A small fcc block (from fcc_block) with every site moved by up to `jitter` r0, all touching
// pairs bonded (sorted, i < j), random cohesions, velocities and spins; no walls.
struct Cluster {
  CaseConfig cfg;
  std::vector<Vec3> positions, v, omega;
  std::vector<std::pair<int, int>> bonds;
  std::vector<double> cohesion;
};

inline void showValue(const Cluster& c, std::ostream& os) {
  os << "Cluster{grid=" << c.cfg.sample.grid[0] << "x" << c.cfg.sample.grid[1] << "x"
     << c.cfg.sample.grid[2] << " elements=" << c.positions.size() << " bonds=" << c.bonds.size()
     << " r0=" << c.cfg.material.r0 << " kn=" << c.cfg.material.kn << " ks=" << c.cfg.material.ks
     << " kr=" << c.cfg.material.kr << " c=" << c.cfg.material.c << " mu=" << c.cfg.material.mu
     << " hn=" << c.cfg.material.hn << " hs=" << c.cfg.material.hs << " hr=" << c.cfg.material.hr
     << " dt=" << c.cfg.loading.dt
     << " reading=" << to_string(c.cfg.model.rotation_slip) << "}";
}

struct ClusterSpec {
  double jitter = 0.01;     // site perturbation, fraction of r0
  double speed = 0.05;      // velocity components up to this, m/s
  double spin = 1.0;        // angular velocity components up to this, rad/s
  double weak = 1.0;        // cohesion range, see cluster()
  bool paper_ratios = true;
  bool random_reading = false;
  int sites_min = 2, sites_max = 4;  // fcc sites per axis
};

// Cohesions: with weak = 1 every bond has c in [c/2, c]; with weak < 1 in [0, weak c].
inline rc::Gen<Cluster> cluster(ClusterSpec spec) {
  return rc::gen::exec([spec] {
    Cluster k;
    k.cfg.material = *material(spec.paper_ratios);
    if (spec.random_reading) k.cfg.model.rotation_slip = *rotation_reading();
    const auto sites = rc::gen::inRange(spec.sites_min, spec.sites_max + 1);
    const int nx = *sites, ny = *sites, nz = *sites;
    k.cfg.sample.grid = {nx, ny, nz};
    const Material& m = k.cfg.material;
    const FccBlock block = fcc_block(k.cfg.sample.grid, m.r0);
    // a stable step: 0.1 to 0.5 of this block's bound, lagged dampers included (stability.hpp)
    k.cfg.loading.dt = *real(0.1, 0.5) * stability_bound(block.positions, block.bonds, m, k.cfg.walls, {}).dt;
    const Vec3 centre = std::accumulate(block.positions.begin(), block.positions.end(),
                                        Vec3(Vec3::Zero())) /
                        static_cast<double>(block.positions.size());
    for (const Vec3& p : block.positions)
      k.positions.push_back(p - centre + *vec(spec.jitter * m.r0));
    k.bonds = block.bonds;
    for (std::size_t b = 0; b < k.bonds.size(); ++b)
      k.cohesion.push_back(spec.weak >= 1.0 ? *real(0.5 * m.c, m.c) : *real(0.0, spec.weak * m.c));
    for (std::size_t e = 0; e < k.positions.size(); ++e) {
      k.v.push_back(*vec(spec.speed));
      k.omega.push_back(*vec(spec.spin));
    }
    return k;
  });
}

// The simulation of a cluster, moving: u(t - dt) = u - dt v, phi(t - dt) = -dt omega.
inline Simulation start(const Cluster& k) {
  Simulation s = make_simulation(k.cfg, k.positions, k.bonds, k.cohesion, false);
  const double dt = k.cfg.loading.dt;
  for (std::size_t e = 0; e < k.positions.size(); ++e) {
    s.el.v[e] = k.v[e];
    s.el.omega[e] = k.omega[e];
    s.el.u_prev[e] = s.el.u[e] - dt * k.v[e];
    s.el.phi_prev[e] = s.el.phi[e] - dt * k.omega[e];
  }
  return s;
}

// ---- case files ----------------------------------------------------------------------------

// A plain file name, as case names must be: 1 to 64 of letters, digits, '.', '_', '+', '-',
// not starting with '.' or '-'.
inline rc::Gen<std::string> case_name() {
  const std::string first = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_+";
  const std::string rest = first + ".-";
  return rc::gen::exec([first, rest] {
    std::string n(1, first[*rc::gen::inRange<std::size_t>(0, first.size())]);
    const int more = *rc::gen::inRange(0, 64);
    for (int k = 0; k < more; ++k) n += rest[*rc::gen::inRange<std::size_t>(0, rest.size())];
    return n;
  });
}

inline void showValue(const CaseConfig& c, std::ostream& os) { os << "\n" << case_to_toml(c); }

// Any config that validation_errors() accepts; grids kept small (run-able when needed).
inline rc::Gen<CaseConfig> valid_case() {
  return rc::gen::exec([] {
    CaseConfig c;
    c.name = *case_name();
    c.sample.grid = {*rc::gen::inRange(1, 6), *rc::gen::inRange(1, 6), *rc::gen::inRange(2, 9)};
    c.sample.weak_fraction = *real(0.0, 1.0);
    c.sample.weak_seed = static_cast<std::uint64_t>(*rc::gen::inRange<long>(0, 1L << 62));
    c.material = *material(*rc::gen::arbitrary<bool>());
    c.walls.mu = *real(0.0, 2.0);
    c.walls.stiffness_factor = *log_real(0.1, 10.0);
    c.loading.strain_rate = *log_real(1e-4, 10.0);
    c.loading.dt = *log_real(1e-6, 1e-3);
    // at least one and at most ~1e6 steps, below the 0.5 limit
    const double steps = *log_real(1.0, 1e6);
    c.loading.final_strain = std::min(0.49, std::max(steps, 1.0) * c.loading.strain_rate * c.loading.dt);
    if (c.total_steps() < 1) c.loading.final_strain = 0.49;
    c.model.rotation_slip = *rotation_reading();
    c.model.rotation_constraint = *rotation_constraint();
    c.model.strain_definition = *rc::gen::element(StrainDefinition::wall_gap, StrainDefinition::end_layers);
    c.model.stress_area = *rc::gen::element(StressArea::envelope, StressArea::centres);
    c.output.sample_every = *rc::gen::inRange(1, 1000001);
    const int nsnap = *rc::gen::inRange(0, 5);
    for (int k = 0; k < nsnap; ++k) c.output.snapshot_strains.push_back(*real(0.0, c.loading.final_strain));
    const int nbroken = *rc::gen::inRange(0, 4);
    for (int k = 0; k < nbroken; ++k) c.output.snapshot_broken.push_back(*real(1e-4, 1.0));
    c.output.checkpoint_every = *rc::gen::inRange(1L, 100000000L);
    return c;
  });
}

}  // namespace rockdem::prop
