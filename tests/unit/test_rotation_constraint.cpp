// The held-rotation rule (rotation_constraint.hpp) and how the step loop applies it: the
// paper's "Provided that elements are connected to each other, no rotation occurs" and
// "After breaking connections, the elements are allowed to rotate freely".
#include <catch2/catch.hpp>

#include "rockdem/laws/rotation_constraint.hpp"
#include "rockdem/model/simulation.hpp"

using namespace rockdem;

TEST_CASE("which elements are held, by reading", "[rotation]") {
  using C = RotationConstraint;
  // (intact, broken) bonds of an element: never bonded, all intact, some broken, all broken
  CHECK(!rotation_held(C::none, 0, 0));
  CHECK(!rotation_held(C::none, 12, 0));
  CHECK(!rotation_held(C::held_while_bonded, 0, 0));
  CHECK(rotation_held(C::held_while_bonded, 12, 0));
  CHECK(rotation_held(C::held_while_bonded, 1, 11));
  CHECK(!rotation_held(C::held_while_bonded, 0, 12));
  CHECK(!rotation_held(C::held_until_first_break, 0, 0));
  CHECK(rotation_held(C::held_until_first_break, 12, 0));
  CHECK(!rotation_held(C::held_until_first_break, 11, 1));
  CHECK(!rotation_held(C::held_until_first_break, 0, 12));
}

namespace {
// A bonded pair along x pulled apart by opposite velocities along x, each element spinning
// about y from t - dt/2; cohesion c such that the bond fails in tension within a few steps.
Simulation pulled_pair(RotationConstraint c) {
  CaseConfig cfg;
  cfg.material.hn = cfg.material.hs = cfg.material.hr = 0.0;
  cfg.loading.dt = 1e-5;
  cfg.model.rotation_constraint = c;
  const double r0 = cfg.material.r0;
  Simulation s = make_simulation(cfg, {Vec3::Zero(), Vec3(2 * r0, 0, 0)}, {{0, 1}}, {10.0}, false);
  const double dt = cfg.loading.dt, v = 1.0;  // opening 2 v dt = 2e-5 m per step: kn 2e-5 = 20 N
  for (int e = 0; e < 2; ++e) {
    s.el.v[e] = Vec3(e ? v : -v, 0, 0);
    s.el.u_prev[e] = s.el.u[e] - dt * s.el.v[e];
    s.el.omega[e] = Vec3(0, 3.0, 0);  // phi(t - dt) = phi(t): no slip before the first step
  }
  return s;
}
}  // namespace

TEST_CASE("a held element keeps its rotation until its bond breaks, then turns freely", "[rotation]") {
  // tension failure at fn <= -c / mu = -16.7 N: the bond stretches by 2e-5 m per step, i.e.
  // -20 N at the first step (eq. 12 with the trial force): it breaks at step 1
  for (const auto c : {RotationConstraint::held_while_bonded, RotationConstraint::held_until_first_break}) {
    Simulation s = pulled_pair(c);
    CHECK(s.rotation_held[0]);
    CHECK(s.rotation_held[1]);
    advance(s);
    REQUIRE(s.breaks.size() == 1);
    // broken in this step: the elements are released in the same step and turn under their
    // own (zero) moment: omega stays 3 rad/s, phi = omega dt
    CHECK(s.bonds_intact_of[0] == 0);
    CHECK(s.bonds_broken_of[1] == 1);
    CHECK(!s.rotation_held[0]);
    CHECK(s.el.omega[1].y() == 3.0);
    CHECK(s.el.phi[1].y() == 3.0 * s.cfg.loading.dt);
  }
  // a bond that does not break: held, so omega is zeroed and phi stays 0 exactly
  Simulation s = pulled_pair(RotationConstraint::held_while_bonded);
  s.pairs.cohesion[0] = 1e12;
  for (int n = 0; n < 10; ++n) advance(s);
  CHECK(s.el.phi[0] == Vec3::Zero());
  CHECK(s.el.omega[1] == Vec3::Zero());
  // unconstrained, the same spin turns the elements
  Simulation f = pulled_pair(RotationConstraint::none);
  f.pairs.cohesion[0] = 1e12;
  for (int n = 0; n < 10; ++n) advance(f);
  CHECK(f.el.phi[0].norm() > 0.0);
}
