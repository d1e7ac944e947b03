// Eqs. (7)-(14): increments, the Mohr-Coulomb envelope and the Coulomb slip.
#include <catch2/catch.hpp>

#include "rockdem/laws/bond_law.hpp"
#include "rockdem/laws/friction_law.hpp"

using namespace rockdem;
using Catch::Matchers::WithinRel;

TEST_CASE("increments add kn dn (compression positive) and ks ds", "[bond]") {
  Material m;
  m.kn = 2e6;
  m.ks = 1e6;
  m.kr = 2 * m.r0 * m.ks;
  const auto e = elastic_increment(10.0, Vec3(1, 0, 0), -1e-6, Vec3(0, 2e-6, 0),
                                   Vec3(0, 0, 3e-6), m);
  CHECK_THAT(e.fn, WithinRel(10.0 + 2.0, 1e-15));  // approaching by 1e-6 m: +kn*1e-6 = 2 N
  CHECK((e.fs - Vec3(1, 2, 3)).norm() < 1e-12);  // kr = 2 r0 ks: rotational slip stiffness ks
}

TEST_CASE("Mohr-Coulomb: fails at |fs| >= c + mu fn - in tension at fn <= -c/mu", "[bond]") {
  const double c = 127, mu = 0.6;
  for (double fn : {-100.0, 0.0, 100.0, 1000.0}) {
    const double limit = c + mu * fn;
    CHECK_FALSE(bond_fails(fn, Vec3(0, std::nextafter(limit, 0.0), 0), c, mu));
    CHECK(bond_fails(fn, Vec3(0, limit, 0), c, mu));
  }
  CHECK(bond_fails(-c / mu, Vec3(Vec3::Zero()), c, mu));
  CHECK_FALSE(bond_fails(-c / mu + 1e-9, Vec3(Vec3::Zero()), c, mu));
}

TEST_CASE("contacts push in proportion to the overlap and never pull", "[friction]") {
  CHECK_THAT(contact_normal_force(1e6, 1e-4), WithinRel(100.0, 1e-15));
  CHECK(contact_normal_force(1e6, -1e-4) == 0.0);
}

TEST_CASE("Coulomb slip caps |fs| at mu fn in its direction and books the energy", "[friction]") {
  const double fn = 100, mu = 0.6, ks = 1e6;
  const Slip stick = coulomb_slip(Vec3(30, 40, 0), fn, mu, ks);  // |fs| = 50 < 60
  CHECK(stick.fs == Vec3(30, 40, 0));
  CHECK(stick.dissipated == 0.0);
  const Slip slide = coulomb_slip(Vec3(60, 80, 0), fn, mu, ks);  // |fs| = 100 > 60
  CHECK((slide.fs - Vec3(36, 48, 0)).norm() < 1e-12);
  CHECK_THAT(slide.dissipated, WithinRel((100.0 * 100 - 60.0 * 60) / (2 * ks), 1e-14));
}
