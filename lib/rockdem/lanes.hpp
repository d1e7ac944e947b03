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
#include <cmath>
#include <cstdint>

#include "state.hpp"

// Only the files built with ROCKDEM_LANE_FLAGS (simulation.cpp and its lane test, CMake) use
// the lane types, so all of them agree on kLanes; the other files see
// these declarations, and GCC's note that a 64-byte vector is passed differently without
// AVX-512 (-Wpsabi) concerns functions they never call.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace rockdem {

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

}  // namespace rockdem

#pragma GCC diagnostic pop
