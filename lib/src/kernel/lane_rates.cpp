// lane_rates.cpp: the rates one core reaches with this kernel's lane arithmetic (lanes.hpp),
// compiled once per CPU target beside step_kernel.cpp (CMake), for `rockdem bench`'s
// roofline line: additions, multiplications, fused multiply-adds, divisions and square roots
// per second, each from independent chains of whole registers (enough to hide each
// operation's latency, so the figure is the throughput), and the bandwidth of a triad
// a = b + s c over arrays of a given size (the caches' or the memory's, by size).
// Nothing of the standard library is instantiated here (step_kernel.cpp says why).
#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "rockdem/kernel/lanes.hpp"
#include "rockdem/kernel/step_kernel.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {
namespace {

// chains in flight: more than latency x pipes of any current core, fewer than the registers
// (32 with AVX-512, 16 below it) less the constants, so that none spills to the stack
#if defined(__AVX512F__)
constexpr int kChains = 24;
#else
constexpr int kChains = 12;
#endif

// seconds of `reps` rounds of `op` on every chain, and a value the chains leave (so that
// the compiler keeps them)
template <class Op>
double time_chains(Op op, LaneS seed, long reps, double& sink) {
  LaneS a[kChains];
  for (int k = 0; k < kChains; ++k) a[k] = seed + static_cast<double>(k) * 1e-3;
  const double t0 = omp_get_wtime();
  for (long r = 0; r < reps; ++r)
#pragma GCC unroll 32  // every chain in its own register, none through the stack
    for (int k = 0; k < kChains; ++k) a[k] = op(a[k]);
  const double t = omp_get_wtime() - t0;
  for (int k = 0; k < kChains; ++k) sink += a[k][0];
  return t;
}

// The fastest of three windows of `window(reps)` seconds, with reps doubled from `reps` until
// one window lasts at least `seconds`; `reps` is left at the count timed
template <class Window>
double fastest_window(Window window, long& reps, double seconds) {
  while (window(reps) < seconds) reps *= 2;
  double best = 1e300;
  for (int round = 0; round < 3; ++round) {
    const double t = window(reps);
    best = t < best ? t : best;
  }
  return best;
}

// operations (on doubles: lanes x instructions) per second of `op`
template <class Op>
double rate_of(Op op, LaneS seed, double seconds, double& sink) {
  long reps = 1024;
  const double t = fastest_window([&](long n) { return time_chains(op, seed, n, sink); }, reps, seconds);
  return static_cast<double>(reps) * kChains * kLanes / t;
}

LaneS splat(double x) {
  LaneS s;
  for (int l = 0; l < kLanes; ++l) s[l] = x;
  return s;
}

}  // namespace

LaneRates lane_rates(double seconds) {
  // constants the compiler cannot know (x * 1 or x + 0 would otherwise fold away)
  volatile double one_v = 1.0, tiny_v = 1e-300;
  const LaneS one = splat(one_v), tiny = splat(tiny_v);
  double sink = 0.0;
  LaneRates r{};
  r.add = rate_of([&](LaneS x) { return x + tiny; }, one, seconds, sink);
  r.mul = rate_of([&](LaneS x) { return x * one; }, one, seconds, sink);
  r.div = rate_of([&](LaneS x) { return one / x; }, one + 0.5, seconds, sink);
  r.sqrt = rate_of([&](LaneS x) { return sqrt(x); }, one + 0.5, seconds, sink);
#if defined(__AVX512F__)
  r.fma = rate_of([&](LaneS x) { return LaneS(_mm512_fmadd_pd(__m512d(x), __m512d(one), __m512d(tiny))); },
                  one, seconds, sink);
#elif defined(__FMA__) && defined(__AVX__)
  r.fma = rate_of([&](LaneS x) { return LaneS(_mm256_fmadd_pd(__m256d(x), __m256d(one), __m256d(tiny))); },
                  one, seconds, sink);
#endif
  r.sink = sink;
  return r;
}

// bytes per second of a = b + s c over n doubles each (24 n bytes a pass: two arrays read, one
// written)
double triad_rate(double* a, const double* b, const double* c, long n, double seconds) {
  volatile double s_v = 0.5;
  const double s = s_v;
  const auto window = [&](long passes) {
    const double t0 = omp_get_wtime();
    for (long p = 0; p < passes; ++p)
      for (long k = 0; k < n; ++k) a[k] = b[k] + s * c[k];
    return omp_get_wtime() - t0;
  };
  long passes = 1;
  const double t = fastest_window(window, passes, seconds);
  return 24.0 * static_cast<double>(n) * static_cast<double>(passes) / t;
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
