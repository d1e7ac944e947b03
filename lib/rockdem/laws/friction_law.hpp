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
// One contact (V = Vec3) or kLanes contacts (V = LaneV), lanes.hpp.
#pragma once
#include "rockdem/kernel/lanes.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

template <class S>
S contact_normal_force(double kn, const S& overlap) {
  const MaskOf<S> pressed = overlap > 0.0;
  return select(pressed, S(kn * overlap), zero<S>());
}

template <class V>
struct Slip {
  V fs;
  ScalarOf<V> dissipated;  // J
};

template <class V>
Slip<V> coulomb_slip(const V& fs_trial, const ScalarOf<V>& fn, double mu, double ks) {
  using S = ScalarOf<V>;
  const S limit = mu * fn;
  const S f2 = dot(fs_trial, fs_trial);
  const MaskOf<V> sticks = f2 < limit * limit;  // eq. (13) not met
  const S f = sqrt(f2);
  const MaskOf<V> moving = f > 0.0;
  const V slid = select(moving, scale(S(limit / f), fs_trial), zero<V>());  // eq. (14)
  return {select(sticks, fs_trial, slid),
          select(sticks, zero<S>(), S((f2 - limit * limit) / (2.0 * ks)))};
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
