// shear_history.hpp: keeps the accumulated shear force in the current tangent plane.
//
// The paper accumulates f_s (eq. 11) without saying in which frame. Adding increments to a
// vector that stays fixed in space while the pair turns would leave a normal component in
// f_s and make forces depend on rigid rotations. Before each increment the stored f_s is
// therefore turned with the pair, by two exact rotations (magnitude kept to round-off):
//   1. the smallest rotation taking n' = d'/|d'| to n = d/|d|   (Rodrigues, axis n' x n);
//   2. a twist about n by the mean spin of the two elements, t = (dphi_i + dphi_j).n / 2,
//      to second order, f (1 - t^2/2) + t n x f: the angle is right to O(t^3) and the
//      magnitude to O(t^4) (t ~ 1e-6 rad per step here), with no trigonometric call.
// Any residual normal component from round-off is removed. (YADE's ScGeom does the same to
// first order.)
#pragma once
#include "state.hpp"

namespace rockdem {

inline Vec3 rotate_shear_history(const Vec3& fs, const Vec3& n_prev, const Vec3& n,
                                 double twist) {
  const Vec3 axis = n_prev.cross(n);
  const double cosa = n_prev.dot(n);
  // Rodrigues for unit vectors a -> b: R x = cos x + (a x b) x x + (a x b)((a x b).x)/(1 + cos)
  Vec3 f = cosa * fs + axis.cross(fs) + axis * (axis.dot(fs) / (1.0 + cosa));
  f = (1.0 - 0.5 * twist * twist) * f + twist * n.cross(f);
  return f - f.dot(n) * n;
}

}  // namespace rockdem
