#include "rockdem/model/exact_sum.hpp"

#include <cmath>
#include <limits>

namespace rockdem {

__extension__ typedef unsigned __int128 Wide;  // GCC's and Clang's 128-bit integer

void ExactSum::carry() {
  for (int k = 0; k + 1 < kDigits; ++k) {
    const std::int64_t c = digits_[k] >> 32;  // floor division: the digit left in [0, 2^32)
    digits_[k] -= c * (std::int64_t{1} << 32);
    digits_[k + 1] += c;
  }
  uncarried_ = 0;
}

void ExactSum::add(const ExactSum& other) {
  carry();
  const Digits o = other.carried();
  for (int k = 0; k < kDigits; ++k) digits_[k] += o[k];
  special_ |= other.special_;
  uncarried_ = 1;  // each digit below 2^33 now: carried again well before 2^31 more terms
}

ExactSum::Digits ExactSum::carried() const {
  ExactSum c = *this;
  c.carry();
  return c.digits_;
}

ExactSum ExactSum::from_carried(const Digits& sum, std::uint32_t specials) {
  ExactSum s;
  s.digits_ = sum;
  s.special_ = specials;
  s.carry();
  return s;
}

double ExactSum::value() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (special_ & nan || (special_ & plus_inf && special_ & minus_inf))
    return std::numeric_limits<double>::quiet_NaN();
  if (special_) return special_ & plus_inf ? inf : -inf;
  Digits d = carried();
  // carried, the lower digits are non-negative: the top digit's sign is the sum's
  const bool negative = d[kDigits - 1] < 0;
  if (negative) {
    for (auto& x : d) x = -x;
    d = from_carried(d, 0).digits_;
  }
  int top = kDigits - 1;
  while (top >= 0 && d[top] == 0) --top;
  if (top < 0) return 0.0;
  // the top three digits as an integer m, the sum being (m + a fraction) 2^(32 low - 1074)
  const int low = top >= 2 ? top - 2 : 0;
  Wide m = 0;
  for (int k = top; k >= low; --k) m = m << 32 | static_cast<std::uint64_t>(d[k]);
  bool sticky = false;  // a nonzero digit below those
  for (int k = 0; k < low; ++k) sticky = sticky || d[k] != 0;
  int bits = 0;
  for (Wide r = m; r; r >>= 1) ++bits;
  int exponent = 32 * low - 1074;
  std::uint64_t mantissa;
  if (bits <= 53) {  // exact (only where low = 0: the sum is a multiple of 2^-1074 below 2^-1021)
    mantissa = static_cast<std::uint64_t>(m);
  } else {
    const int drop = bits - 53;  // the bits below the 53 kept, the first of them the half
    const Wide rest = m & ((static_cast<Wide>(1) << drop) - 1);
    const Wide half = static_cast<Wide>(1) << (drop - 1);
    mantissa = static_cast<std::uint64_t>(m >> drop);
    exponent += drop;
    if (rest > half || (rest == half && (sticky || (mantissa & 1)))) ++mantissa;  // ties to even
  }
  const double r = std::ldexp(static_cast<double>(mantissa), exponent);  // exact, or inf
  return negative ? -r : r;
}

}  // namespace rockdem
