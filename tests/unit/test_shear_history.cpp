// The shear history turns with the pair: exact rotations, magnitude kept.
#include <catch2/catch.hpp>

#include "rockdem/laws/shear_history.hpp"

using namespace rockdem;

TEST_CASE("a quarter turn of the normal turns the history with it", "[history]") {
  // n' = x -> n = y is the rotation by 90 degrees about z, which maps y to -x and keeps z.
  const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  CHECK((rotate_shear_history(Vec3(3.0 * y), x, y, 0.0) - Vec3(-3, 0, 0)).norm() < 1e-15);
  CHECK((rotate_shear_history(Vec3(2.0 * z), x, y, 0.0) - 2.0 * z).norm() < 1e-15);
}

TEST_CASE("a twist about the normal rotates the history by t to second order", "[history]") {
  const Vec3 z(0, 0, 1), f(5, 0, 0);
  for (double t : {1e-2, 1e-3}) {
    const Vec3 g = rotate_shear_history(f, z, z, t);
    // second-order rotation: angle t + O(t^3) (atan2 of (t, 1 - t^2/2) = t + t^3/6 + ...),
    // magnitude 5 (1 + t^4/8 + ...)
    CHECK(std::abs(std::atan2(g.y(), g.x()) - t) < 0.2 * t * t * t);
    CHECK(std::abs(g.norm() - 5.0) < 5.0 * 0.2 * t * t * t * t);
    CHECK(std::abs(std::atan2(g.y(), g.x()) - t) > 0.1 * t * t * t);  // and not exact: the bound is tight
  }
}

TEST_CASE("the turned history is tangent and keeps its magnitude for any small turn", "[history]") {
  const Vec3 np = Vec3(1, 2, 3).normalized();
  const Vec3 n = (np + Vec3(1e-3, -2e-3, 5e-4)).normalized();
  const Vec3 f = Vec3(3, 0, -1) - Vec3(3, 0, -1).dot(np) * np;  // tangent to n'
  const Vec3 g = rotate_shear_history(f, np, n, 1e-4);
  CHECK(std::abs(g.dot(n)) < 1e-14);
  CHECK(std::abs(g.norm() - f.norm()) < 1e-13 * f.norm());
}
