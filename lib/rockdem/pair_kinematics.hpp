// pair_kinematics.hpp: relative displacement increments of a pair, eqs. (2)-(6).
//
//   d'  = u_j(t - dt) - u_i(t - dt)                       (4)
//   d   = u_j(t) - u_i(t)                                 (5)
//   dn  = |d| - d'.d/|d|   (scalar of eq. 2, > 0 when the pair separates)
//   ds  = d - d' - dn n    (3), n = d/|d|
//   dtheta = dphi_j - dphi_i                              (6)
// The rotational part of the shear slip (how eqs. 6, 9 and 11 are read) is rotational_slip().
#pragma once
#include "case_config.hpp"
#include "state.hpp"

namespace rockdem {

struct PairKinematics {
  Vec3 n;        // unit normal from i to j at t
  Vec3 n_prev;   // unit normal at t - dt
  double dist;   // |d|, m
  double dn;     // normal increment (eq. 2), m, positive = separating
  Vec3 ds;       // translational shear increment (eq. 3), m, motion of j relative to i
};

inline PairKinematics pair_kinematics(const Vec3& d, const Vec3& d_prev) {
  PairKinematics k;
  k.dist = d.norm();
  k.n = d / k.dist;
  k.n_prev = d_prev.normalized();
  k.dn = k.dist - d_prev.dot(k.n);   // eq. (2)
  k.ds = d - d_prev - k.dn * k.n;    // eq. (3)
  return k;
}

// Shear slip of j relative to i caused by rotations during dt (MODEL.md, eqs. 6, 9, 11).
//   contact_point:     -r0 (dphi_i + dphi_j) x n   (the contact point of each sphere moves)
//   unbonded_only:     as contact_point for contacts, zero for bonds ("connected: no rotation")
//   relative_rotation: -r0 (dphi_j - dphi_i) x n = -r0 dtheta x n (eq. 6), zero for bonds
inline Vec3 rotational_slip(RotationSlip reading, bool bonded, const Vec3& dphi_i,
                            const Vec3& dphi_j, const Vec3& n, double r0) {
  switch (reading) {
    case RotationSlip::contact_point:
      return -r0 * (dphi_i + dphi_j).cross(n);
    case RotationSlip::unbonded_only:
      return bonded ? Vec3::Zero() : Vec3(-r0 * (dphi_i + dphi_j).cross(n));
    case RotationSlip::relative_rotation:
      return bonded ? Vec3::Zero() : Vec3(-r0 * (dphi_j - dphi_i).cross(n));  // eq. (6)
  }
  return Vec3::Zero();
}

}  // namespace rockdem
