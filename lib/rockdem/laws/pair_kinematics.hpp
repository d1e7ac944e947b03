// pair_kinematics.hpp: relative displacement increments of a pair, eqs. (2)-(6).
//
//   d'  = u_j(t - dt) - u_i(t - dt)                       (4)
//   d   = u_j(t) - u_i(t)                                 (5)
//   dn  = |d| - d'.d/|d|   (scalar of eq. 2, > 0 when the pair separates)
//   ds  = d - d' - dn n    (3), n = d/|d|
//   dtheta = dphi_j - dphi_i                              (6)
// The rotational part of the shear slip (how eqs. 6, 9 and 11 are read) is rotational_slip().
// Written for one pair (V = Vec3) or kLanes pairs (V = LaneV), lanes.hpp.
#pragma once
#include "rockdem/model/case_config.hpp"
#include "rockdem/kernel/lanes.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

template <class V>
struct PairKinematics {
  V n;                 // unit normal from i to j at t
  V n_prev;            // unit normal at t - dt
  ScalarOf<V> dist;    // |d|, m
  ScalarOf<V> dn;      // normal increment (eq. 2), m, positive = separating
  V ds;                // translational shear increment (eq. 3), m, motion of j relative to i
};

template <class V>
PairKinematics<V> pair_kinematics(const V& d, const V& d_prev) {
  PairKinematics<V> k;
  k.dist = sqrt(dot(d, d));
  k.n = divide(d, k.dist);
  k.n_prev = normalized(d_prev);
  k.dn = k.dist - dot(d_prev, k.n);   // eq. (2)
  k.ds = d - d_prev - scale(k.dn, k.n);  // eq. (3)
  return k;
}

// Shear slip of j relative to i caused by rotations during dt (MODEL.md, eqs. 6, 9, 11).
//   contact_point:     -r0 (dphi_i + dphi_j) x n   (the contact point of each sphere moves)
//   unbonded_only:     as contact_point for contacts, zero for bonds ("connected: no rotation")
//   relative_rotation: -r0 (dphi_j - dphi_i) x n = -r0 dtheta x n (eq. 6), zero for bonds
// `bonded` is one flag for all lanes: the pair law asks for both slips, as a bond and as a
// contact, and selects per lane.
template <class V>
V rotational_slip(RotationSlip reading, bool bonded, const V& dphi_i, const V& dphi_j,
                  const V& n, double r0) {
  if (bonded && reading != RotationSlip::contact_point) return zero<V>();
  const V turn = reading == RotationSlip::relative_rotation ? V(dphi_j - dphi_i) : V(dphi_i + dphi_j);
  return -r0 * cross(turn, n);  // eq. (6) under relative_rotation
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
