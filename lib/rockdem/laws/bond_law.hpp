// bond_law.hpp: incremental elastic forces of a pair and Mohr-Coulomb failure, eqs. (7)-(12).
//
//   dfn = kn dn                     (7)  (scalar, compression positive: fn decreases when dn > 0)
//   dfs = ks ds                     (8)
//   dfr = kr dtheta                 (9)  enters as (kr / 2 r0) * rotational slip, MODEL.md
//   fn(t) = fn(t - dt) + dfn        (10)
//   fs(t) = fs(t - dt) + dfs + dfr/r0   (11), fs(t - dt) first turned into the tangent plane
//   a bond fails when |fs| >= c + mu fn  (12), and never heals.
// Sign convention: fn > 0 in compression (as the paper); fs is the shear force on i from j.
// One pair (V = Vec3) or kLanes pairs (V = LaneV), lanes.hpp.
#pragma once
#include "rockdem/model/case_config.hpp"
#include "rockdem/kernel/lanes.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

template <class V>
struct ElasticForces {
  ScalarOf<V> fn;  // N, compression positive
  V fs;            // N, on i from j
};

template <class V>
ElasticForces<V> elastic_increment(const ScalarOf<V>& fn_prev, const V& fs_turned,
                                   const ScalarOf<V>& dn, const V& ds, const V& ds_rot,
                                   const PairConstants& pc) {
  return {fn_prev - pc.kn * dn,                               // eqs. (7), (10)
          fs_turned + pc.ks * ds + pc.ks_rot * ds_rot};        // eqs. (8), (9), (11)
}

template <class V>
MaskOf<V> bond_fails(const ScalarOf<V>& fn, const V& fs, const ScalarOf<V>& c, double mu) {
  const ScalarOf<V> limit = c + mu * fn;  // eq. (12): |fs| >= limit, compared squared (no sqrt)
  return (limit <= 0.0) || (dot(fs, fs) >= limit * limit);
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
