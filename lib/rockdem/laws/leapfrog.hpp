// leapfrog.hpp: the time integration of eq. (1) (MODEL.md, "time integration").
//
//   v(t + dt/2)     = v(t - dt/2)     + dt F(t) / m0        translation
//   omega(t + dt/2) = omega(t - dt/2) + dt M(t) / I0        rotation
//   u(t + dt)   = u(t)   + dt v(t + dt/2),   u_prev   <- u(t)
//   phi(t + dt) = phi(t) + dt omega(t + dt/2), phi_prev <- phi(t)
// From the force and moment gathered in E.force and E.moment. Run on one element (V = Vec3)
// or on kLanes consecutive elements at once (V = LaneV), with the same operations in the same
// order, so an element's new state is bitwise the same either way. The update treats every
// component alike, so on kLanes elements it runs on the doubles as they lie in memory (no
// transposes, lanes.hpp); only the displacement's length takes each element's x, y, z into
// one lane. The finiteness check sums squares across components: a NaN or inf anywhere
// makes its lane's sum NaN either way.
#pragma once
#include "rockdem/kernel/lanes.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {  // lanes.hpp

struct LeapfrogCheck {
  bool non_finite = false;  // a position, force or moment is inf or NaN
  double moved2 = 0.0;      // largest squared displacement since the last contact search, m^2
};

template <class V>
void leapfrog(Elements& E, const Array<Vec3>& u_at_search, long e, double dt_over_m0,
              double dt_over_I0, double dt, LeapfrogCheck& check) {
  using S = ScalarOf<V>;
  const V F = load<V>(&E.force[e]), M = load<V>(&E.moment[e]);
  const V v = load<V>(&E.v[e]) + dt_over_m0 * F;
  const V omega = load<V>(&E.omega[e]) + dt_over_I0 * M;
  const V u = load<V>(&E.u[e]), phi = load<V>(&E.phi[e]);
  const V u_new = u + dt * v;
  store(&E.v[e], v);
  store(&E.omega[e], omega);
  store(&E.u_prev[e], u);
  store(&E.u[e], u_new);
  store(&E.phi_prev[e], phi);
  store(&E.phi[e], V(phi + dt * omega));
  // x - x is 0 where x is finite and NaN where it is not
  const V a = u_new - u_new, b = F - F, c = M - M;
  if (!all(S(dot(a, a) + dot(b, b) + dot(c, c)) == 0.0)) check.non_finite = true;
  const V off = in_lanes(V(u_new - load<V>(&u_at_search[e])));
  max_into(check.moved2, dot(off, off));
}

}  // inline namespace ROCKDEM_KERNEL_NS
}  // namespace rockdem
