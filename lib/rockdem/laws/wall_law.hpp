// wall_law.hpp: contact of an element with a rigid, frictional end wall (MODEL.md, "walls").
//
// The paper says only that the walls are frictional with the elements' mu. We treat the
// wall as a flat element: with e the unit normal from the sphere centre toward the wall,
//   overlap  = r0 - (z_w - z) e_z                        (positive when pressed)
//   fn       = kw overlap, kw = stiffness_factor * kn     (eq. 10 integrated from touching)
//   slip     = -(du + r0 dphi x e)_t   (the wall's own motion is along e only)
//   fs       = fs' + ksw slip, ksw = stiffness_factor * ks, Coulomb-limited by mu_w fn
//   viscous  = eqs. (15), (16) with kw, ksw; moment r0 e x (total shear), eq. (19)
// No overlap: no force and the shear history is cleared. The wall never pulls.
#pragma once
#include "rockdem/model/case_config.hpp"
#include "rockdem/laws/friction_law.hpp"
#include "rockdem/model/state.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

struct WallStep {
  double fn;
  Vec3 fs;
  Vec3 force;    // on the element, N
  Vec3 moment;   // on the element, N m
  double viscous;   // J this step
  double friction;  // J this step
};

// gap: distance from the element centre to the wall plane along e (> 0 while inside);
// dgap: its change over the step; du, dphi: the element's increments over the step.
[[gnu::always_inline]] inline WallStep wall_law(double gap, double dgap, const Vec3& e, const Vec3& du,
                         const Vec3& dphi, const Vec3& fs_prev, const WallConstants& w,
                         double dt) {
  WallStep out{0.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0, 0.0};
  const double overlap = w.r0 - gap;
  if (overlap <= 0.0) return out;
  Vec3 slip = -(du + w.r0 * dphi.cross(e));
  slip -= slip.dot(e) * e;
  out.fn = contact_normal_force(w.kw, overlap);
  const Slip<Vec3> s = coulomb_slip(Vec3(fs_prev + w.ksw * slip), out.fn, w.mu, w.ksw);
  out.fs = s.fs;
  // dgap > 0: the element moves away from the wall; the damper resists it (pulls toward it)
  const Vec3 visc_n = (w.an * dgap / dt) * e, visc_s = (w.as / dt) * slip;
  const Vec3 shear = out.fs + visc_s;
  out.force = -out.fn * e + visc_n + shear;
  out.moment = w.r0 * e.cross(shear);
  out.friction = s.dissipated;
  out.viscous = visc_n.dot(dgap * e) + visc_s.dot(slip);
  return out;
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
