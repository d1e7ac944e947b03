// shear_history.hpp: keeps the accumulated shear force in the current tangent plane.
//
// The paper accumulates f_s (eq. 11) without saying in which frame. Adding increments to a
// vector that stays fixed in space while the pair turns would leave a normal component in
// f_s and make forces depend on rigid rotations. Before each increment the stored f_s is
// therefore turned with the pair, by two rotations:
//   1. the smallest rotation taking n' = d'/|d'| to n = d/|d|, exact (Rodrigues, axis n' x n;
//      magnitude kept to round-off);
//   2. a twist about n by the mean spin of the two elements, t = (dphi_i + dphi_j).n / 2,
//      to second order, f (1 - t^2/2) + t n x f: the angle is right to O(t^3) and the
//      magnitude to O(t^4) (t ~ 1e-6 rad per step here), with no trigonometric call.
// Any residual normal component from round-off is removed. (YADE's ScGeom does the same to
// first order.) One pair (V = Vec3) or kLanes pairs (V = LaneV), lanes.hpp.
#pragma once
#include "rockdem/kernel/lanes.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

template <class V>
V rotate_shear_history(const V& fs, const V& n_prev, const V& n, const ScalarOf<V>& twist) {
  using S = ScalarOf<V>;
  const V axis = cross(n_prev, n);
  const S cosa = dot(n_prev, n);
  // Rodrigues for unit vectors a -> b: R x = cos x + (a x b) x x + (a x b)((a x b).x)/(1 + cos)
  const S w = dot(axis, fs) / (1.0 + cosa);
  const V f = scale(cosa, fs) + cross(axis, fs) + scale(w, axis);
  const S h = 1.0 - 0.5 * twist * twist;
  const V g = scale(h, f) + scale(twist, cross(n, f));
  return g - scale(dot(g, n), n);
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
