// The lane kernel of the step loop (pair_lanes.hpp) against pair_law(): bitwise equal on
// random pairs (intact bonds, broken pairs touching and apart, contacts), every reading.
#include <catch2/catch.hpp>

#include <random>

#include "rockdem/pair_lanes.hpp"
#include "rockdem/pair_law.hpp"

using namespace rockdem;

TEST_CASE("pair_lanes gives pair_law's results bit for bit, or defers to it", "[pair][lanes]") {
  const Material mat{};
  const PairConstants m(mat);
  const double dt = 1e-4;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto vec = [&](double s) { return Vec3(s * U(rng), s * U(rng), s * U(rng)); };
  long exact = 0, deferred = 0;
  for (RotationSlip reading : {RotationSlip::contact_point, RotationSlip::unbonded_only,
                               RotationSlip::relative_rotation})
    for (int trial = 0; trial < 2000; ++trial) {
      PairLanesIn in;
      Vec3 d[kLanes], dp[kLanes], ai[kLanes], aj[kLanes], fs[kLanes];
      PairState st[kLanes];
      for (int l = 0; l < kLanes; ++l) {
        const Vec3 dir = vec(1.0).normalized();
        d[l] = (2.0 * mat.r0 + 2e-4 * U(rng)) * dir;
        dp[l] = d[l] + vec(1e-4);
        ai[l] = vec(1e-3);
        aj[l] = vec(1e-3);
        fs[l] = vec(100.0);
        fs[l] -= fs[l].dot(dir) * dir;
        st[l] = static_cast<PairState>(trial % 3 == 0 ? l % 3 : (l % 2 ? 0 : 1));
        for (int c = 0; c < 3; ++c) {
          in.d[c][l] = d[l][c];
          in.d_prev[c][l] = dp[l][c];
          in.dphi_i[c][l] = ai[l][c];
          in.dphi_j[c][l] = aj[l][c];
          in.fs[c][l] = fs[l][c];
        }
        in.fn[l] = 100.0 * U(rng);
        in.c[l] = mat.c * (1.0 + U(rng));
        in.bonded[l] = st[l] == PairState::bonded;
      }
      PairLanesOut out;
      pair_lanes(in, out, m, reading, dt);
      for (int l = 0; l < kLanes; ++l) {
        const PairStep r =
            pair_law(d[l], dp[l], ai[l], aj[l], st[l], in.c[l], in.fn[l], fs[l], m, reading, dt);
        if (!out.exact[l]) {
          REQUIRE(r.broke);  // deferred only for a bond that fails now
          ++deferred;
          continue;
        }
        ++exact;
        REQUIRE(!r.broke);
        REQUIRE(out.fn[l] == r.fn);
        REQUIRE(out.viscous[l] == r.viscous);
        REQUIRE(out.friction[l] == r.friction);
        for (int c = 0; c < 3; ++c) {
          REQUIRE(out.fs[c][l] == r.fs[c]);
          REQUIRE(out.f_on_i[c][l] == r.f_on_i[c]);
          REQUIRE(out.moment[c][l] == r.moment[c]);
        }
      }
    }
  CHECK(exact > 10000);
  CHECK(deferred > 100);
}
