// Eqs. (2)-(6): increments of hand-built pair motions against their closed forms.
#include <catch2/catch.hpp>

#include "rockdem/laws/pair_kinematics.hpp"

using namespace rockdem;
using Catch::Matchers::WithinAbs;

TEST_CASE("pure stretch gives a normal increment and no shear", "[kinematics]") {
  const double r0 = 0.05, delta = 1e-4;
  const auto k = pair_kinematics(Vec3(2 * r0 + delta, 0, 0), Vec3(2 * r0, 0, 0));
  CHECK_THAT(k.dn, WithinAbs(delta, 1e-16));  // a few ulps of the 0.1 m distances
  CHECK(k.ds.norm() < 1e-16);
  CHECK_THAT(k.dist, WithinAbs(2 * r0 + delta, 1e-17));
}

TEST_CASE("tangential motion: dn = eps^2/|d| and ds = -(d' tangential to n)", "[kinematics]") {
  // d' = (a, 0, 0), d = (a, eps, 0): dn = (|d|^2 - d'.d)/|d| = eps^2/|d| (eq. 2);
  // ds = d - d' - dn n (eq. 3) = -(d' - (d'.n) n).
  const double a = 0.1, eps = 1e-3;
  const Vec3 dp(a, 0, 0), d(a, eps, 0);
  const auto k = pair_kinematics(d, dp);
  const double len = std::sqrt(a * a + eps * eps);
  CHECK_THAT(k.dn, WithinAbs(eps * eps / len, 1e-15));
  const Vec3 n = d / len, expect = -(dp - dp.dot(n) * n);
  CHECK((k.ds - expect).norm() < 1e-15);
  CHECK(std::abs(k.ds.dot(n)) < 1e-15);  // shear increment lies in the new tangent plane
}

TEST_CASE("contact-point slip cancels the translation of a rigid spin", "[kinematics]") {
  // A pair at |d| = 2 r0 turning rigidly by a small w about z: u_j - u_i changes by
  // w x d, and the contact-point reading must cancel it to first order in w.
  const double r0 = 0.05, w = 1e-6;
  const Vec3 n(1, 0, 0), dphi(0, 0, w);
  const Vec3 translation = dphi.cross(2 * r0 * n);
  const Vec3 rot = rotational_slip(RotationSlip::contact_point, true, dphi, dphi, n, r0);
  CHECK((translation + rot).norm() < 1e-20);
  // rolling without sliding (dphi_j = -dphi_i) moves no contact point
  CHECK(rotational_slip(RotationSlip::contact_point, true, dphi, Vec3(-dphi), n, r0).norm() == 0.0);
}

TEST_CASE("readings of the paper's rotation term", "[kinematics]") {
  const double r0 = 0.05;
  const Vec3 n(0, 0, 1), di(1e-5, 0, 0), dj(0, 2e-5, 0);
  SECTION("unbonded_only and relative_rotation ignore rotations of bonds") {
    CHECK(rotational_slip(RotationSlip::unbonded_only, true, di, dj, n, r0).norm() == 0.0);
    CHECK(rotational_slip(RotationSlip::relative_rotation, true, di, dj, n, r0).norm() == 0.0);
  }
  SECTION("contacts: sum of rotations for unbonded_only, difference (eq. 6) for relative") {
    const Vec3 sum = -r0 * (di + dj).cross(n), diff = -r0 * (dj - di).cross(n);
    CHECK((rotational_slip(RotationSlip::unbonded_only, false, di, dj, n, r0) - sum).norm() < 1e-22);
    CHECK((rotational_slip(RotationSlip::relative_rotation, false, di, dj, n, r0) - diff).norm() < 1e-22);
    CHECK((rotational_slip(RotationSlip::contact_point, false, di, dj, n, r0) - sum).norm() < 1e-22);
  }
}
