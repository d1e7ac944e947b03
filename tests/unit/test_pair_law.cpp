// The composed pair law: failure, fall-back to friction, no pull, moments (eq. 19).
#include <catch2/catch.hpp>

#include "rockdem/laws/pair_law.hpp"

using namespace rockdem;
using Catch::Matchers::WithinRel;

namespace {
const Material mat{};
const double dt = 1e-4;
PairStep step(const Vec3& d, const Vec3& dp, PairState st, double fn, const Vec3& fs,
              const Vec3& dphi_i = Vec3::Zero(), const Vec3& dphi_j = Vec3::Zero()) {
  return pair_law(d, dp, {dphi_i, dphi_j}, {st, mat.c, fn, fs}, mat, RotationSlip::contact_point, dt);
}
}  // namespace

TEST_CASE("an intact bond in tension pulls - and breaks at fn = -c/mu", "[pair]") {
  const double a = 2 * mat.r0;
  const double stretch = 0.9 * mat.c / mat.mu / mat.kn;  // 90% of the tensile strength
  const PairStep r = step(Vec3(a + stretch, 0, 0), Vec3(a, 0, 0), PairState::bonded, 0, Vec3::Zero());
  CHECK(r.state == PairState::bonded);
  CHECK_THAT(r.fn, WithinRel(-0.9 * mat.c / mat.mu, 1e-9));
  CHECK(r.f_on_i.x() > 0.0);  // i is pulled toward j
  const PairStep b = step(Vec3(a + 2 * stretch, 0, 0), Vec3(a + stretch, 0, 0), PairState::bonded, r.fn, r.fs);
  CHECK(b.broke);
  CHECK(b.state == PairState::broken);
  CHECK_THAT(b.break_fn, WithinRel(-1.8 * mat.c / mat.mu, 1e-9));
  CHECK(b.f_on_i == Vec3::Zero());  // apart once broken: no force at all
  CHECK_THAT(b.released, WithinRel(0.5 * b.break_fn * b.break_fn / mat.kn, 1e-12));
}

TEST_CASE("a broken pair in compression keeps pushing and slides at mu fn", "[pair]") {
  const double a = 2 * mat.r0, overlap = 1e-4;
  const Vec3 d(a - overlap, 0, 0), dp = d - Vec3(0, 1e-3, 0);  // large shear step
  const PairStep r = step(d, dp, PairState::broken, 0.0, Vec3::Zero());
  CHECK_THAT(r.fn, WithinRel(mat.kn * overlap, 1e-9));
  CHECK_THAT(r.fs.norm(), WithinRel(mat.mu * r.fn, 1e-12));
  CHECK(r.friction > 0.0);
}

TEST_CASE("moment on both elements is r0 n x (total shear force) - eq. (19)", "[pair]") {
  const double a = 2 * mat.r0;
  const Vec3 d(0, 0, a), dp = d - Vec3(1e-7, 0, 0);
  const PairStep r = step(d, dp, PairState::bonded, 0.0, Vec3::Zero());
  const Vec3 n(0, 0, 1);
  const Vec3 shear = r.f_on_i - r.f_on_i.dot(n) * n;
  CHECK((r.moment - mat.r0 * n.cross(shear)).norm() < 1e-12);
  CHECK(r.moment.norm() > 0.0);
}

TEST_CASE("viscous work of a step is never negative when hs = hr", "[pair]") {
  const double a = 2 * mat.r0;
  const Vec3 d(a, 1e-6, -2e-6), dp(a - 1e-6, 0, 0);
  const PairStep r = step(d, dp, PairState::bonded, 5.0, Vec3(0, 1, 0), Vec3(1e-5, 0, 0), Vec3(0, -1e-5, 3e-5));
  CHECK(r.viscous > 0.0);
}
