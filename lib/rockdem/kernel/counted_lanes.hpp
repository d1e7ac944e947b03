// counted_lanes.hpp: the law headers' arithmetic (lanes.hpp) on one pair whose every
// floating-point operation is counted, by kind. The laws are templates over their vector
// type, so the same source that the step kernel runs on kLanes pairs runs here on CountedV:
// the counts are the operations the law writes per pair, which `rockdem bench` sets against
// the machine's measured rates (its roofline line). Values are those of V = Vec3, bitwise
// (tests/unit/test_counted_lanes.cpp). A compiler may merge a repeated subexpression (e.g.
// limit * limit twice in coulomb_slip), so the step may execute slightly fewer.
#pragma once
#include <algorithm>
#include <cmath>

#include "rockdem/kernel/lanes.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {

// operations per kind; an add is + or -, a compare any of < <= > >= (negation is not counted:
// it flips a sign bit)
struct OperationCount {
  long add = 0, mul = 0, div = 0, sqrt = 0, compare = 0;
  long arithmetic() const { return add + mul + div + sqrt; }
};
// the operations counted between two readings of the counter
inline OperationCount operator-(const OperationCount& now, const OperationCount& before) {
  return {now.add - before.add, now.mul - before.mul, now.div - before.div, now.sqrt - before.sqrt,
          now.compare - before.compare};
}
// the counter the operations below add to (one per thread)
inline OperationCount& operation_count() {
  thread_local OperationCount c;
  return c;
}

struct Counted {
  double v = 0.0;
  Counted() = default;
  Counted(double x) : v(x) {}  // implicit: a constant of a law mixes in as it does with double
};
inline Counted operator+(Counted a, Counted b) { return ++operation_count().add, Counted(a.v + b.v); }
inline Counted operator-(Counted a, Counted b) { return ++operation_count().add, Counted(a.v - b.v); }
inline Counted operator*(Counted a, Counted b) { return ++operation_count().mul, Counted(a.v * b.v); }
inline Counted operator/(Counted a, Counted b) { return ++operation_count().div, Counted(a.v / b.v); }
inline Counted operator-(Counted a) { return Counted(-a.v); }
inline bool operator<(Counted a, Counted b) { return ++operation_count().compare, a.v < b.v; }
inline bool operator<=(Counted a, Counted b) { return ++operation_count().compare, a.v <= b.v; }
inline bool operator>(Counted a, Counted b) { return ++operation_count().compare, a.v > b.v; }
inline bool operator>=(Counted a, Counted b) { return ++operation_count().compare, a.v >= b.v; }
inline bool operator==(Counted a, Counted b) { return ++operation_count().compare, a.v == b.v; }
inline Counted sqrt(Counted a) { return ++operation_count().sqrt, Counted(std::sqrt(a.v)); }

struct CountedV {  // a vector of one pair
  Counted x, y, z;
};
inline CountedV operator+(const CountedV& a, const CountedV& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline CountedV operator-(const CountedV& a, const CountedV& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline CountedV operator*(double s, const CountedV& a) { return {s * a.x, s * a.y, s * a.z}; }
inline CountedV operator/(const CountedV& a, double s) { return {a.x / s, a.y / s, a.z / s}; }

template <> struct LaneTypes<CountedV> { using S = Counted; using B = bool; };
template <> struct LaneTypes<Counted> { using S = Counted; using B = bool; };
template <> inline Counted zero<Counted>() { return Counted(0.0); }
template <> inline CountedV zero<CountedV>() { return {}; }

// as lanes.hpp's, operation for operation
inline Counted dot(const CountedV& a, const CountedV& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline CountedV cross(const CountedV& a, const CountedV& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline CountedV scale(Counted s, const CountedV& v) { return {s * v.x, s * v.y, s * v.z}; }
inline CountedV divide(const CountedV& v, Counted s) { return {v.x / s, v.y / s, v.z / s}; }
inline Counted select(bool m, Counted a, Counted b) { return m ? a : b; }
inline CountedV select(bool m, const CountedV& a, const CountedV& b) { return m ? a : b; }
inline CountedV normalized(const CountedV& v) {
  const Counted l2 = dot(v, v);
  const bool positive = l2 > 0.0;
  return select(positive, divide(v, sqrt(l2)), v);
}

// the integration's loads and stores (leapfrog.hpp); max_into counts as a compare
template <> inline CountedV load<CountedV>(const Vec3* v) { return {v->x(), v->y(), v->z()}; }
inline void store(Vec3* v, const CountedV& x) { *v = Vec3(x.x.v, x.y.v, x.z.v); }
inline const CountedV& in_lanes(const CountedV& v) { return v; }
inline void max_into(double& m, Counted x) {
  ++operation_count().compare;
  m = std::max(m, x.v);
}

inline CountedV counted(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 value(const CountedV& v) { return Vec3(v.x.v, v.y.v, v.z.v); }

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
