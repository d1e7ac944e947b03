// Properties of the exact sums (exact_sum.hpp) that the ledger and the energies use: the sum
// of any terms is the exact sum rounded once to the nearest double, whatever their order and
// however they are split. RC_PARAMS="seed=..." reproduces a failure (generators.hpp).
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "rockdem/model/exact_sum.hpp"

using rockdem::ExactSum;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// a double of any sign, mantissa and exponent in [lo, hi] (the whole range when asked)
double any_double(std::mt19937_64& rng, int lo, int hi) {
  const std::uint64_t mantissa = rng() >> 11;  // 53 random bits
  const int exponent = std::uniform_int_distribution<int>(lo, hi)(rng);
  const double x = std::ldexp(static_cast<double>(mantissa), exponent - 53);
  return rng() & 1 ? -x : x;
}

double sum_of(const std::vector<double>& terms) {
  ExactSum s;
  for (double x : terms) s.add(x);
  return s.value();
}

}  // namespace

TEST_CASE("an exact sum is the exact sum of its terms rounded once") {
  // The independent expectation: IEEE addition of two doubles is their exact sum rounded to
  // the nearest double, ties to even, so for two terms the exact sum must give x + y bit for
  // bit, across the whole range (subnormals, cancellation, overflow to inf, ties).
  rc::prop("two terms: x + y", [] {
    std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
    const int span = *rc::gen::element(8, 60, 300, 2000);  // exponents near or far apart
    const int at = *rc::gen::inRange(-1074 + span / 2, 1024 - span / 2);
    const double x = any_double(rng, at - span / 2, at + span / 2);
    double y = any_double(rng, at - span / 2, at + span / 2);
    if (*rc::gen::inRange(0, 4) == 0) y = -x + any_double(rng, at - 60, at - 50);  // cancellation
    RC_ASSERT(same_bits(sum_of({x, y}), x + y));
  });
  // Integers: terms k_i 2^s with |k_i| < 2^52 are exact in a 128-bit integer, whose conversion
  // to double (GCC's) rounds to nearest, ties to even; the scale keeps the result normal.
  rc::prop("many terms on one scale: the integer sum rounded", [] {
    std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
    const int n = *rc::gen::inRange(1, 3000);
    const int scale = *rc::gen::inRange(-960, 900);
    __extension__ typedef __int128 Wide;
    Wide exact = 0;
    std::vector<double> terms;
    for (int k = 0; k < n; ++k) {
      const auto m = static_cast<std::int64_t>(rng() >> 12) * (rng() & 1 ? -1 : 1);
      exact += m;
      terms.push_back(std::ldexp(static_cast<double>(m), scale));
    }
    RC_ASSERT(same_bits(sum_of(terms), std::ldexp(static_cast<double>(exact), scale)));
  });
  // Order and split: the same terms shuffled, or added in two accumulators joined by add() or
  // through carried() and from_carried() (as processes join theirs), give the same bits.
  rc::prop("any order, any split", [] {
    std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
    const int n = *rc::gen::inRange(2, 2000);
    std::vector<double> terms;
    for (int k = 0; k < n; ++k) terms.push_back(any_double(rng, -1074, 1000));
    const double once = sum_of(terms);
    std::shuffle(terms.begin(), terms.end(), rng);
    RC_ASSERT(same_bits(sum_of(terms), once));
    const int cut = *rc::gen::inRange(0, n);
    ExactSum a, b;
    for (int k = 0; k < n; ++k) (k < cut ? a : b).add(terms[k]);
    ExactSum joined = a;
    joined.add(b);
    RC_ASSERT(same_bits(joined.value(), once));
    ExactSum::Digits digits = a.carried();
    const ExactSum::Digits db = b.carried();
    for (int k = 0; k < ExactSum::kDigits; ++k) digits[k] += db[k];
    RC_ASSERT(same_bits(ExactSum::from_carried(digits, a.specials() | b.specials()).value(), once));
  });
}

TEST_CASE("an exact sum keeps what naive summation loses, and its specials") {
  // 1e300 + 1e-300 - 1e300: the small term survives
  CHECK(same_bits(sum_of({1e300, 1e-300, -1e300}), 1e-300));
  // 2^53 + 1 + 1: naively 2^53 (each +1 a tie to even), exactly 2^53 + 2
  CHECK(same_bits(sum_of({9007199254740992.0, 1.0, 1.0}), 9007199254740994.0));
  // the smallest subnormal, and terms that cancel to +0
  CHECK(same_bits(sum_of({std::ldexp(1.0, -1074), std::ldexp(1.0, -1074), -std::ldexp(1.0, -1074)}),
                  std::ldexp(1.0, -1074)));
  CHECK(same_bits(sum_of({0.1, -0.1}), 0.0));
  CHECK(same_bits(sum_of({}), 0.0));
  // beyond the largest double: inf, as IEEE addition gives
  const double big = std::numeric_limits<double>::max();
  CHECK(same_bits(sum_of({big, big}), big + big));
  CHECK(same_bits(sum_of({big, big, -big}), big));  // exact: the intermediate overflow is not one
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(same_bits(sum_of({1.0, inf}), inf));
  CHECK(same_bits(sum_of({1.0, -inf}), -inf));
  CHECK(std::isnan(sum_of({inf, -inf})));
  CHECK(std::isnan(sum_of({1.0, std::numeric_limits<double>::quiet_NaN()})));
  // 1.5 2^30 terms that each add 2^31 to the same digit: past 2^63 without the carry made
  // every 2^30 terms
  ExactSum s;
  const double unit = std::ldexp(1.0, -1074 + 31);  // the top bit of a digit
  const long n = 3L << 29;
  for (long k = 0; k < n; ++k) s.add(unit);
  CHECK(same_bits(s.value(), std::ldexp(static_cast<double>(n), -1074 + 31)));
}
