// bond_law.hpp: incremental elastic forces of a pair and Mohr-Coulomb failure, eqs. (7)-(12).
//
//   dfn = kn dn                     (7)  (scalar, compression positive: fn decreases when dn > 0)
//   dfs = ks ds                     (8)
//   dfr = kr dtheta                 (9)  enters as (kr / 2 r0) * rotational slip, MODEL.md
//   fn(t) = fn(t - dt) + dfn        (10)
//   fs(t) = fs(t - dt) + dfs + dfr/r0   (11), fs(t - dt) first turned into the tangent plane
//   a bond fails when |fs| >= c + mu fn  (12), and never heals.
// Sign convention: fn > 0 in compression (as the paper); fs is the shear force on i from j.
#pragma once
#include "case_config.hpp"
#include "state.hpp"

namespace rockdem {

struct ElasticForces {
  double fn;  // N, compression positive
  Vec3 fs;    // N, on i from j
};

inline ElasticForces elastic_increment(double fn_prev, const Vec3& fs_turned, double dn,
                                       const Vec3& ds, const Vec3& ds_rot, const PairConstants& m) {
  return {fn_prev - m.kn * dn,                               // eqs. (7), (10)
          fs_turned + m.ks * ds + m.ks_rot * ds_rot};        // eqs. (8), (9), (11)
}

inline bool bond_fails(double fn, const Vec3& fs, double c, double mu) {
  const double limit = c + mu * fn;  // eq. (12): |fs| >= limit, compared squared (no sqrt)
  return limit <= 0.0 || fs.squaredNorm() >= limit * limit;
}

}  // namespace rockdem
