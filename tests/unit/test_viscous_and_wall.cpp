// Eqs. (15)-(17), (20) and the wall contact on hand-built inputs.
#include <catch2/catch.hpp>

#include "rockdem/laws/viscous_law.hpp"
#include "rockdem/laws/wall_law.hpp"

using namespace rockdem;
using Catch::Matchers::WithinRel;

TEST_CASE("damping coefficients of eqs. (15)-(17) for Table 2", "[viscous]") {
  Material m;  // Table 2: m0 = 1.12, ks = kn = 1e6, kr = 2 r0 ks, h = 0.2
  CHECK_THAT(m.an(), WithinRel(2 * 0.2 * std::sqrt(1.12e6), 1e-15));
  CHECK_THAT(m.as(), WithinRel(2 * 0.2 * std::sqrt(1.12e6), 1e-15));
  CHECK_THAT(m.b(), WithinRel(2 * 0.2 * std::sqrt(1.12 * 0.05 * 1e5 / 2), 1e-15));
  CHECK_THAT(m.b() / m.r0, WithinRel(m.as(), 1e-14));  // kr = 2 r0 ks, hr = hs: b = r0 a_s
}

TEST_CASE("viscous force resists the relative motion", "[viscous]") {
  Material m;
  const double dt = 1e-4;
  const Vec3 n(0, 0, 1);
  const auto v = viscous_forces(1e-8, Vec3(2e-8, 0, 0), Vec3(0, 3e-8, 0), n, m, dt);
  // j separates from i: the force on i points toward j (+n), with a_n dn/dt
  CHECK((v.normal - Vec3(0, 0, m.an() * 1e-8 / dt)).norm() < 1e-12);
  CHECK((v.shear - Vec3(m.as() * 2e-8 / dt, m.b() / m.r0 * 3e-8 / dt, 0)).norm() < 1e-12);
}

TEST_CASE("a wall pushes an overlapping element with kw overlap and never pulls", "[wall]") {
  Material m;
  Walls w;
  w.stiffness_factor = 2.0;
  const Vec3 e(0, 0, 1);  // top wall above the element
  const auto pressed = wall_law(m.r0 - 1e-4, 0.0, e, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), WallConstants(m, w), 1e-4);
  CHECK_THAT(pressed.fn, WithinRel(2.0 * m.kn * 1e-4, 1e-12));
  CHECK((pressed.force - Vec3(0, 0, -pressed.fn)).norm() < 1e-9);
  const auto apart = wall_law(m.r0 + 1e-6, 0.0, e, Vec3::Zero(), Vec3::Zero(), Vec3(1, 0, 0), WallConstants(m, w), 1e-4);
  CHECK(apart.force == Vec3::Zero());
  CHECK(apart.fs == Vec3::Zero());  // history cleared once apart
}

TEST_CASE("wall friction caps the shear force at mu fn and opposes the slip", "[wall]") {
  Material m;
  Walls w;
  m.hs = 0.0;  // elastic part only
  const Vec3 e(0, 0, -1);  // bottom wall
  const double overlap = 1e-4;
  // the element slides +x by 1 mm in one step: trial ks * 1e-3 = 1000 N >> mu fn = 60 N
  const auto r = wall_law(m.r0 - overlap, 0.0, e, Vec3(1e-3, 0, 0), Vec3::Zero(), Vec3::Zero(), WallConstants(m, w), 1e-4);
  CHECK_THAT(r.fs.norm(), WithinRel(w.mu * m.kn * overlap, 1e-12));
  CHECK(r.fs.x() < 0.0);
  // the moment of the wall's shear force about the centre: r0 e x fs
  CHECK((r.moment - m.r0 * e.cross(r.fs)).norm() < 1e-12);
}
