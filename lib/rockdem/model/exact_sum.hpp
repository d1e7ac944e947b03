// exact_sum.hpp: sums of doubles carried exactly and rounded once, to the nearest double (ties
// to even), so a sum has the same bits in whatever order its terms are added, split among
// threads or processes (the ledger and the energies of stress_strain.csv; MODEL.md, "Sums").
//
// The terms accumulate as an integer in units of 2^-1074 (the smallest double), in base-2^32
// digits held in 64-bit words: a term adds to three digits without carrying, and the digits are
// carried every 2^30 terms and before they are read. The integer sum of two accumulators'
// carried digits is exact, in any order: that is how processes combine theirs.
#pragma once
#include <array>
#include <cstdint>
#include <cstring>

namespace rockdem {

class ExactSum {
 public:
  // 2^-1074 .. 2^1024 is 2098 bits: 66 digits, and one for the carries of up to 2^31 sums
  static constexpr int kDigits = 67;
  using Digits = std::array<std::int64_t, kDigits>;
  enum Special : std::uint32_t { nan = 1, plus_inf = 2, minus_inf = 4 };

  // Always inlined: the step kernels, compiled for several CPUs, keep their own copy.
  [[gnu::always_inline]] inline void add(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const unsigned biased = static_cast<unsigned>(bits >> 52) & 0x7ffu;
    std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
    const bool negative = bits >> 63;
    if (biased == 0x7ffu) {  // inf or NaN
      special_ |= mantissa ? nan : negative ? minus_inf : plus_inf;
      return;
    }
    if (biased) mantissa |= std::uint64_t{1} << 52;
    // x = mantissa 2^(e - 1075), e = max(biased, 1): its lowest bit is bit e - 1 of the integer
    const unsigned at = (biased ? biased : 1u) - 1u;
    // mantissa 2^(at % 32) in three digits: its low and high 32 bits shifted, the low's carry
    const unsigned shift = at % 32;
    const std::uint64_t low = (mantissa & 0xffffffffu) << shift;
    const std::uint64_t high = ((mantissa >> 32) << shift) + (low >> 32);
    std::int64_t* d = &digits_[at / 32];
    const auto d0 = static_cast<std::int64_t>(low & 0xffffffffu);
    const auto d1 = static_cast<std::int64_t>(high & 0xffffffffu);
    const auto d2 = static_cast<std::int64_t>(high >> 32);
    if (negative) {
      d[0] -= d0;
      d[1] -= d1;
      d[2] -= d2;
    } else {
      d[0] += d0;
      d[1] += d1;
      d[2] += d2;
    }
    if (++uncarried_ == kCarryEvery) carry();
  }
  // this + other, exactly
  void add(const ExactSum& other);
  // the sum rounded to the nearest double, ties to even; NaN if a term was NaN or both
  // infinities were added, else an infinity if one was; inf beyond the largest double
  double value() const;
  // the carried digits (each in [0, 2^32), the last signed) and the specials, for a reduction
  // over processes: the element-wise integer sums of up to 2^31 of them, made into an ExactSum
  // by from_carried, is the sum of all their terms
  Digits carried() const;
  std::uint32_t specials() const { return special_; }
  static ExactSum from_carried(const Digits& sum, std::uint32_t specials);

 private:
  static constexpr std::uint32_t kCarryEvery = 1u << 30;  // a digit takes 2^31 terms
  void carry();
  Digits digits_{};
  std::uint32_t uncarried_ = 0, special_ = 0;
};

}  // namespace rockdem
