// Properties of the step loop over small random clusters.
// Clusters are fcc blocks of 2..4 sites per axis, jittered, all touching pairs bonded, moving
// with random velocities and spins, no walls (generators.hpp). A failure prints the shrunk
// Cluster; RC_PARAMS="seed=..." reproduces it.
#include <rapidcheck/catch.h>

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

#include "generators.hpp"
#include "rockdem/laws/pair_law.hpp"
#include "rockdem/laws/rotation_constraint.hpp"

using namespace rockdem;
using namespace rockdem::prop;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

Vec3 momentum(const Simulation& s) {
  Vec3 p = Vec3::Zero();
  for (std::size_t e = 0; e < s.el.size(); ++e) p += s.cfg.material.m0 * s.el.v[e];
  return p;
}

// Orbital plus spin angular momentum about the origin, I0 = 2/5 m0 r0^2. With the leapfrog
// state (u at t, v at t - dt/2) L = sum m0 u x v + I0 omega changes over a step by exactly
// dt * sum (u(t) x F + M) in exact arithmetic (u(t + dt) - u(t) is parallel to v(t + dt/2)).
Vec3 angular_momentum(const Simulation& s) {
  const Material& m = s.cfg.material;
  Vec3 l = Vec3::Zero();
  for (std::size_t e = 0; e < s.el.size(); ++e)
    l += m.m0 * s.el.u[e].cross(s.el.v[e]) + m.I0() * s.el.omega[e];
  return l;
}

double angular_scale(const Simulation& s) {
  const Material& m = s.cfg.material;
  double l = 0.0;
  for (std::size_t e = 0; e < s.el.size(); ++e)
    l += m.m0 * s.el.u[e].norm() * s.el.v[e].norm() + m.I0() * s.el.omega[e].norm();
  return l;
}

// Largest force of any pair this step, N (for round-off scales).
double max_pair_force(const Simulation& s) {
  double f = 0.0;
  for (std::size_t p = 0; p < s.pairs.size(); ++p)
    f = std::max({f, s.pairs.force[p].f_on_i.norm(), std::abs(s.pairs.fn[p]), s.pairs.fs[p].norm()});
  return f;
}

}  // namespace

// 1 (in the loop). Action and reaction through the gather: for a two-element system the
// force on j is exactly minus the force on i, the moments are the same vector, and both are
// what pair_law gives for that geometry (exact: the gather adds the same numbers).
TEST_CASE("the step loop applies equal and opposite forces and equal moments") {
  rc::prop("two elements", [] {
    const PairCase p = *pair_case(false);
    CaseConfig cfg;
    cfg.material = p.m;
    cfg.loading.dt = p.dt;
    cfg.model.rotation_slip = *rotation_reading();
    const Vec3 c = *vec(1.0);
    const bool bond = p.state != PairState::contact;
    Simulation s = make_simulation(cfg, {c, c + p.d}, bond ? std::vector<std::pair<int, int>>{{0, 1}}
                                                           : std::vector<std::pair<int, int>>{},
                                   {p.cohesion}, false);
    RC_ASSERT(s.pairs.size() == 1u);  // the contact search finds an unbonded pair this close
    s.el.u_prev[1] = c + p.d_prev;
    s.el.phi_prev[0] = -p.dphi_i;
    s.el.phi_prev[1] = -p.dphi_j;
    s.pairs.state[0] = p.state;
    s.pairs.fn[0] = p.fn_prev;
    s.pairs.fs[0] = p.fs_prev;
    const Vec3 d = s.el.u[1] - s.el.u[0], d_prev = s.el.u_prev[1] - s.el.u_prev[0];
    const PairStep r =
        pair_law(d, d_prev, {s.el.phi[0] - s.el.phi_prev[0], s.el.phi[1] - s.el.phi_prev[1]},
                 {p.state, p.cohesion, p.fn_prev, p.fs_prev}, cfg.material, cfg.model.rotation_slip,
                 cfg.loading.dt);
    advance(s);
    RC_ASSERT(s.el.force[0] == -s.el.force[1]);
    RC_ASSERT(s.el.moment[0] == s.el.moment[1]);
    RC_ASSERT(s.el.force[0] == r.f_on_i);
    RC_ASSERT(s.el.moment[0] == r.moment);
  });
}

// 1 (every pair, over steps). The step loop gives every pair exactly what pair_law gives for
// d = u_j - u_i and d' = u_prev_j - u_prev_i, also when the state is edited between steps
// (advance() keeps each pair's d for the next step's d', and must notice that u_prev moved).
TEST_CASE("every pair gets pair_law's forces from u and u_prev, also after u_prev is edited") {
  rc::prop("random cluster, edits between steps", [] {
    ClusterSpec spec;
    spec.speed = 0.02;
    spec.random_reading = true;
    spec.sites_min = 4;  // 32 or more elements and 108 or more bonds: many chunks of lanes,
    spec.sites_max = 5;  // whatever the SIMD width, and a last chunk that may be short
    const Cluster k = *cluster(spec);
    Simulation s = start(k);
    const CaseConfig& cfg = s.cfg;
    long edits = 0;
    for (int step = 0; step < 12; ++step) {
      if (step > 0 && *rc::gen::arbitrary<bool>()) {  // move some u_prev by up to 1e-3 r0
        const int e = *rc::gen::inRange<int>(0, static_cast<int>(s.el.size()));
        s.el.u_prev[e] += *vec(1e-3 * cfg.material.r0);
        ++edits;
      }
      const Pairs before = s.pairs;
      const long searches = s.schedule.searches;
      std::vector<PairStep> want;
      for (std::size_t p = 0; p < before.size(); ++p) {
        const int i = before.i[p], j = before.j[p];
        want.push_back(pair_law(s.el.u[j] - s.el.u[i], s.el.u_prev[j] - s.el.u_prev[i], {s.el.phi[i] - s.el.phi_prev[i], s.el.phi[j] - s.el.phi_prev[j]}, {before.state[p], before.cohesion[p], before.fn[p], before.fs[p]}, cfg.material, cfg.model.rotation_slip, cfg.loading.dt));
      }
      advance(s);
      RC_PRE(s.schedule.searches == searches);  // the pair list is the one the forces were computed for
      for (std::size_t p = 0; p < before.size(); ++p) {  // exact: the same law, the same numbers
        RC_ASSERT(s.pairs.force[p].f_on_i == want[p].f_on_i);
        RC_ASSERT(s.pairs.force[p].m_on_ij == want[p].moment);
        RC_ASSERT(s.pairs.fn[p] == want[p].fn);
        RC_ASSERT(s.pairs.fs[p] == want[p].fs);
      }
    }
    RC_CLASSIFY(edits > 0, "u_prev edited");
  });
}

// 1 (idle pairs). The step loop leaves out the unbonded pairs apart by more than 2 r0 + skin at
// a contact search (Simulation::eval_pair): their law gives zero until the next search. A
// cluster of weak bonds blown apart, stepped once so and once with every pair evaluated
// (eval_pair set to the whole list before each step), must give the same positions,
// velocities, forces, moments, pair states and histories, bit for bit (exact: the pairs left
// out add +0, and a sum that starts at +0 is never -0). Only the viscous ledger may differ in
// its last bits (its terms are summed in slot order).
TEST_CASE("leaving out the idle pairs changes no force, position or pair state") {
  rc::prop("cluster blown apart", [] {
    ClusterSpec spec;
    spec.weak = 0.01;  // every bond breaks within a few steps
    spec.random_reading = true;
    spec.sites_min = 3;
    const Cluster k = *cluster(spec);
    Simulation a = start(k);
    // radial velocities (neighbours 2 r0 apart separate by r0 in 40 steps) and random ones as
    // large (some pairs close again, across the skin, between searches)
    const double dt = k.cfg.loading.dt, rate = 1.0 / (80.0 * dt);
    for (std::size_t e = 0; e < a.el.size(); ++e) {
      a.el.v[e] = rate * a.el.u[e] + *vec(2.0 * rate * k.cfg.material.r0);  // centred on 0
      a.el.u_prev[e] = a.el.u[e] - dt * a.el.v[e];
    }
    Simulation b = a;
    std::size_t most_idle = 0;
    for (int step = 0; step < 60; ++step) {
      b.schedule.eval_pair.resize(b.pairs.size());
      std::iota(b.schedule.eval_pair.begin(), b.schedule.eval_pair.end(), 0);
      rebuild_pair_lists(b);
      most_idle = std::max(most_idle, a.pairs.size() - a.schedule.eval_pair.size());
      advance(a);
      advance(b);
      RC_ASSERT(a.pairs.size() == b.pairs.size());
      RC_ASSERT(a.el.u == b.el.u);
      RC_ASSERT(a.el.v == b.el.v);
      RC_ASSERT(a.el.omega == b.el.omega);
      RC_ASSERT(a.el.force == b.el.force);
      RC_ASSERT(a.el.moment == b.el.moment);
      RC_ASSERT(a.pairs.state == b.pairs.state);
      RC_ASSERT(a.pairs.fn == b.pairs.fn);
      RC_ASSERT(a.pairs.fs == b.pairs.fs);
    }
    RC_ASSERT(most_idle > 0);  // the comparison covered pairs left out
    RC_TAG(most_idle * 2 > a.pairs.size() ? "most pairs idle" : "some pairs idle");
  });
}

// Momentum of an isolated cluster, 20 steps, every reading for linear momentum:
//   linear: |P(t + dt) - P(t)| <= 64 eps (sum m0 |v| + dt * 2 sum_pairs |f|)  (the pair forces
//   cancel exactly in exact arithmetic; only the summation order of the gather rounds);
//   angular (contact_point reading only; the other two leave eq. 19's moment unopposed by
//   any slip and do not conserve it): each pair adds the torque (2 r0 - |d|) n x f_t (eq. 19's
//   arm is r0, the centres are |d|/2 from the contact), so
//     L(t + dt) - L(t) = dt sum_pairs (2 r0 - |d|) n x f_t        to round-off, and
//     |L(t + dt) - L(t)| <= dt sum_pairs | |d| - 2 r0 | |f_t|    (O(overlap / r0) of the torques).
TEST_CASE("an isolated cluster keeps its linear momentum and its angular momentum to the r0 lever arm") {
  rc::prop("random cluster", [] {
    ClusterSpec spec;
    spec.speed = 0.02;
    spec.spin = 0.5;
    spec.paper_ratios = *rc::gen::arbitrary<bool>();
    spec.random_reading = true;
    const Cluster k = *cluster(spec);
    Simulation s = start(k);
    const Material& m = k.cfg.material;
    const double dt = k.cfg.loading.dt;
    const bool angular = k.cfg.model.rotation_slip == RotationSlip::contact_point;
    for (int step = 0; step < 20; ++step) {
      const Vec3 p0 = momentum(s), l0 = angular_momentum(s);
      const Array<Vec3> u = s.el.u;
      advance(s);
      RC_ASSERT(s.schedule.searches == 1);  // slow enough that no new pair appears: f_on_i is complete
      double gross = 0.0, speeds = 0.0;
      for (std::size_t e = 0; e < s.el.size(); ++e) speeds += m.m0 * s.el.v[e].norm();
      for (std::size_t q = 0; q < s.pairs.size(); ++q) gross += 2.0 * s.pairs.force[q].f_on_i.norm();
      RC_ASSERT((momentum(s) - p0).norm() <= 64.0 * eps * (speeds + dt * gross));
      if (!angular) continue;
      Vec3 torque = Vec3::Zero();
      double bound = 0.0, arm_scale = 0.0;
      for (std::size_t q = 0; q < s.pairs.size(); ++q) {
        const Vec3 d = u[s.pairs.j[q]] - u[s.pairs.i[q]];
        const Vec3 n = d.normalized();
        const Vec3 f = s.pairs.force[q].f_on_i;
        const Vec3 ft = f - f.dot(n) * n;
        torque += (2.0 * m.r0 - d.norm()) * n.cross(ft);
        bound += std::abs(d.norm() - 2.0 * m.r0) * ft.norm();
        arm_scale += (u[s.pairs.i[q]].norm() + u[s.pairs.j[q]].norm() + 2.0 * m.r0) * f.norm();
      }
      const Vec3 dl = angular_momentum(s) - l0;
      const double tol = 64.0 * eps * (angular_scale(s) + dt * arm_scale);
      RC_ASSERT((dl - dt * torque).norm() <= tol);
      RC_ASSERT(dl.norm() <= dt * bound + tol);
    }
  });
}

// 2 (exact case). An unperturbed fcc cluster has every bond at |d| = 2 r0 (to round-off of the
// sites), so in its first step the lever-arm torque vanishes and L is conserved to round-off.
TEST_CASE("angular momentum is conserved to round-off where every pair has |d| = 2 r0") {
  rc::prop("unperturbed cluster", [] {
    ClusterSpec spec;
    spec.jitter = 0.0;
    spec.speed = 0.5;
    spec.spin = 20.0;
    const Cluster k = *cluster(spec);
    Simulation s = start(k);
    const Vec3 l0 = angular_momentum(s);
    const double scale0 = angular_scale(s);
    advance(s);
    double arm_scale = 0.0;
    for (std::size_t q = 0; q < s.pairs.size(); ++q)
      arm_scale += (s.el.u_prev[s.pairs.i[q]].norm() + s.el.u_prev[s.pairs.j[q]].norm() +
                    2.0 * k.cfg.material.r0) * s.pairs.force[q].f_on_i.norm();
    const double tol = 64.0 * eps * (scale0 + angular_scale(s) + k.cfg.loading.dt * arm_scale);
    RC_ASSERT((angular_momentum(s) - l0).norm() <= tol);
  });
}

// 3a (in the loop). A rigid translation T and rotation Q of the whole state (positions at t and
// t - dt, velocities, rotation vectors and spins as axial vectors, shear histories) changes no
// force magnitude over 10 steps, every reading. Tolerance 1e-9 of the largest pair force:
// round-off of the transformed inputs (|d| differs in the last bits) carried through 10 steps.
TEST_CASE("a rigidly moved and turned cluster feels forces of the same magnitude") {
  rc::prop("random cluster", [] {
    ClusterSpec spec;
    spec.speed = 0.2;
    spec.spin = 5.0;
    spec.random_reading = true;
    const Cluster k = *cluster(spec);
    const Eigen::Matrix3d Q = *rotation();
    const Vec3 T = *vec(10.0 * k.cfg.material.r0);
    Simulation a = start(k);
    for (int step = 0; step < 3; ++step) advance(a);  // build some history first
    Simulation b = a;
    for (std::size_t e = 0; e < b.el.size(); ++e) {
      b.el.u[e] = Q * a.el.u[e] + T;
      b.el.u_prev[e] = Q * a.el.u_prev[e] + T;
      b.el.v[e] = Q * a.el.v[e];
      b.el.phi[e] = Q * a.el.phi[e];
      b.el.phi_prev[e] = Q * a.el.phi_prev[e];
      b.el.omega[e] = Q * a.el.omega[e];
      b.schedule.u_at_search[e] = Q * a.schedule.u_at_search[e] + T;
    }
    for (std::size_t p = 0; p < b.pairs.size(); ++p) b.pairs.fs[p] = Q * a.pairs.fs[p];
    for (int step = 0; step < 10; ++step) {
      advance(a);
      advance(b);
      const double tol = 1e-9 * (max_pair_force(a) + k.cfg.material.c);
      RC_ASSERT(a.pairs.size() == b.pairs.size());
      for (std::size_t e = 0; e < a.el.size(); ++e) {
        RC_ASSERT(std::abs(a.el.force[e].norm() - b.el.force[e].norm()) <= tol);
        RC_ASSERT((Q * a.el.force[e] - b.el.force[e]).norm() <= tol);
        RC_ASSERT((Q * a.el.moment[e] - b.el.moment[e]).norm() <= tol * k.cfg.material.r0);
      }
      for (std::size_t p = 0; p < a.pairs.size(); ++p) {
        RC_ASSERT(a.pairs.state[p] == b.pairs.state[p]);
        RC_ASSERT(std::abs(a.pairs.fn[p] - b.pairs.fn[p]) <= tol);
        RC_ASSERT(std::abs(a.pairs.fs[p].norm() - b.pairs.fs[p].norm()) <= tol);
      }
    }
  });
}

// 3b (in the loop). A bonded cluster at rest without history, given a rigid increment over one
// step (translation dt V, rotation theta = dt W about its centre, every element spun by theta),
// gets from each pair no more than the lever-arm bound of the pair law's lever-arm property
// (test_pair_properties.cpp): |fn| <= kn |d| th^2/2, |fs| <= ks (| |d| - 2 r0 | th + |d| th^2),
// viscous force the same increments over dt. Contact-point reading, kr = 2 r0 ks, hr = hs.
TEST_CASE("a rigid motion increment of a bonded cluster produces no force beyond the r0 lever arm") {
  rc::prop("random cluster", [] {
    ClusterSpec spec;
    spec.speed = 0.0;
    spec.spin = 0.0;
    Cluster k = *cluster(spec);
    // bonds strong enough that the O(th^2) forces below break none (a broken bond would act
    // as a contact, whose force comes from the jitter overlap, not from the motion)
    for (double& c : k.cohesion) c = 1e6 * k.cfg.material.c;
    const Vec3 theta = *vec(1e-2), V = *vec(0.1);
    const double th = theta.norm();
    const Eigen::Matrix3d R = th > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(th, theta / th))
                                     : Eigen::Matrix3d::Identity();
    Simulation s = start(k);
    const Material& m = k.cfg.material;
    const double dt = k.cfg.loading.dt;
    for (std::size_t e = 0; e < s.el.size(); ++e) {  // u(t) = R u(t - dt) + dt V, centre at 0
      s.el.u_prev[e] = R.transpose() * (s.el.u[e] - dt * V);
      s.el.phi_prev[e] = -theta;
    }
    advance(s);
    RC_ASSERT(s.breaks.empty());
    for (std::size_t p = 0; p < s.pairs.size(); ++p) {
      const double dist = (s.el.u_prev[s.pairs.j[p]] - s.el.u_prev[s.pairs.i[p]]).norm();
      const double dn_bound = 0.5 * dist * th * th;
      const double slip_bound = std::abs(dist - 2.0 * m.r0) * th + dist * th * th;
      const double tol = 1e3 * eps * (m.kn + m.ks + (m.an() + m.as()) / dt) * dist;
      RC_ASSERT(std::abs(s.pairs.fn[p]) <= m.kn * dn_bound + tol);
      RC_ASSERT(s.pairs.fs[p].norm() <= m.ks * slip_bound + tol);
      RC_ASSERT(s.pairs.force[p].f_on_i.norm() <= m.kn * dn_bound + m.ks * slip_bound +
                                               (m.an() * dn_bound + m.as() * slip_bound) / dt + tol);
    }
  });
}

// Relabelling: elements numbered by a random permutation pi (bonds mapped in their given
// order, so the pair list is in a different order and some pairs have i and j exchanged) give
// the same trajectory, mapped, over 40 eventful steps (bonds break, contacts form), for the
// readings contact_point and unbonded_only (relative_rotation is not exchange-symmetric, so its
// contacts depend on which element has the lower index: test_pair_properties.cpp). Not bit for
// bit: each element sums its pairs in a different order. Tolerance 1e-10 r0 on positions and
// 1e-10 rad on rotations: summation round-off (~eps of the forces) carried through 40 steps
// is many orders of magnitude smaller; any wrong pair or sign is of order the displacement.
TEST_CASE("relabelling the elements gives the mapped trajectory") {
  rc::prop("random cluster", [] {
    ClusterSpec spec;
    spec.speed = 0.5;
    spec.spin = 10.0;
    spec.weak = 1.0 / 3.0;
    Cluster k = *cluster(spec);
    k.cfg.model.rotation_slip = *rc::gen::element(RotationSlip::contact_point, RotationSlip::unbonded_only);
    const std::size_t n = k.positions.size();
    std::vector<int> pi(n);  // a random permutation (Fisher-Yates from generated indices)
    std::iota(pi.begin(), pi.end(), 0);
    for (std::size_t e = n - 1; e > 0; --e) std::swap(pi[e], pi[*rc::gen::inRange<std::size_t>(0, e + 1)]);
    Cluster q = k;
    for (std::size_t e = 0; e < n; ++e) {
      q.positions[pi[e]] = k.positions[e];
      q.v[pi[e]] = k.v[e];
      q.omega[pi[e]] = k.omega[e];
    }
    for (auto& b : q.bonds) b = {pi[b.first], pi[b.second]};
    Simulation a = start(k), b = start(q);
    long broken = 0;
    for (int step = 0; step < 40; ++step) {
      advance(a);
      advance(b);
      for (std::size_t e = 0; e < n; ++e) {
        RC_ASSERT((a.el.u[e] - b.el.u[pi[e]]).norm() <= 1e-10 * k.cfg.material.r0);
        RC_ASSERT((a.el.phi[e] - b.el.phi[pi[e]]).norm() <= 1e-10);
      }
      RC_ASSERT(observe(a).intact_bonds == observe(b).intact_bonds);
      RC_ASSERT(observe(a).contacts == observe(b).contacts);
    }
    broken = static_cast<long>(a.pairs.bonds_initial) - observe(a).intact_bonds;
    RC_CLASSIFY(broken > 0, "some bonds broke");
  });
}

// 6, 7, 9 share one eventful run: a cluster with weak bonds (c in [0, c/3]) and fast random
// motion, 60 steps, every reading, checked after every step.
namespace {
rc::Gen<Cluster> eventful() {
  ClusterSpec spec;
  spec.speed = 1.0;
  spec.spin = 20.0;
  spec.weak = 1.0 / 3.0;
  spec.random_reading = true;
  spec.paper_ratios = false;
  return cluster(spec);
}
}  // namespace

// Friction cap: after every step every unbonded pair (broken bond or contact) has fn >= 0
// (a contact never pulls) and |fs| <= mu fn (eq. 14 scales to exactly mu fn; tolerance 4 eps
// relative for that scaling).
TEST_CASE("every unbonded contact obeys |fs| <= mu fn and fn >= 0 after every step") {
  rc::prop("eventful cluster", [] {
    const Cluster k = *eventful();
    Simulation s = start(k);
    const double mu = k.cfg.material.mu;
    long contacts = 0;
    for (int step = 0; step < 60; ++step) {
      advance(s);
      for (std::size_t p = 0; p < s.pairs.size(); ++p) {
        if (s.pairs.state[p] == PairState::bonded) continue;
        RC_ASSERT(s.pairs.fn[p] >= 0.0);
        RC_ASSERT(s.pairs.fs[p].norm() <= mu * s.pairs.fn[p] * (1.0 + 4.0 * eps));
        contacts += s.pairs.fn[p] > 0.0;
      }
    }
    RC_CLASSIFY(contacts > 0, "contacts carried force");
  });
}

// Irreversibility: a pair that is not bonded after a step is never bonded again; the intact
// count never grows and falls by exactly the number of break events of the step, each of which
// names a pair that was bonded before the step and is broken after it.
TEST_CASE("a broken bond never returns and the intact count never grows") {
  rc::prop("eventful cluster", [] {
    const Cluster k = *eventful();
    Simulation s = start(k);
    const std::size_t nb = s.pairs.bonds_initial;
    std::vector<bool> lost(nb, false);
    long intact = observe(s).intact_bonds;
    RC_ASSERT(intact == static_cast<long>(nb));
    for (int step = 0; step < 60; ++step) {
      const std::vector<PairState> before(s.pairs.state.begin(), s.pairs.state.begin() + nb);
      advance(s);
      for (const BreakEvent& b : s.breaks) {
        RC_ASSERT(before[b.pair] == PairState::bonded);
        RC_ASSERT(s.pairs.state[b.pair] == PairState::broken);
      }
      for (std::size_t p = 0; p < nb; ++p) {
        if (lost[p]) RC_ASSERT(s.pairs.state[p] != PairState::bonded);
        if (s.pairs.state[p] != PairState::bonded) lost[p] = true;
      }
      for (std::size_t p = nb; p < s.pairs.size(); ++p) RC_ASSERT(s.pairs.state[p] == PairState::contact);
      const long now = observe(s).intact_bonds;
      RC_ASSERT(now <= intact);
      RC_ASSERT(intact - now == static_cast<long>(s.breaks.size()));
      intact = now;
    }
    RC_CLASSIFY(intact < static_cast<long>(nb), "some bonds broke");
  });
}

// 9 (in the loop). Mohr-Coulomb in the step loop: after every step each intact bond's stored
// forces satisfy |fs| < c + mu fn, and each break event's trial forces satisfy
// |fs| >= c + mu fn, with the bond's own cohesion (the break tests the forces of this step).
TEST_CASE("in the step loop a bond survives exactly when its forces are inside the envelope") {
  rc::prop("eventful cluster", [] {
    const Cluster k = *eventful();
    Simulation s = start(k);
    const double mu = k.cfg.material.mu;
    long breaks = 0;
    for (int step = 0; step < 60; ++step) {
      advance(s);
      for (std::size_t p = 0; p < s.pairs.bonds_initial; ++p)
        if (s.pairs.state[p] == PairState::bonded)
          RC_ASSERT(s.pairs.fs[p].norm() < s.pairs.cohesion[p] + mu * s.pairs.fn[p]);
      for (const BreakEvent& b : s.breaks) {
        RC_ASSERT(b.cohesion == s.pairs.cohesion[b.pair]);
        RC_ASSERT(b.fs >= b.cohesion + mu * b.fn);
        ++breaks;
      }
    }
    RC_CLASSIFY(breaks > 0, "some bonds broke");
  });
}

// Held rotation (model.rotation_constraint, rotation_constraint.hpp) in the step loop, on
// the eventful cluster: after every step each element's counts of intact and broken bonds are
// those of the pair states (so a restore, which counts them from the states, continues with the
// same ones); an element held by its counts has omega = 0 and phi(t + dt) = phi(t) exactly; one
// that is not got the unconstrained update omega + (dt / I0) M from the omega it had (zero
// where it was held); and no element is held again once released (bonds never heal).
TEST_CASE("held elements do not turn, released ones follow eq. (1), as the bond states say") {
  rc::prop("eventful cluster", [] {
    Cluster k = *eventful();
    const RotationConstraint c = *rc::gen::element(RotationConstraint::held_while_bonded,
                                                   RotationConstraint::held_until_first_break);
    k.cfg.model.rotation_constraint = c;
    Simulation s = start(k);
    const std::size_t n = s.el.size(), nb = s.pairs.bonds_initial;
    const double dt_over_I0 = k.cfg.loading.dt / k.cfg.material.I0();
    std::vector<char> released(n, 0);
    long free_turns = 0;
    for (int step = 0; step < 60; ++step) {
      const Array<Vec3> omega = s.el.omega;
      advance(s);
      std::vector<int> intact(n, 0), broken(n, 0);
      for (std::size_t p = 0; p < nb; ++p)
        for (int e : {s.pairs.i[p], s.pairs.j[p]})
          ++(s.pairs.state[p] == PairState::bonded ? intact : broken)[e];
      for (std::size_t e = 0; e < n; ++e) {
        RC_ASSERT(s.bonds_intact_of[e] == intact[e]);
        RC_ASSERT(s.bonds_broken_of[e] == broken[e]);
        const bool held = rotation_held(c, intact[e], broken[e]);
        RC_ASSERT(static_cast<bool>(s.rotation_held[e]) == held);
        if (held) {
          RC_ASSERT(!released[e]);
          RC_ASSERT(s.el.omega[e] == Vec3::Zero());
          RC_ASSERT(s.el.phi[e] == s.el.phi_prev[e]);
        } else {
          released[e] = 1;
          RC_ASSERT(s.el.omega[e] == Vec3(omega[e] + dt_over_I0 * s.el.moment[e]));
          free_turns += s.el.omega[e] != Vec3::Zero();
        }
      }
    }
    RC_CLASSIFY(free_turns > 0, "released elements turned");
  });
}
