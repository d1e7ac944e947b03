// pair_law.hpp: one step of the Matsuda-Iwase interaction of a pair (eqs. 2-21), composed
// from the law headers. Pure: takes geometry, increments, parameters and history; returns
// the new history, the force on i, the moment (eq. 19), the work dissipated and whether the
// bond failed this step. The loop over pairs lives in simulation.cpp.
//
// Order within the step:
//   1. kinematics (2)-(5), rotational slip (6), history turned into the new tangent plane;
//   2. bonded: trial forces (7)-(11); if (12) holds the bond is lost and the pair is treated
//      as a contact in this same step, keeping its turned shear history;
//   3. contact: fn from the overlap, trial fs (11), Coulomb slip (13)-(14); no overlap means
//      no force, no damping, and the shear history is cleared;
//   4. viscous terms (15)-(17), (20) while interacting; moment r0 n x (total shear) (19), (21).
#pragma once
#include "bond_law.hpp"
#include "friction_law.hpp"
#include "pair_kinematics.hpp"
#include "shear_history.hpp"
#include "viscous_law.hpp"

namespace rockdem {

// Elastic energy held by a pair's springs, J (the ledger's "stored" term).
inline double elastic_energy(double fn, const Vec3& fs, const PairConstants& m) {
  return 0.5 * fn * fn / m.kn + 0.5 * fs.squaredNorm() / m.ks;
}

struct PairStep {
  PairState state;
  double fn;          // N, compression positive
  Vec3 fs;            // N, elastic shear force on i (history)
  Vec3 f_on_i;        // elastic + viscous force on i, N (j gets -f_on_i)
  Vec3 moment;        // on i and on j, N m (eq. 19)
  double viscous;     // work dissipated by the dampers this step, J
  double friction;    // work dissipated by Coulomb slip this step, J
  double released;    // elastic energy lost when the bond failed this step, J
  bool broke;
  double break_fn, break_fs;  // trial forces that met eq. (12), N
};

[[gnu::always_inline]] inline PairStep pair_law(const Vec3& d, const Vec3& d_prev, const Vec3& dphi_i,
                         const Vec3& dphi_j, PairState state, double cohesion, double fn_prev,
                         const Vec3& fs_prev, const PairConstants& m, RotationSlip reading,
                         double dt) {
  const PairKinematics k = pair_kinematics(d, d_prev);
  PairStep out{state, 0.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0, 0.0, 0.0, false, 0.0, 0.0};
  const Vec3 fs_turned =
      rotate_shear_history(fs_prev, k.n_prev, k.n, 0.5 * (dphi_i + dphi_j).dot(k.n));

  Vec3 ds_rot = rotational_slip(reading, state == PairState::bonded, dphi_i, dphi_j, k.n, m.r0);
  if (state == PairState::bonded) {
    const ElasticForces e = elastic_increment(fn_prev, fs_turned, k.dn, k.ds, ds_rot, m);
    if (!bond_fails(e.fn, e.fs, cohesion, m.mu)) {
      out.fn = e.fn;
      out.fs = e.fs;
    } else {
      out.state = PairState::broken;
      out.broke = true;
      out.break_fn = e.fn;
      out.break_fs = e.fs.norm();
      out.released = elastic_energy(e.fn, e.fs, m);
      ds_rot = rotational_slip(reading, false, dphi_i, dphi_j, k.n, m.r0);
    }
  }
  if (out.state != PairState::bonded) {
    const double overlap = 2.0 * m.r0 - k.dist;
    if (overlap <= 0.0) return out;  // apart: no force, history cleared
    out.fn = contact_normal_force(m.kn, overlap);
    const Vec3 trial = fs_turned + m.ks * k.ds + m.ks_rot * ds_rot;    // eq. (11)
    const Slip s = coulomb_slip(trial, out.fn, m.mu, m.ks);          // eqs. (13)-(14)
    if (out.broke) out.released -= elastic_energy(out.fn, trial, m);
    out.fs = s.fs;
    out.friction = s.dissipated;
  }
  const ViscousForces v = viscous_forces(k.dn, k.ds, ds_rot, k.n, m, dt);
  const Vec3 shear = out.fs + v.shear;
  out.f_on_i = -out.fn * k.n + v.normal + shear;        // eq. (18) and the viscous force (20)
  out.moment = m.r0 * k.n.cross(shear);                 // eqs. (19), (21)
  out.viscous = v.normal.dot(k.dn * k.n) + v.shear.dot(k.ds + ds_rot);
  return out;
}

}  // namespace rockdem
