// pair_law.hpp: one step of the Matsuda-Iwase interaction of a pair (eqs. 2-21), composed
// from the law headers. Pure: takes geometry, increments, parameters and history; returns
// the new history, the force on i, the moment (eq. 19), the work dissipated and whether the
// bond failed this step. The loop over pairs lives in step_kernel.cpp, which runs this law on
// kLanes pairs at once (V = LaneV, lanes.hpp); tests and verification run it on one pair.
//
// Order within the step:
//   1. kinematics (2)-(5), rotational slip (6), history turned into the new tangent plane;
//   2. bonded: trial forces (7)-(11); if (12) holds the bond is lost and the pair is treated
//      as a contact in this same step, keeping its turned shear history;
//   3. contact: fn from the overlap, trial fs (11), Coulomb slip (13)-(14); no overlap means
//      no force, no damping, and the shear history is cleared;
//   4. viscous terms (15)-(17), (20) while interacting; moment r0 n x (total shear) (19), (21).
// Each branch is a select() per pair (lanes.hpp): both sides are computed, each pair keeps its own.
// Work that no pair needs is skipped: everything when every pair is unbonded and apart (most
// broken bonds after fracture), branch 3 when every pair is an intact bond, the energy
// released when no bond broke.
#pragma once
#include "rockdem/laws/bond_law.hpp"
#include "rockdem/laws/friction_law.hpp"
#include "rockdem/laws/pair_kinematics.hpp"
#include "rockdem/laws/shear_history.hpp"
#include "rockdem/laws/viscous_law.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

// Elastic energy held by a pair's springs, J (the ledger's "stored" term).
template <class V>
ScalarOf<V> elastic_energy(const ScalarOf<V>& fn, const V& fs, const PairConstants& pc) {
  return 0.5 * fn * fn / pc.kn + 0.5 * dot(fs, fs) / pc.ks;
}

// The two elements' rotation increments of the step, phi(t) - phi(t - dt), rad.
template <class V>
struct PairSpins {
  V dphi_i, dphi_j;
};

// What a pair carries from t - dt: whether its bond is intact, its cohesion (eq. 12), N, and
// its stored forces, N (fn compression positive; fs in the tangent plane of n(t - dt)).
template <class V>
struct PairHistory {
  MaskOf<V> bonded;
  ScalarOf<V> cohesion, fn;
  V fs;
};

template <class V>
struct PairResult {
  using S = ScalarOf<V>;
  S fn;               // N, compression positive
  V fs;               // N, elastic shear force on i (history)
  V f_on_i;           // elastic + viscous force on i, N (j gets -f_on_i)
  V moment;           // on i and on j, N m (eq. 19)
  S viscous;          // work dissipated by the dampers this step, J
  S friction;         // work dissipated by Coulomb slip this step, J
  S released;         // elastic energy lost when the bond failed this step, J
  MaskOf<V> broke;    // the bond failed this step (eq. 12)
  S break_fn, break_fs;  // trial forces of a bond, N: those that met eq. (12) where it broke
                         // (break_fs is set only when some pair broke)
};

// 4. viscous terms (15)-(17), (20) and the force and moment (18), (19), (21) of the pairs
// that interact; `rot` is the rotational slip of each pair's branch.
template <class V>
void add_viscous_and_moment(PairResult<V>& out, const PairKinematics<V>& k, const V& rot,
                            const MaskOf<V>& interacting, const PairConstants& pc, double dt) {
  using S = ScalarOf<V>;
  const ViscousForces<V> v = viscous_forces(k.dn, k.ds, rot, k.n, pc, dt);
  const V shear = out.fs + v.shear;
  const V force = scale(S(-out.fn), k.n) + v.normal + shear;  // eq. (18), viscous force (20)
  const V moment = pc.r0 * cross(k.n, shear);                   // eqs. (19), (21)
  const V slip_total = k.ds + rot;
  const S work = dot(v.normal, V(scale(k.dn, k.n))) + dot(v.shear, slip_total);
  out.f_on_i = select(interacting, force, zero<V>());
  out.moment = select(interacting, moment, zero<V>());
  out.viscous = select(interacting, work, zero<S>());
}

// from the kinematics of the step (pair_kinematics(d, d'))
template <class V>
PairResult<V> pair_law(const PairKinematics<V>& k, const PairSpins<V>& spins,
                       const PairHistory<V>& history, const PairConstants& pc, RotationSlip reading,
                       double dt) {
  using S = ScalarOf<V>;
  using B = MaskOf<V>;
  const V &dphi_i = spins.dphi_i, &dphi_j = spins.dphi_j;
  const B& bonded = history.bonded;
  const S &cohesion = history.cohesion, &fn_prev = history.fn;
  const V& fs_prev = history.fs;
  const S overlap = 2.0 * pc.r0 - k.dist;
  const B touching = overlap > 0.0;
  PairResult<V> out;
  if (!any(bonded) && !any(touching)) {  // every pair unbonded and apart: no force, no history
    out.fn = out.friction = out.released = out.viscous = out.break_fn = out.break_fs = zero<S>();
    out.fs = out.f_on_i = out.moment = zero<V>();
    out.broke = bonded;  // none
    return out;
  }
  const V spin = dphi_i + dphi_j;
  const S twist = 0.5 * dot(spin, k.n);
  const V fs_turned = rotate_shear_history(fs_prev, k.n_prev, k.n, twist);
  const V rot_bond = rotational_slip(reading, true, dphi_i, dphi_j, k.n, pc.r0);

  // 2. an intact bond: eqs. (7)-(12)
  const ElasticForces<V> e = elastic_increment(fn_prev, fs_turned, k.dn, k.ds, rot_bond, pc);
  const B fails = bond_fails(e.fn, e.fs, cohesion, pc.mu);
  const B broke = bonded && fails;
  const B intact = bonded && !fails;
  out.broke = broke;
  out.break_fn = e.fn;
  out.friction = out.released = out.break_fs = zero<S>();
  if (all(intact)) {  // every pair an intact bond (the usual case): no pair takes branch 3
    out.fn = e.fn;
    out.fs = e.fs;
    add_viscous_and_moment(out, k, rot_bond, intact, pc, dt);
    return out;
  }
  // 3. a contact, or the bond that failed now: eqs. (10), (11), (13), (14)
  const V rot_contact = rotational_slip(reading, false, dphi_i, dphi_j, k.n, pc.r0);
  const S fn_contact = contact_normal_force(pc.kn, overlap);
  const V trial = fs_turned + pc.ks * k.ds + pc.ks_rot * rot_contact;  // eq. (11)
  const Slip<V> slip = coulomb_slip(trial, fn_contact, pc.mu, pc.ks);   // eqs. (13)-(14)
  const B sliding = !intact && touching;
  out.fn = select(intact, e.fn, select(touching, fn_contact, zero<S>()));
  out.fs = select(intact, e.fs, select(touching, slip.fs, zero<V>()));
  out.friction = select(sliding, slip.dissipated, zero<S>());
  if (any(broke)) {
    const S lost = elastic_energy(e.fn, e.fs, pc) -
                   select(touching, elastic_energy(fn_contact, trial, pc), zero<S>());
    out.released = select(broke, lost, zero<S>());
    out.break_fs = sqrt(dot(e.fs, e.fs));
  }
  add_viscous_and_moment(out, k, select(intact, rot_bond, rot_contact), intact || touching, pc, dt);
  return out;
}

// kLanes pairs from d and d' (eqs. 4-5)
inline PairResult<LaneV> pair_law(const LaneV& d, const LaneV& d_prev, const PairSpins<LaneV>& spins,
                                  const PairHistory<LaneV>& history, const PairConstants& pc,
                                  RotationSlip reading, double dt) {
  return pair_law(pair_kinematics(d, d_prev), spins, history, pc, reading, dt);
}

// One pair with its state (tests, verification): the law's result and the state after the
// step; break_fn and break_fs are 0 unless the bond broke.
struct PairStep : PairResult<Vec3> {
  PairState state;
};

// A single pair's history with its state (bonded, broken or contact) in place of the mask.
struct PairStateHistory {
  PairState state;
  double cohesion, fn;
  Vec3 fs;
};

inline PairStep pair_law(const Vec3& d, const Vec3& d_prev, const PairSpins<Vec3>& spins,
                         const PairStateHistory& h, const PairConstants& pc, RotationSlip reading,
                         double dt) {
  PairStep out{pair_law<Vec3>(pair_kinematics(d, d_prev), spins,
                              {h.state == PairState::bonded, h.cohesion, h.fn, h.fs}, pc, reading, dt),
               h.state};
  if (out.broke)
    out.state = PairState::broken;
  else
    out.break_fn = out.break_fs = 0.0;
  return out;
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
