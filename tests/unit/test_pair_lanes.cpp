// The step loop runs pair_law<LaneV> on kLanes pairs at once (lanes.hpp); tests and
// verification run pair_law<Vec3> on one. Both are the same source, but the lane version
// computes both sides of every branch and selects, and is built for the machine's SIMD: the
// results must still be bitwise those of the one-pair law, for every kind of pair (intact
// bond, bond failing now, broken pair touching or apart, contact), every reading, and chunks
// of intact bonds only (where the law skips the contact branch).
#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "rockdem/laws/leapfrog.hpp"
#include "rockdem/laws/pair_law.hpp"

using namespace rockdem;

namespace {
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
}  // namespace

TEST_CASE("pair_law on lanes gives the one-pair results bit for bit", "[pair][lanes]") {
  const Material mat{};
  const PairConstants m(mat);
  const double dt = 1e-4;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto vec = [&](double s) { return Vec3(s * U(rng), s * U(rng), s * U(rng)); };
  long bonds = 0, failing = 0, touching = 0, apart = 0, intact_chunks = 0;
  for (RotationSlip reading : {RotationSlip::contact_point, RotationSlip::unbonded_only,
                               RotationSlip::relative_rotation})
    for (int trial = 0; trial < 2000; ++trial) {
      Vec3 d[kLanes], dp[kLanes], ai[kLanes], aj[kLanes], fs[kLanes];
      PairState st[kLanes];
      LaneV D, DP, AI, AJ, FS;
      LaneS FN, C;
      LaneB BONDED;
      for (int l = 0; l < kLanes; ++l) {
        const Vec3 dir = vec(1.0).normalized();
        d[l] = (2.0 * mat.r0 + 2e-4 * U(rng)) * dir;
        dp[l] = d[l] + vec(1e-4);
        ai[l] = vec(1e-3);
        aj[l] = vec(1e-3);
        fs[l] = vec(100.0);
        fs[l] -= fs[l].dot(dir) * dir;
        // every fourth chunk: all strong intact bonds, the law's shortcut (no contact branch)
        const bool strong = trial % 4 == 3;
        st[l] = strong ? PairState::bonded
                       : static_cast<PairState>(trial % 3 == 0 ? l % 3 : (l % 2 ? 0 : 1));
        set_lane(D, l, d[l]), set_lane(DP, l, dp[l]), set_lane(AI, l, ai[l]), set_lane(AJ, l, aj[l]);
        set_lane(FS, l, fs[l]);
        FN[l] = 100.0 * U(rng);
        C[l] = strong ? 1e6 * mat.c : mat.c * (1.0 + U(rng));  // 0 to 2 c: many bonds fail
        BONDED[l] = st[l] == PairState::bonded ? -1 : 0;
      }
      const PairResult<LaneV> r = pair_law(D, DP, {AI, AJ}, {BONDED, C, FN, FS}, m, reading, dt);
      bool all_intact = true;
      for (int l = 0; l < kLanes; ++l) {
        const PairStep one =
            pair_law(d[l], dp[l], {ai[l], aj[l]}, {st[l], C[l], FN[l], fs[l]}, m, reading, dt);
        bonds += st[l] == PairState::bonded;
        failing += one.broke;
        all_intact = all_intact && st[l] == PairState::bonded && !one.broke;
        touching += st[l] != PairState::bonded && d[l].norm() < 2.0 * mat.r0;
        apart += st[l] != PairState::bonded && d[l].norm() >= 2.0 * mat.r0;
        CHECK(one.broke == (r.broke[l] != 0));
        CHECK(same_bits(one.fn, r.fn[l]));
        CHECK(same_bits(one.fs, lane(r.fs, l)));
        CHECK(same_bits(one.f_on_i, lane(r.f_on_i, l)));
        CHECK(same_bits(one.moment, lane(r.moment, l)));
        CHECK(same_bits(one.viscous, r.viscous[l]));
        CHECK(same_bits(one.friction, r.friction[l]));
        CHECK(same_bits(one.released, r.released[l]));
        if (one.broke) {
          CHECK(same_bits(one.break_fn, r.break_fn[l]));
          CHECK(same_bits(one.break_fs, r.break_fs[l]));
        }
      }
      intact_chunks += all_intact;
    }
  // every kind of pair was exercised
  CHECK(bonds > 1000);
  CHECK(failing > 100);
  CHECK(touching > 1000);
  CHECK(apart > 1000);
  CHECK(intact_chunks > 1000);  // the shortcut for chunks of intact bonds
}

// The step loop moves pair data with load_lanes/store_lanes (consecutive pairs, a transpose by
// shuffles), gather_lanes/scatter_lanes (elements, and pairs out of order, by index) and
// store_records/load_record (the pairs' forces and moments for the element gather): the lanes must hold exactly the vectors
// set_lane() would put there, and memory must get back exactly what lane() reads.
TEST_CASE("lane loads, stores and gathers move vectors bit for bit", "[lanes]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Vec3> v(5 * kLanes);
  std::vector<double> x(5 * kLanes);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = Vec3(U(rng), U(rng), U(rng)), x[k] = U(rng);
  for (int start = 0; start < 3 * kLanes; start += 3) {  // aligned or not
    const LaneV a = load_lanes(&v[start]);
    const LaneS s = load_lanes(&x[start]);
    for (int l = 0; l < kLanes; ++l) {
      CHECK(same_bits(lane(a, l), v[start + l]));
      CHECK(same_bits(s[l], x[start + l]));
    }
    std::vector<Vec3> w(v.size(), Vec3::Zero());
    std::vector<double> y(x.size(), 0.0);
    store_lanes(&w[start], a);
    store_lanes(&y[start], s);
    for (std::size_t k = 0; k < w.size(); ++k) {  // the kLanes targets written, nothing else
      const bool inside = k >= std::size_t(start) && k < std::size_t(start + kLanes);
      CHECK(same_bits(w[k], inside ? v[k] : Vec3::Zero()));
      CHECK(same_bits(y[k], inside ? x[k] : 0.0));
    }
  }
  // gathers: scattered, repeated, the first and the last vector of the array (whose storage
  // ends there: nothing past its z may be read), descending
  const int n = static_cast<int>(v.size());
  for (int pattern = 0; pattern < 4; ++pattern) {
    int idx[kLanes];
    for (int l = 0; l < kLanes; ++l)
      idx[l] = pattern == 0 ? (7 * l + 3) % n
               : pattern == 1 ? n - 1
               : pattern == 2 ? (l % 2 ? n - 1 : 0)
                              : n - 1 - 3 * l;
    const LaneV g = gather_lanes(v.data(), idx);
    for (int l = 0; l < kLanes; ++l) CHECK(same_bits(lane(g, l), v[idx[l]]));
  }
  // doubles and vectors by index, back and forth: pairs taken out of order (reversed here)
  int reversed[kLanes];
  for (int l = 0; l < kLanes; ++l) reversed[l] = kLanes - l;  // 1 .. kLanes
  std::vector<double> xd(kLanes + 2), y(kLanes + 2, 9.0);
  std::vector<Vec3> w(kLanes + 2, Vec3::Constant(9.0));
  for (int k = 0; k < kLanes + 2; ++k) xd[k] = v[k].x();
  const LaneS xs = gather_lanes(xd.data(), reversed);
  scatter_lanes(y.data(), reversed, xs);
  scatter_lanes(w.data(), reversed, load_lanes(&v[0]));
  for (int l = 0; l < kLanes; ++l) CHECK(same_bits(xs[l], xd[kLanes - l]));
  for (int k = 0; k < kLanes + 2; ++k) {
    const bool inside = k >= 1 && k <= kLanes;
    CHECK(same_bits(y[k], inside ? xd[k] : 9.0));
    CHECK(same_bits(w[k], inside ? v[kLanes - k] : Vec3::Constant(9.0)));
  }
  // records: kLanes forces, moments and energy terms into PairForce records by index (a
  // transpose), and a record back as one Record (f_on_i, viscous, m_on_ij, friction); the
  // records around are left as they were
  const LaneV f = load_lanes(&v[0]), m = load_lanes(&v[2 * kLanes]);
  const LaneS visc = load_lanes(&x[0]), fric = load_lanes(&x[2 * kLanes]);
  std::vector<PairForce> rec(kLanes + 2, PairForce{Vec3::Constant(9.0), 9.0, Vec3::Constant(9.0), 9.0});
  store_records(rec.data(), reversed, f, visc, m, fric);
  for (int k = 0; k < kLanes + 2; ++k) {
    const bool inside = k >= 1 && k <= kLanes;  // record k holds lane kLanes - k
    const Vec3 fk = inside ? v[kLanes - k] : Vec3::Constant(9.0);
    const Vec3 mk = inside ? v[2 * kLanes + kLanes - k] : Vec3::Constant(9.0);
    const double vk = inside ? x[kLanes - k] : 9.0, rk = inside ? x[2 * kLanes + kLanes - k] : 9.0;
    CHECK(same_bits(rec[k].f_on_i, fk));
    CHECK(same_bits(rec[k].m_on_ij, mk));
    CHECK(same_bits(rec[k].viscous, vk));
    CHECK(same_bits(rec[k].friction, rk));
    const Record r = load_record(&rec[k]);
    CHECK((same_bits(r[0], fk.x()) && same_bits(r[1], fk.y()) && same_bits(r[2], fk.z()) &&
           same_bits(r[3], vk) && same_bits(r[4], mk.x()) && same_bits(r[5], mk.y()) &&
           same_bits(r[6], mk.z()) && same_bits(r[7], rk)));
  }
}

// The step loop integrates eq. (1) on kLanes elements at once (leapfrog<LaneV>) and on the
// block's last few one by one (leapfrog<Vec3>): both must give each element bitwise the same
// new state and the same largest displacement, and a non-finite value in any one lane, in
// position, force or moment, must be reported.
TEST_CASE("leapfrog on lanes gives the one-element results bit for bit", "[lanes][leapfrog]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int n = kLanes;
  Elements a;
  a.resize(n);
  Array<Vec3> at_search(n);
  for (int e = 0; e < n; ++e) {
    for (auto* x : {&a.u, &a.u_prev, &a.v, &a.phi, &a.phi_prev, &a.omega, &a.force, &a.moment})
      (*x)[e] = Vec3(U(rng), U(rng), U(rng));
    at_search[e] = a.u[e] + 1e-3 * Vec3(U(rng), U(rng), U(rng));
  }
  const double dt_over_m0 = 0.37, dt_over_I0 = 2.9, dt = 1e-4;
  Elements b = a;
  LeapfrogCheck in_lanes, one_by_one;
  leapfrog<LaneV>(a, at_search, 0, dt_over_m0, dt_over_I0, dt, in_lanes);
  for (int e = 0; e < n; ++e) leapfrog<Vec3>(b, at_search, e, dt_over_m0, dt_over_I0, dt, one_by_one);
  for (int e = 0; e < n; ++e)
    for (auto m : {&Elements::u, &Elements::u_prev, &Elements::v, &Elements::phi,
                   &Elements::phi_prev, &Elements::omega})
      CHECK(same_bits((a.*m)[e], (b.*m)[e]));
  CHECK(same_bits(in_lanes.moved2, one_by_one.moved2));
  CHECK(in_lanes.moved2 > 0.0);
  CHECK_FALSE(in_lanes.non_finite);
  CHECK_FALSE(one_by_one.non_finite);

  // every component of every lane (the lane update runs on the doubles as stored)
  for (int l = 0; l < kLanes; ++l)
    for (int what = 0; what < 3; ++what)
      for (int k = 0; k < 3; ++k) {
        Elements c = b;
        const double bad = what == 1 ? std::numeric_limits<double>::infinity()
                                     : std::numeric_limits<double>::quiet_NaN();
        (what == 0 ? c.u : what == 1 ? c.force : c.moment)[l][k] = bad;
        LeapfrogCheck check;
        leapfrog<LaneV>(c, at_search, 0, dt_over_m0, dt_over_I0, dt, check);
        CHECK(check.non_finite);
      }
}

#include "rockdem/laws/bond_moment_law.hpp"

// The bond moment (model.rotation_constraint = "bond_moment") on lanes against one pair, for
// intact bonds, bonds failing now and pairs without a bond, with moments stored from earlier
// steps: the same bits. And the law itself: a turn about the bond moves only the twist, one
// normal to it only the bending moment, a rigid turn of both elements neither.
TEST_CASE("bond_moment on lanes gives the one-pair results bit for bit", "[pair][lanes][moment]") {
  const Material mat{};
  const PairConstants m(mat);
  const double dt = 1e-4;
  std::mt19937_64 rng(4711);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto vec = [&](double s) { return Vec3(s * U(rng), s * U(rng), s * U(rng)); };
  for (int trial = 0; trial < 2000; ++trial) {
    Vec3 d[kLanes], dp[kLanes], ai[kLanes], aj[kLanes], bend[kLanes];
    double twist[kLanes];
    bool intact[kLanes], broke[kLanes];
    LaneV D, DP, AI, AJ, BEND;
    LaneS TWIST;
    LaneB INTACT, BROKE;
    for (int l = 0; l < kLanes; ++l) {
      const Vec3 dir = vec(1.0).normalized();
      d[l] = (2.0 * mat.r0 + 2e-4 * U(rng)) * dir;
      dp[l] = d[l] + vec(1e-4);
      ai[l] = vec(1e-3);
      aj[l] = vec(1e-3);
      bend[l] = vec(10.0);
      bend[l] -= bend[l].dot(dp[l].normalized()) * dp[l].normalized();
      twist[l] = 10.0 * U(rng);
      const int kind = (trial + l) % 3;  // intact, failing now, no bond
      intact[l] = kind == 0;
      broke[l] = kind == 1;
      set_lane(D, l, d[l]), set_lane(DP, l, dp[l]), set_lane(AI, l, ai[l]), set_lane(AJ, l, aj[l]);
      set_lane(BEND, l, bend[l]);
      TWIST[l] = twist[l];
      INTACT[l] = intact[l] ? -1 : 0;
      BROKE[l] = broke[l] ? -1 : 0;
    }
    const BondMoment<LaneV> r =
        bond_moment(pair_kinematics(D, DP), AI, AJ, BEND, TWIST, INTACT, BROKE, m, dt);
    for (int l = 0; l < kLanes; ++l) {
      const BondMoment<Vec3> one = bond_moment(pair_kinematics(d[l], dp[l]), ai[l], aj[l], bend[l],
                                               twist[l], intact[l], broke[l], m, dt);
      REQUIRE(same_bits(lane(r.bend, l), one.bend));
      REQUIRE(same_bits(r.twist[l], one.twist));
      REQUIRE(same_bits(lane(r.on_i, l), one.on_i));
      REQUIRE(same_bits(r.viscous[l], one.viscous));
      REQUIRE(same_bits(r.released[l], one.released));
      if (!intact[l]) REQUIRE((one.on_i == Vec3::Zero() && one.bend == Vec3::Zero() && one.twist == 0.0));
      if (intact[l]) REQUIRE(one.viscous >= 0.0);  // the dampers only dissipate
      if (broke[l]) REQUIRE(one.released > 0.0);
    }
  }
  // one pair along x at rest, from zero moment, no damping
  Material still = mat;
  still.hr = 0.0;
  const PairConstants s(still);
  const Vec3 d(2.0 * mat.r0, 0, 0), z = Vec3::Zero();
  const auto turn = [&](const Vec3& ai, const Vec3& aj) {
    return bond_moment(pair_kinematics(d, d), ai, aj, z, 0.0, true, false, s, dt);
  };
  const BondMoment<Vec3> tw = turn(z, Vec3(1e-3, 0, 0)), be = turn(z, Vec3(0, 1e-3, 0)),
                         rigid = turn(Vec3(1e-3, 2e-3, 3e-3), Vec3(1e-3, 2e-3, 3e-3));
  CHECK(tw.twist == Approx(mat.kr * mat.r0 / 4.0 * 1e-3).epsilon(1e-14));  // k_twist dtheta
  CHECK(tw.bend == Vec3::Zero());
  CHECK(be.bend.y() == Approx(mat.kr * mat.r0 / 8.0 * 1e-3).epsilon(1e-14));  // k_bend dtheta
  CHECK(be.twist == 0.0);
  CHECK(rigid.on_i.norm() < 1e-12);  // objectivity: no relative turn, no moment
  CHECK(moment_energy(be.bend, be.twist, s) == Approx(0.5 * be.bend.y() * 1e-3).epsilon(1e-13));
}
