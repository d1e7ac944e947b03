// viscous_law.hpp: linear viscous forces of an interacting pair, eqs. (15)-(17), (20)-(21).
//
//   a_n = 2 hn sqrt(m0 kn)            (15)
//   a_s = 2 hs sqrt(m0 ks)            (16)
//   b   = 2 hr sqrt(m0 r0 kr / 2)     (17)
//   force on i:  (a_n dn n + a_s ds + b dtheta) / dt     (20), with b dtheta read as
//                (b / r0) * rotational slip (a force; with kr = 2 r0 ks, b / r0 = a_s when hr = hs)
//   moment:      r0 n x (viscous shear force)             (21), i.e. eq. (19) applied to it
// The increments are those of the last step, so the damping uses the backward-difference
// velocity (u(t) - u(t - dt)) / dt and stays explicit (MODEL.md, "time integration").
// Acts only while the pair interacts (intact bond, or overlapping contact).
// One pair (V = Vec3) or kLanes pairs (V = LaneV), lanes.hpp.
#pragma once
#include "rockdem/model/case_config.hpp"
#include "rockdem/kernel/lanes.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

template <class V>
struct ViscousForces {
  V normal;  // on i, N
  V shear;   // on i, N
};

template <class V>
ViscousForces<V> viscous_forces(const ScalarOf<V>& dn, const V& ds, const V& ds_rot, const V& n,
                                const PairConstants& pc, double dt) {
  using S = ScalarOf<V>;
  return {scale(S(pc.an * dn / dt), n),                          // eqs. (15), (20)
          (pc.as * ds + pc.b_over_r0 * ds_rot) / dt};             // eqs. (16), (17), (20)
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
