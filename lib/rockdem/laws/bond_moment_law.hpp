// bond_moment_law.hpp: the moment of an intact bond against the relative rotation of its two
// elements (model.rotation_constraint = "bond_moment"; MODEL.md, "bond moment"), the parallel
// bond of Potyondy & Cundall (2004) with the paper's kr:
//
//   dtheta = dphi_j - dphi_i                               (6), split along n(t):
//   dtheta_t = (dtheta . n) n  (twisting),  dtheta_b = dtheta - dtheta_t  (bending)
//   Mb(t) = R Mb(t - dt) + k_bend dtheta_b,  Mt(t) = Mt(t - dt) + k_twist (dtheta . n)
//   moment on i: Mb + Mt n + (c_bend dtheta_b + c_twist dtheta_t) / dt;  on j: minus it
//   k_bend = kr r0 / 8, k_twist = kr r0 / 4,  c = 2 hr sqrt(I0 k)   (case_config.hpp)
// R turns the bending moment with the pair as the shear force is turned (shear_history.hpp);
// the twisting moment is a component along n and turns with it. A bond that fails (eq. 12)
// loses its moment in the same step (its energy is released); broken bonds and contacts carry
// none. One pair (V = Vec3) or kLanes pairs (V = LaneV), lanes.hpp.
#pragma once
#include "rockdem/laws/pair_kinematics.hpp"
#include "rockdem/laws/shear_history.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

// Elastic energy of a bond's moment, J
template <class V>
ScalarOf<V> moment_energy(const V& bend, const ScalarOf<V>& twist, const PairConstants& pc) {
  return 0.5 * dot(bend, bend) / pc.k_bend + 0.5 * twist * twist / pc.k_twist;
}

template <class V>
struct BondMoment {
  using S = ScalarOf<V>;
  V bend;      // bending moment on i, N m (history, in the tangent plane of n(t))
  S twist;     // twisting moment on i about n(t), N m (history)
  V on_i;      // elastic + damper moment on i this step, N m (j gets -on_i)
  S viscous;   // work its dampers dissipated this step, J
  S released;  // its elastic energy where the bond failed this step, J
};

// `intact`: the bond holds after this step; `broke`: it failed this step (eq. 12)
template <class V>
BondMoment<V> bond_moment(const PairKinematics<V>& k, const V& dphi_i, const V& dphi_j,
                          const V& bend_prev, const ScalarOf<V>& twist_prev,
                          const MaskOf<V>& intact, const MaskOf<V>& broke,
                          const PairConstants& pc, double dt) {
  using S = ScalarOf<V>;
  const V dtheta = dphi_j - dphi_i;  // eq. (6)
  const S dtwist = dot(dtheta, k.n);
  const V dbend = dtheta - scale(dtwist, k.n);
  const S spin_twist = 0.5 * dot(V(dphi_i + dphi_j), k.n);
  const V bend = rotate_shear_history(bend_prev, k.n_prev, k.n, spin_twist) + pc.k_bend * dbend;
  const S twist = twist_prev + pc.k_twist * dtwist;
  const V damper = (pc.c_bend * dbend + scale(S(pc.c_twist * dtwist), k.n)) / dt;
  BondMoment<V> out;
  out.bend = select(intact, bend, zero<V>());
  out.twist = select(intact, twist, zero<S>());
  out.on_i = select(intact, V(bend + scale(twist, k.n) + damper), zero<V>());
  out.viscous = select(intact, dot(damper, dtheta), zero<S>());
  out.released = select(broke, moment_energy(bend, twist, pc), zero<S>());
  return out;
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
