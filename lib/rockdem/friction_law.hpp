// friction_law.hpp: frictional contact of unbonded elements, eqs. (13)-(14).
//
// A contact carries force only while the spheres overlap and never pulls:
//   fn = kn * max(0, 2 r0 - |d|)       (eq. 10 integrated from the instant of touching)
// The trial shear force from eq. (11) slips when |fs| >= mu fn (13) and is then scaled to
//   fs <- mu fn fs / |fs|              (14)
// The elastic energy lost in the slip, (|fs_trial|^2 - |fs|^2) / (2 ks), is the friction
// dissipation of the step: it closes the spring's own bookkeeping exactly, and exceeds what
// the elements lose by about ks |ds|^2 / 2 per sliding step, a first-order excess that
// vanishes with dt (verification/10 derives it).
#pragma once
#include "state.hpp"

namespace rockdem {

inline double contact_normal_force(double kn, double overlap) {
  return overlap > 0.0 ? kn * overlap : 0.0;
}

struct Slip {
  Vec3 fs;
  double dissipated;  // J
};

inline Slip coulomb_slip(const Vec3& fs_trial, double fn, double mu, double ks) {
  const double limit = mu * fn;
  const double f2 = fs_trial.squaredNorm();
  if (f2 < limit * limit) return {fs_trial, 0.0};  // sticks: eq. (13) not met
  const double f = std::sqrt(f2);
  const Vec3 fs = f > 0.0 ? Vec3(fs_trial * (limit / f)) : Vec3::Zero();  // eq. (14)
  return {fs, (f2 - limit * limit) / (2.0 * ks)};
}

}  // namespace rockdem
