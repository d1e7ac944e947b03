// pair_lanes.hpp: pair_law() for kLanes pairs at once, in plain arrays, for the step loop.
//
// pair_law() (pair_law.hpp) is the specification; this is its lane-wise transcription for the
// cases that make up almost every pair-step: an intact bond that does not fail this step, and
// an unbonded pair (broken bond or contact), touching or apart. Each line does the same
// floating-point operations in the same order as the law functions it cites, with selects in
// place of branches, so the compiler can run the lanes as SIMD and every result is bitwise
// equal to pair_law()'s (tests/unit/test_pair_lanes.cpp checks this on random pairs, every
// reading). A bond that fails this step (eq. 12) is not handled: its lane is marked
// `exact = 0` and the caller runs pair_law() for it, which also reports the break.
// All operations are IEEE; built with -ffp-contract=off so no FMA changes a rounding.
#pragma once
#include <cmath>
#include <cstdint>

#include "case_config.hpp"
#include "state.hpp"

namespace rockdem {

constexpr int kLanes = 8;

struct PairLanesIn {
  double d[3][kLanes];       // u_j - u_i at t, m
  double d_prev[3][kLanes];  // at t - dt, m
  double dphi_i[3][kLanes], dphi_j[3][kLanes];  // rotation increments over the step, rad
  double fn[kLanes];         // history, N
  double fs[3][kLanes];      // history, N
  double c[kLanes];          // cohesion, N
  std::int64_t bonded[kLanes];  // 1: intact bond (a 64-bit flag, as wide as the lanes)
};

struct PairLanesOut {
  double fn[kLanes], fs[3][kLanes], f_on_i[3][kLanes], moment[3][kLanes];
  double viscous[kLanes], friction[kLanes];
  std::int64_t exact[kLanes];  // 0: a bond that fails now; run pair_law() for this lane
};

inline void pair_lanes(const PairLanesIn& in, PairLanesOut& out, const PairConstants& m,
                       RotationSlip reading, double dt) {
  const bool rot_bonded = reading == RotationSlip::contact_point;  // bonds see rotations
  const double sgn_i = reading == RotationSlip::relative_rotation ? -1.0 : 1.0;
#pragma omp simd  // lanes are independent; no reduction, so no operation is reordered
  for (int l = 0; l < kLanes; ++l) {
    const double dx = in.d[0][l], dy = in.d[1][l], dz = in.d[2][l];
    const double px = in.d_prev[0][l], py = in.d_prev[1][l], pz = in.d_prev[2][l];
    // pair_kinematics(), eqs. (2)-(5)
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double nx = dx / dist, ny = dy / dist, nz = dz / dist;
    const double p2 = px * px + py * py + pz * pz;
    const double pl = std::sqrt(p2);
    const double qx0 = px / pl, qy0 = py / pl, qz0 = pz / pl;  // every lane divides, then
    const double qx = p2 > 0.0 ? qx0 : px, qy = p2 > 0.0 ? qy0 : py,  // selects: branch-free
                 qz = p2 > 0.0 ? qz0 : pz;  // n_prev (Eigen's normalized())
    const double dn = dist - (px * nx + py * ny + pz * nz);                          // eq. (2)
    const double sx = dx - px - dn * nx, sy = dy - py - dn * ny, sz = dz - pz - dn * nz;  // (3)
    // rotate_shear_history(fs, n_prev, n, 0.5 (dphi_i + dphi_j).n)
    const double ax_ = in.dphi_i[0][l] + in.dphi_j[0][l], ay_ = in.dphi_i[1][l] + in.dphi_j[1][l],
                 az_ = in.dphi_i[2][l] + in.dphi_j[2][l];
    const double twist = 0.5 * (ax_ * nx + ay_ * ny + az_ * nz);
    const double fx = in.fs[0][l], fy = in.fs[1][l], fz = in.fs[2][l];
    const double kx = qy * nz - qz * ny, ky = qz * nx - qx * nz, kz = qx * ny - qy * nx;  // axis
    const double cosa = qx * nx + qy * ny + qz * nz;
    const double w = (kx * fx + ky * fy + kz * fz) / (1.0 + cosa);
    const double gx = cosa * fx + (ky * fz - kz * fy) + kx * w;
    const double gy = cosa * fy + (kz * fx - kx * fz) + ky * w;
    const double gz = cosa * fz + (kx * fy - ky * fx) + kz * w;
    const double h = 1.0 - 0.5 * twist * twist;
    const double ex = h * gx + twist * (ny * gz - nz * gy);
    const double ey = h * gy + twist * (nz * gx - nx * gz);
    const double ez = h * gz + twist * (nx * gy - ny * gx);
    const double en = ex * nx + ey * ny + ez * nz;
    const double tx = ex - en * nx, ty = ey - en * ny, tz = ez - en * nz;  // fs turned
    // rotational_slip(): -r0 (s x n), s = dphi_i + dphi_j or dphi_j - dphi_i; zero for bonds
    // unless the reading is contact_point
    const bool bonded = in.bonded[l] != 0;
    const double bx = sgn_i * in.dphi_i[0][l] + in.dphi_j[0][l];
    const double by = sgn_i * in.dphi_i[1][l] + in.dphi_j[1][l];
    const double bz = sgn_i * in.dphi_i[2][l] + in.dphi_j[2][l];
    const bool rot = !bonded | rot_bonded;
    const double rx = rot ? -m.r0 * (by * nz - bz * ny) : 0.0;
    const double ry = rot ? -m.r0 * (bz * nx - bx * nz) : 0.0;
    const double rz = rot ? -m.r0 * (bx * ny - by * nx) : 0.0;
    // eq. (11) trial shear force, both branches
    const double ux = tx + m.ks * sx + m.ks_rot * rx, uy = ty + m.ks * sy + m.ks_rot * ry,
                 uz = tz + m.ks * sz + m.ks_rot * rz;
    // bonded: eqs. (7), (10), failure (12)
    const double bfn = in.fn[l] - m.kn * dn;
    const double limit_b = in.c[l] + m.mu * bfn;
    const bool fails = (limit_b <= 0.0) | (ux * ux + uy * uy + uz * uz >= limit_b * limit_b);
    // unbonded: overlap, coulomb_slip() (13)-(14)
    const double overlap = 2.0 * m.r0 - dist;
    const bool touching = overlap > 0.0;
    const double cfn = m.kn * overlap;
    const double limit_c = m.mu * cfn;
    const double f2 = ux * ux + uy * uy + uz * uz;
    const bool sticks = f2 < limit_c * limit_c;
    const double f = std::sqrt(f2);
    const double scale = limit_c / f;  // used only where f > 0
    const double cx = sticks ? ux : (f > 0.0 ? ux * scale : 0.0);
    const double cy = sticks ? uy : (f > 0.0 ? uy * scale : 0.0);
    const double cz = sticks ? uz : (f > 0.0 ? uz * scale : 0.0);
    const double cdis = sticks ? 0.0 : (f2 - limit_c * limit_c) / (2.0 * m.ks);
    // the pair's forces: interacting = bonded, or unbonded and touching
    const bool act = bonded | touching;
    const double fn = bonded ? bfn : (touching ? cfn : 0.0);
    const double ox = bonded ? ux : (touching ? cx : 0.0);
    const double oy = bonded ? uy : (touching ? cy : 0.0);
    const double oz = bonded ? uz : (touching ? cz : 0.0);
    // viscous_forces(), eqs. (15)-(17), (20); f_on_i (18), moment (19), (21)
    const double vn = m.an * dn / dt;
    const double vnx = vn * nx, vny = vn * ny, vnz = vn * nz;
    const double vsx = (m.as * sx + m.b_over_r0 * rx) / dt;
    const double vsy = (m.as * sy + m.b_over_r0 * ry) / dt;
    const double vsz = (m.as * sz + m.b_over_r0 * rz) / dt;
    const double hx = ox + vsx, hy = oy + vsy, hz = oz + vsz;  // total shear
    out.fn[l] = fn;
    out.fs[0][l] = ox;
    out.fs[1][l] = oy;
    out.fs[2][l] = oz;
    out.f_on_i[0][l] = act ? -fn * nx + vnx + hx : 0.0;
    out.f_on_i[1][l] = act ? -fn * ny + vny + hy : 0.0;
    out.f_on_i[2][l] = act ? -fn * nz + vnz + hz : 0.0;
    out.moment[0][l] = act ? m.r0 * (ny * hz - nz * hy) : 0.0;
    out.moment[1][l] = act ? m.r0 * (nz * hx - nx * hz) : 0.0;
    out.moment[2][l] = act ? m.r0 * (nx * hy - ny * hx) : 0.0;
    const double visc = (vnx * (dn * nx) + vny * (dn * ny) + vnz * (dn * nz)) +
                        (vsx * (sx + rx) + vsy * (sy + ry) + vsz * (sz + rz));
    out.viscous[l] = act ? visc : 0.0;
    out.friction[l] = !bonded & touching ? cdis : 0.0;
    out.exact[l] = !(bonded & fails);
  }
}

}  // namespace rockdem
