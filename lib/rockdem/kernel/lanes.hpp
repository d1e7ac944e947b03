// lanes.hpp: the arithmetic the law headers are written in, for one pair or for kLanes pairs.
//
// Every law (pair_kinematics, shear_history, bond_law, friction_law, viscous_law, pair_law) is
// a template over its vector type V, written once:
//   V = Vec3:  one pair; scalars are double, masks bool (tests, verification, wall contacts);
//   V = LaneV: kLanes pairs at once; scalars LaneS (GCC/Clang vector extension, as wide as the
//              CPU's SIMD registers the file is built for: each operation is one instruction),
//              masks LaneB (all bits set where true), vectors three LaneS.
// Branches of a law are written as select(mask, a, b), which computes both sides: a lane takes
// its own branch and no lane's result depends on another's. The helpers below do the same
// floating-point operations in the same order for both types (dot: x + y + z; cross: Eigen's
// component order), so a pair's result is bitwise the same alone or in a lane
// (tests/unit/test_pair_lanes.cpp), with -ffp-contract=off (no FMA changes a rounding).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "rockdem/model/state.hpp"

// The step kernel is compiled once per CPU target (step_kernel.cpp, CMake), each time with
// its own kLanes. So that no two of them, or they and the rest of the library, share a
// definition, the lanes and the laws live in a namespace named after the target
// (ROCKDEM_KERNEL_NS, set by CMake for each kernel); other files see the portable one. It is
// an inline namespace: code names rockdem::pair_law whichever it is. GCC's note that a wide
// vector is passed differently between CPUs (-Wpsabi) concerns calls that never cross a
// kernel's boundary.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#ifndef ROCKDEM_KERNEL_NS
#define ROCKDEM_KERNEL_NS portable
#endif

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {

// as many pairs as one SIMD register holds doubles, so each lane operation is one instruction
#if defined(__AVX512F__)
constexpr int kLanes = 8;
#elif defined(__AVX__)
constexpr int kLanes = 4;
#else
constexpr int kLanes = 2;
#endif
typedef double LaneS __attribute__((vector_size(8 * kLanes)));        // a scalar per pair
typedef std::int64_t LaneB __attribute__((vector_size(8 * kLanes)));  // a mask per pair

struct LaneV {  // a vector per pair
  LaneS x, y, z;
};
inline LaneV operator+(const LaneV& a, const LaneV& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline LaneV operator-(const LaneV& a, const LaneV& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline LaneV operator*(double s, const LaneV& a) { return {s * a.x, s * a.y, s * a.z}; }
inline LaneV operator/(const LaneV& a, double s) { return {a.x / s, a.y / s, a.z / s}; }

template <class V> struct LaneTypes;
template <> struct LaneTypes<Vec3> { using S = double; using B = bool; };
template <> struct LaneTypes<LaneV> { using S = LaneS; using B = LaneB; };
template <> struct LaneTypes<double> { using S = double; using B = bool; };  // for laws of
template <> struct LaneTypes<LaneS> { using S = LaneS; using B = LaneB; };   // scalars only
template <class V> using ScalarOf = typename LaneTypes<V>::S;
template <class V> using MaskOf = typename LaneTypes<V>::B;

template <class T> T zero();
template <> inline double zero<double>() { return 0.0; }
template <> inline Vec3 zero<Vec3>() { return Vec3::Zero(); }
template <> inline LaneS zero<LaneS>() { return LaneS{}; }
template <> inline LaneV zero<LaneV>() { return LaneV{}; }

inline double sqrt(double x) { return std::sqrt(x); }
inline LaneS sqrt(const LaneS& x) {
  LaneS r;
  for (int l = 0; l < kLanes; ++l) r[l] = std::sqrt(x[l]);  // one vsqrtpd (-fno-math-errno)
  return r;
}

inline double dot(const Vec3& a, const Vec3& b) { return a.x() * b.x() + a.y() * b.y() + a.z() * b.z(); }
inline LaneS dot(const LaneV& a, const LaneV& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return Vec3(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
              a.x() * b.y() - a.y() * b.x());
}
inline LaneV cross(const LaneV& a, const LaneV& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// s v and v / s with a scalar per pair
inline Vec3 scale(double s, const Vec3& v) { return s * v; }
inline LaneV scale(const LaneS& s, const LaneV& v) { return {s * v.x, s * v.y, s * v.z}; }
inline Vec3 divide(const Vec3& v, double s) { return v / s; }
inline LaneV divide(const LaneV& v, const LaneS& s) { return {v.x / s, v.y / s, v.z / s}; }

inline double select(bool m, double a, double b) { return m ? a : b; }
inline Vec3 select(bool m, const Vec3& a, const Vec3& b) { return m ? a : b; }
inline LaneS select(const LaneB& m, const LaneS& a, const LaneS& b) { return m ? a : b; }
inline LaneV select(const LaneB& m, const LaneV& a, const LaneV& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

// whether a mask holds for every pair, for any pair (a law may skip work no pair needs)
inline bool all(bool m) { return m; }
inline bool any(bool m) { return m; }
inline bool all(const LaneB& m) {
  std::int64_t a = -1;
  for (int l = 0; l < kLanes; ++l) a &= m[l];
  return a != 0;
}
inline bool any(const LaneB& m) {
  std::int64_t a = 0;
  for (int l = 0; l < kLanes; ++l) a |= m[l];
  return a != 0;
}

// v / |v|, and v itself where |v| = 0 (as Eigen's normalized())
inline Vec3 normalized(const Vec3& v) { return v.normalized(); }
inline LaneV normalized(const LaneV& v) {
  const LaneS l2 = dot(v, v);
  const LaneB positive = l2 > 0.0;
  return select(positive, divide(v, sqrt(l2)), v);
}

// one pair's vector in and out of its lane
inline void set_lane(LaneV& v, int l, const Vec3& a) { v.x[l] = a.x(), v.y[l] = a.y(), v.z[l] = a.z(); }
inline Vec3 lane(const LaneV& v, int l) { return Vec3(v.x[l], v.y[l], v.z[l]); }

// Memory to lanes and back, for the step loop. Only data moves, so the values are bitwise
// those of set_lane()/lane().
// kLanes consecutive scalars x[0 .. kLanes), and back: one register load or store
inline LaneS load_lanes(const double* x) {
  LaneS r;
  std::memcpy(&r, x, sizeof r);
  return r;
}
inline void store_lanes(double* x, const LaneS& a) { std::memcpy(x, &a, sizeof a); }

// kLanes vectors held by component (the x of all lanes, then y, then z: 3 kLanes doubles),
// and back: three register loads or stores, no shuffles
inline LaneV load_components(const double* c) {
  return {load_lanes(c), load_lanes(c + kLanes), load_lanes(c + 2 * kLanes)};
}
inline void store_components(double* c, const LaneV& v) {
  store_lanes(c, v.x);
  store_lanes(c + kLanes, v.y);
  store_lanes(c + 2 * kLanes, v.z);
}

// kLanes consecutive vectors v[0 .. kLanes) (3 kLanes doubles), and back: three register loads
// or stores and a transpose by shuffles. Double k of the array is component k % 3 of lane k / 3.
namespace detail {
// The shuffle masks of the transposes, as constant tables. Transpose: component c gathers from
// registers 0 and 1 (`first`), then fills in from 2. Inverse: register k of the array gathers
// from x and y, then fills in from z.
struct TransposeMasks {
  int to_lanes[3][2][kLanes], to_memory[3][2][kLanes];
  constexpr TransposeMasks() : to_lanes{}, to_memory{} {
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < kLanes; ++l) {
        const int at = 3 * l + c;
        to_lanes[c][0][l] = at < 2 * kLanes ? at : 0;
        to_lanes[c][1][l] = at < 2 * kLanes ? l : at - kLanes;
      }
    for (int k = 0; k < 3; ++k)
      for (int o = 0; o < kLanes; ++o) {
        const int at = k * kLanes + o, l = at / 3, c = at % 3;
        to_memory[k][0][o] = c == 0 ? l : c == 1 ? kLanes + l : 0;
        to_memory[k][1][o] = c == 2 ? kLanes + l : o;
      }
  }
};
inline constexpr TransposeMasks kTranspose{};
// The butterfly's masks (store_records): stage s swaps the off-diagonal blocks of size 2^s
struct ButterflyMasks {
  int low[3][kLanes], high[3][kLanes];
  constexpr ButterflyMasks() : low{}, high{} {
    for (int s = 0; (1 << s) < kLanes; ++s)
      for (int c = 0; c < kLanes; ++c) {
        const int h = 1 << s;
        low[s][c] = (c & h) ? kLanes + c - h : c;
        high[s][c] = (c & h) ? kLanes + c : c + h;
      }
  }
};
inline constexpr ButterflyMasks kButterfly{};
// The rows of those tables as types, so that a shuffle's indices are constants of its call
// (__builtin_shufflevector): the compiler then picks the target's own instructions for them (an
// unpack, a blend, a lane permute) where a mask in a register would be a general permute, which
// AVX2 and SSE2 lack for doubles and build from several instructions.
template <int c, int part> struct ToLanes { static constexpr int at(int l) { return kTranspose.to_lanes[c][part][l]; } };
template <int k, int part> struct ToMemory { static constexpr int at(int l) { return kTranspose.to_memory[k][part][l]; } };
template <int s> struct ButterflyLow { static constexpr int at(int l) { return kButterfly.low[s][l]; } };
template <int s> struct ButterflyHigh { static constexpr int at(int l) { return kButterfly.high[s][l]; } };
// lane l of the result: lane Row::at(l) of (a, b), a's lanes first
template <class Row, std::size_t... L>
inline LaneS shuffle(const LaneS& a, const LaneS& b, std::index_sequence<L...>) {
  return __builtin_shufflevector(a, b, Row::at(L)...);
}
template <class Row>
inline LaneS shuffle(const LaneS& a, const LaneS& b) {
  return shuffle<Row>(a, b, std::make_index_sequence<kLanes>{});
}
template <int k>
inline LaneS component_in_lanes(const LaneS (&c)[3]) {
  return shuffle<ToLanes<k, 1>>(shuffle<ToLanes<k, 0>>(c[0], c[1]), c[2]);
}
template <int k>
inline LaneS register_in_memory(const LaneV& x) {
  return shuffle<ToMemory<k, 1>>(shuffle<ToMemory<k, 0>>(x.x, x.y), x.z);
}
// stage s of the butterfly on the eight rows of store_records
template <int s>
inline void butterfly_stage(LaneS (&row)[8]) {
  if constexpr ((1 << s) < kLanes) {
    constexpr int h = 1 << s;
    for (int a = 0; a < 8; ++a)
      if (!((a % kLanes) & h)) {
        const LaneS low = shuffle<ButterflyLow<s>>(row[a], row[a + h]);
        row[a + h] = shuffle<ButterflyHigh<s>>(row[a], row[a + h]);
        row[a] = low;
      }
  }
}
}  // namespace detail

// kLanes vectors loaded as they lie in memory (load_components(v->data()): x, y, z, x, ... in
// three registers), in lanes
inline LaneV in_lanes(const LaneV& a) {
  const LaneS c[3] = {a.x, a.y, a.z};
  return {detail::component_in_lanes<0>(c), detail::component_in_lanes<1>(c), detail::component_in_lanes<2>(c)};
}
inline LaneV load_lanes(const Vec3* v) { return in_lanes(load_components(v->data())); }
inline void store_lanes(Vec3* v, const LaneV& x) {
  const LaneS a[3] = {detail::register_in_memory<0>(x), detail::register_in_memory<1>(x),
                      detail::register_in_memory<2>(x)};
  for (int k = 0; k < 3; ++k) store_lanes(v->data() + k * kLanes, a[k]);  // one register each
}

// The eight doubles of a PairForce (f_on_i, viscous, m_on_ij, friction), as 8 / kLanes registers of the
// target: one instruction per operation with 512-bit registers, two with 256, four with 128
// (a vector type wider than the registers would be split by the compiler through memory).
struct Record {
  static constexpr int parts = 8 / kLanes;
  LaneS part[parts];
  double operator[](int k) const { return part[k / kLanes][k % kLanes]; }
  Record& operator+=(const Record& a) {
    for (int k = 0; k < parts; ++k) part[k] += a.part[k];
    return *this;
  }
  friend Record operator*(const Record& a, const Record& b) {
    Record r;
    for (int k = 0; k < parts; ++k) r.part[k] = a.part[k] * b.part[k];
    return r;
  }
};
static_assert(sizeof(Record) == sizeof(PairForce), "a record is the eight doubles of a PairForce");
// register by register (one copy of the whole would go through the stack in smaller pieces,
// and each register read back from them waits for the stores: a store-forwarding stall)
inline Record record(const double* x) {
  Record a;
  for (int k = 0; k < Record::parts; ++k) a.part[k] = load_lanes(x + k * kLanes);
  return a;
}
inline Record record(const double (&x)[8]) { return record(&x[0]); }
inline Record load_record(const PairForce* r) { return record(reinterpret_cast<const double*>(r)); }
// The records out[idx[l]] of kLanes pairs from their force, moment and energy terms in lanes:
// a transpose of the eight rows (x y z viscous, x y z friction) in blocks of kLanes rows by
// butterfly shuffles, one store per kLanes doubles
inline void store_records(PairForce* out, const int* idx, const LaneV& f, const LaneS& viscous,
                          const LaneV& m, const LaneS& friction) {
  static_assert(kLanes <= 8, "three stages");
  LaneS row[8] = {f.x, f.y, f.z, viscous, m.x, m.y, m.z, friction};
  detail::butterfly_stage<0>(row);
  detail::butterfly_stage<1>(row);
  detail::butterfly_stage<2>(row);
  // row b kLanes + l: doubles b kLanes .. of the record of lane l
  for (int a = 0; a < 8; ++a)
    store_lanes(out[idx[a % kLanes]].f_on_i.data() + kLanes * (a / kLanes), row[a]);
}

// For a law that acts on each component alike, named by the vector type: one vector (V = Vec3)
// or kLanes of them as they lie in memory (V = LaneV), in and out, and such a value in lanes
template <class V> V load(const Vec3* v);
template <> inline Vec3 load<Vec3>(const Vec3* v) { return *v; }
template <> inline LaneV load<LaneV>(const Vec3* v) { return load_components(v->data()); }
inline void store(Vec3* v, const Vec3& x) { *v = x; }
inline void store(Vec3* v, const LaneV& x) { store_components(v->data(), x); }
inline const Vec3& in_lanes(const Vec3& v) { return v; }

// m = max(m, x) for each lane in order
inline void max_into(double& m, double x) { m = std::max(m, x); }
inline void max_into(double& m, const LaneS& x) {
  for (int l = 0; l < kLanes; ++l) m = std::max(m, x[l]);
}

// v[idx[l]] in lane l. With AVX-512: each vector's x y z as one masked 256-bit load (the
// fourth double is not read), two per 512-bit register, then x and y, and z, picked out by
// permutes: 8 loads and 11 shuffles per kLanes vectors, fewer instructions than GCC's own
// code (a load per double) and faster than AVX-512's gather instruction.
#if defined(__AVX512F__)
// GCC 12's headers pass an undefined vector to the masked builtins behind these intrinsics,
// which -Wuninitialized reports at the call site
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
inline LaneV gather_lanes(const Vec3* v, const int* idx) {
  static_assert(kLanes == 8, "one 512-bit register per component");
  const auto two = [&](int l) {  // vectors idx[l] and idx[l + 1]: x y z 0 x y z 0
    return _mm512_insertf64x4(
        _mm512_castpd256_pd512(_mm256_maskz_loadu_pd(0x7, v[idx[l]].data())),
        _mm256_maskz_loadu_pd(0x7, v[idx[l + 1]].data()), 1);
  };
  const __m512d p01 = two(0), p23 = two(2), p45 = two(4), p67 = two(6);
  const __m512i pick_xy = _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0);  // x0..x3 y0..y3
  const __m512i pick_z = _mm512_set_epi64(14, 10, 6, 2, 14, 10, 6, 2);  // z0..z3 twice
  const __m512d xy0 = _mm512_permutex2var_pd(p01, pick_xy, p23),
                xy4 = _mm512_permutex2var_pd(p45, pick_xy, p67),
                z0 = _mm512_permutex2var_pd(p01, pick_z, p23),
                z4 = _mm512_permutex2var_pd(p45, pick_z, p67);
  const __m512d x = _mm512_shuffle_f64x2(xy0, xy4, 0x44),  // low halves: x0..x3 x4..x7
      y = _mm512_shuffle_f64x2(xy0, xy4, 0xee),            // high halves
      z = _mm512_shuffle_f64x2(z0, z4, 0x44);
  LaneV r;
  std::memcpy(&r.x, &x, sizeof x);
  std::memcpy(&r.y, &y, sizeof y);
  std::memcpy(&r.z, &z, sizeof z);
  return r;
}
#pragma GCC diagnostic pop
#endif

// The lanes (f(0), f(1), ...) built in registers (element by element stores would be read back
// as a whole register, a store-to-load forwarding stall)
namespace detail {
template <class F, std::size_t... L>
inline LaneS lanes_of(F&& f, std::index_sequence<L...>) {
  return LaneS{f(static_cast<int>(L))...};
}
template <class F>
inline LaneS lanes_of(F&& f) {
  return lanes_of(f, std::make_index_sequence<kLanes>{});
}
template <class F, std::size_t... L>
inline LaneB mask_of(F&& f, std::index_sequence<L...>) {
  return LaneB{(f(static_cast<int>(L)) ? std::int64_t{-1} : std::int64_t{0})...};
}
}  // namespace detail
// the mask true in the lanes l where f(l) holds, built in registers as the lanes above
template <class F>
inline LaneB mask_of(F&& f) {
  return detail::mask_of(f, std::make_index_sequence<kLanes>{});
}
#if !defined(__AVX512F__)
inline LaneV gather_lanes(const Vec3* v, const int* idx) {
  return {detail::lanes_of([&](int l) { return v[idx[l]].x(); }),
          detail::lanes_of([&](int l) { return v[idx[l]].y(); }),
          detail::lanes_of([&](int l) { return v[idx[l]].z(); })};
}
#endif

// x[idx[l]] in lane l, and lanes back to x[idx[l]] or v[idx[l]]: the state of pairs taken in
// any order (step_kernel.cpp), a load or store per double or vector
inline LaneS gather_lanes(const double* x, const int* idx) {
  return detail::lanes_of([&](int l) { return x[idx[l]]; });
}
inline void scatter_lanes(double* x, const int* idx, const LaneS& a) {
  for (int l = 0; l < kLanes; ++l) x[idx[l]] = a[l];
}
inline void scatter_lanes(Vec3* v, const int* idx, const LaneV& a) {
  alignas(64) Vec3 row[kLanes];  // the transpose of store_lanes, then a copy per vector
  store_lanes(row, a);
  for (int l = 0; l < kLanes; ++l) v[idx[l]] = row[l];
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem

#pragma GCC diagnostic pop
