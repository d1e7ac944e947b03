// The laws on counted scalars (counted_lanes.hpp): the same values as on Vec3, bit for bit,
// and the operation counts of two laws counted by hand from their source.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "rockdem/kernel/counted_lanes.hpp"
#include "rockdem/laws/leapfrog.hpp"
#include "rockdem/laws/pair_law.hpp"

using namespace rockdem;

namespace {
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
}  // namespace

TEST_CASE("the law on counted scalars gives the one-pair results bit for bit", "[pair][count]") {
  const Material mat{};
  const PairConstants pc(mat);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto vec = [&](double s) { return Vec3(s * U(rng), s * U(rng), s * U(rng)); };
  for (RotationSlip reading : {RotationSlip::contact_point, RotationSlip::relative_rotation})
    for (int trial = 0; trial < 300; ++trial) {
      const Vec3 dir = vec(1.0).normalized();
      const Vec3 d = (2.0 * mat.r0 + 2e-4 * U(rng)) * dir, dp = d + vec(1e-4);
      const Vec3 ai = vec(1e-3), aj = vec(1e-3);
      Vec3 fs = vec(100.0);
      fs -= fs.dot(dir) * dir;
      const double fn = 100.0 * U(rng), c = mat.c * (1.0 + U(rng));
      const bool bonded = trial % 2 == 0;
      const PairResult<Vec3> a = pair_law<Vec3>(pair_kinematics(d, dp), {ai, aj}, {bonded, c, fn, fs}, pc, reading, 1e-4);
      const PairResult<CountedV> b =
          pair_law<CountedV>(pair_kinematics(counted(d), counted(dp)), {counted(ai), counted(aj)},
                             {bonded, c, fn, counted(fs)}, pc, reading, 1e-4);
      REQUIRE(a.broke == b.broke);
      REQUIRE(same_bits(a.fn, b.fn.v));
      REQUIRE(same_bits(a.fs, value(b.fs)));
      REQUIRE(same_bits(a.f_on_i, value(b.f_on_i)));
      REQUIRE(same_bits(a.moment, value(b.moment)));
      REQUIRE(same_bits(a.viscous, b.viscous.v));
      REQUIRE(same_bits(a.friction, b.friction.v));
    }
}

// Counted by hand from pair_kinematics.hpp and lanes.hpp: |d| = sqrt(d.d) (3 mul, 2 add,
// 1 sqrt); n = d / |d| (3 div); n' = normalized(d') (3 mul, 2 add, 1 compare, 1 sqrt, 3 div,
// both sides computed as the lanes do); dn = |d| - d'.n (3 mul, 3 add); ds = d - d' - dn n
// (3 mul, 6 add).
TEST_CASE("the kinematics' operations are those written in eqs. (2)-(5)", "[count]") {
  const OperationCount before = operation_count();
  pair_kinematics(counted(Vec3(1.0, 2.0, 3.0)), counted(Vec3(1.1, 2.0, 2.9)));
  const OperationCount n = operation_count() - before;
  CHECK(n.mul == 12);
  CHECK(n.add == 13);
  CHECK(n.div == 6);
  CHECK(n.sqrt == 2);
  CHECK(n.compare == 1);
}

// Counted by hand from leapfrog.hpp: v and omega (6 mul, 6 add), u and phi (6 mul, 6 add),
// the finiteness check (9 add for x - x, 9 mul and 8 add for the three dots and their sum,
// 1 compare), the displacement since the search (3 add, 3 mul, 2 add, 1 compare in max_into).
TEST_CASE("the integration's operations are those written in eq. (1)", "[count]") {
  Elements E;
  E.resize(1);
  E.force[0] = Vec3(1, 2, 3);
  E.moment[0] = Vec3(4, 5, 6);
  const Array<Vec3> at_search(1, Vec3::Zero());
  LeapfrogCheck check;
  const OperationCount before = operation_count();
  leapfrog<CountedV>(E, at_search, 0, 0.5, 0.25, 1e-3, check);
  const OperationCount n = operation_count() - before;
  CHECK(n.mul == 24);
  CHECK(n.add == 34);
  CHECK(n.div == 0);
  CHECK(n.compare == 2);
  CHECK(!check.non_finite);
}
