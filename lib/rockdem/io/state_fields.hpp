// state_fields.hpp: the arrays and values of a run's state in one order, for what writes or
// reads them whole: the checkpoint (checkpoint.cpp) and a process's part sent to it
// (distributed_run.cpp). `io.pod(x)` takes a value, `io.vec(v)` an array, `io.set(v)` an array
// of indices whose order the writer may choose (a checkpoint writes it ascending, so that it
// does not depend on how the pairs were scheduled): the same calls write and read.
#pragma once
#include "rockdem/kernel/case_config.hpp"
#include "rockdem/kernel/state.hpp"

namespace rockdem {

template <class IO, class Sim>
void state_fields(IO& io, Sim& s) {
  io.pod(s.step);
  io.pod(s.schedule.searches);
  io.pod(s.schedule.skin);
  for (auto& w : s.walls) io.pod(w);
  io.vec(s.el.u);
  io.vec(s.el.u_prev);
  io.vec(s.el.v);
  io.vec(s.el.phi);
  io.vec(s.el.phi_prev);
  io.vec(s.el.omega);
  io.vec(s.el.wall_work);
  io.vec(s.el.viscous);
  io.vec(s.el.friction);
  io.vec(s.el.released);
  io.vec(s.schedule.u_at_search);
  for (auto& c : s.wall_contacts) {
    io.vec(c.fs);
    io.vec(c.fn);
    io.vec(c.f);
  }
  io.vec(s.pairs.i);
  io.vec(s.pairs.j);
  io.vec(s.pairs.state);
  io.vec(s.pairs.cohesion);
  io.vec(s.pairs.fn);
  io.vec(s.pairs.fs);
  if (s.cfg.model.rotation_constraint == RotationConstraint::bond_moment) {  // else all zero
    io.vec(s.pairs.bend);
    io.vec(s.pairs.twist);
  }
  io.set(s.schedule.eval_pair);
}

// After reading: the bond moments that state_fields did not store (every other reading) are
// zero, and this step's moments are written by the step before it reads them.
template <class Sim>
void zero_moments_not_stored(Sim& s) {
  if (s.cfg.model.rotation_constraint != RotationConstraint::bond_moment) {
    s.pairs.bend.assign(s.pairs.size(), Vec3::Zero());
    s.pairs.twist.assign(s.pairs.size(), 0.0);
  }
  s.pairs.bond_moment.assign(s.pairs.size(), Vec3::Zero());
}

}  // namespace rockdem
