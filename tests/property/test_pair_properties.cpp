// Properties of the pair law over random valid pair states.
// A failure prints the shrunk PairCase; RC_PARAMS="seed=..." reproduces it (generators.hpp).
#include <rapidcheck/catch.h>

#include <limits>

#include "generators.hpp"
#include "rockdem/laws/pair_law.hpp"

using namespace rockdem;
using namespace rockdem::prop;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

PairStep run(const PairCase& p, RotationSlip reading) {
  return pair_law(p.d, p.d_prev, {p.dphi_i, p.dphi_j}, {p.state, p.cohesion, p.fn_prev, p.fs_prev},
                  p.m, reading, p.dt);
}

// Round-off scale of a force computed from this case: increments are differences of vectors
// of size |d|, so a force carries eps |d| times the stiffnesses (elastic, and viscous / dt),
// amplified by the few operations of the law (factor 1e3 is generous for ~50 flops), plus
// eps times the history it accumulates onto.
double force_roundoff(const PairCase& p) {
  const Material& m = p.m;
  const double k = m.kn + m.ks + m.ks_rot() + (m.an() + m.as() + m.b() / m.r0) / p.dt;
  return 1e3 * eps * (k * p.d.norm() + std::abs(p.fn_prev) + p.fs_prev.norm() + m.c);
}

bool near(const Vec3& a, const Vec3& b, double tol) { return (a - b).norm() <= tol; }

}  // namespace

// Action and reaction, eq. (19): the simulation applies f_on_i to i and -f_on_i to j; the
// moment is the same vector on both, r0 n x (shear part of the force on i), and it has no
// component along n. Checked on the law's output for every reading and parameter set.
TEST_CASE("moment of a pair is r0 n x shear and the same on i and j") {
  rc::prop("pair law", [] {
    const PairCase p = *pair_case(false);
    const RotationSlip reading = *rotation_reading();
    const PairStep r = run(p, reading);
    const Vec3 n = p.d.normalized();
    const Vec3 shear = r.f_on_i - r.f_on_i.dot(n) * n;
    const double tol = force_roundoff(p) * p.m.r0;
    RC_ASSERT(near(r.moment, p.m.r0 * n.cross(shear), tol));       // on i: arm r0 n, force f
    RC_ASSERT(near(r.moment, (-p.m.r0 * n).cross(-shear), tol));   // on j: arm -r0 n, force -f
    RC_ASSERT(std::abs(r.moment.dot(n)) <= tol);
  });
}

// Objectivity (frame covariance): rotating every vector of the state by Q (positions,
// rotation increments as axial vectors, history) rotates the forces and moment by Q and leaves
// fn, the state and the ledger terms unchanged. Holds for every reading. Tolerance: round-off
// of the rotated inputs (force_roundoff); cases within that of the failure envelope discarded.
TEST_CASE("rotating a pair state rotates its forces and keeps their magnitudes") {
  rc::prop("pair law", [] {
    const PairCase p = *pair_case(false);
    const RotationSlip reading = *rotation_reading();
    const Eigen::Matrix3d Q = *rotation();
    PairCase q = p;
    q.d = Q * p.d;
    q.d_prev = Q * p.d_prev;
    q.dphi_i = Q * p.dphi_i;
    q.dphi_j = Q * p.dphi_j;
    q.fs_prev = Q * p.fs_prev;
    const PairStep a = run(p, reading), b = run(q, reading);
    const double tol = force_roundoff(p);
    if (p.state == PairState::bonded && a.broke != b.broke) {  // only at the envelope
      RC_ASSERT(std::abs(a.fn - b.fn) <= tol);
      RC_DISCARD("on the Mohr-Coulomb envelope to round-off");
    }
    RC_ASSERT(a.state == b.state);
    RC_ASSERT(std::abs(a.fn - b.fn) <= tol);
    RC_ASSERT(near(Q * a.fs, b.fs, tol));
    RC_ASSERT(near(Q * a.f_on_i, b.f_on_i, tol));
    RC_ASSERT(near(Q * a.moment, b.moment, tol * p.m.r0));
    RC_ASSERT(std::abs(a.fs.norm() - b.fs.norm()) <= tol);
  });
}

// Objectivity (rigid increment), contact-point reading with the paper's kr = 2 r0 ks and
// hr = hs: if the pair moves as a rigid body during the step (d = R d', dphi_i = dphi_j =
// theta, R the rotation by theta), the stored forces are only turned, no force is produced.
// Not exactly: the rotation slip acts at the arm r0 while the pair's centres are |d|/2 from
// the contact, and the incremental law is first order in theta. Derivation (rotation angle
// th about an axis at angle alpha to n): normal increment |d|(1 - cos(th sin alpha)) <=
// |d| th^2 / 2; shear slip ds + ds_rot = (|d| sin - 2 r0 .) ~ (|d| - 2 r0) th + |d| th^3/6,
// bounded by | |d| - 2 r0 | th + |d| th^2; the history is turned by the smallest rotation and
// the twist atan(theta.n), which differ from R by O(th^2) |fs|. So
//   |fn - fn'| <= kn |d| th^2 / 2,   |fs - R fs'| <= ks (| |d| - 2 r0 | th + |d| th^2) + th^2 |fs'|,
// and the viscous force by the same increments over dt. At |d| = 2 r0 only the O(th^2) terms
// remain (one case in five of the generator).
TEST_CASE("a rigid motion increment of a pair produces no force beyond the r0 lever arm") {
  rc::prop("pair law", [] {
    PairCase p = *pair_case(true);
    const Vec3 theta = *vec(1e-2);
    const Eigen::Matrix3d R =
        theta.norm() > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(theta.norm(), theta.normalized()))
                         : Eigen::Matrix3d::Identity();
    p.d = R * p.d_prev;
    p.dphi_i = p.dphi_j = theta;
    const PairStep r = run(p, RotationSlip::contact_point);
    const Material& m = p.m;
    const double th = theta.norm(), dist = p.d.norm();
    const double dn_bound = 0.5 * dist * th * th;
    const double slip_bound = std::abs(dist - 2.0 * m.r0) * th + dist * th * th;
    const double tol = force_roundoff(p);
    if (r.broke) {  // only if the envelope is within the bound of the history
      RC_ASSERT(p.fs_prev.norm() + m.ks * slip_bound + th * th * p.fs_prev.norm() + tol >=
                p.cohesion + m.mu * (p.fn_prev - m.kn * dn_bound));
      RC_DISCARD("history within the rigid-motion bound of the envelope");
    }
    RC_ASSERT(r.state == p.state);
    const Vec3 n = p.d.normalized();
    if (p.state == PairState::bonded) RC_ASSERT(std::abs(r.fn - p.fn_prev) <= m.kn * dn_bound + tol);
    else RC_ASSERT(std::abs(r.fn - p.fn_prev) <= tol);  // overlap unchanged by a rigid motion
    RC_ASSERT(near(r.fs, R * p.fs_prev, m.ks * slip_bound + th * th * p.fs_prev.norm() + tol));
    const Vec3 viscous = r.f_on_i - (-r.fn * n + r.fs);
    const bool acting = p.state == PairState::bonded || dist < 2.0 * m.r0;
    RC_ASSERT(viscous.norm() <= (acting ? (m.an() * dn_bound + m.as() * slip_bound) / p.dt : 0.0) + tol);
  });
}

// Order of a pair: the law called with i and j exchanged (d -> -d, dphi_i <-> dphi_j,
// history fs -> -fs, the force on j from i) gives the same fn, state and ledger terms, the
// opposite force and history, and the same moment. Exact: every operation of the law either
// commutes with negation or sums the same terms in the same order. Readings contact_point and
// unbonded_only only; relative_rotation is not exchange-symmetric (next test).
TEST_CASE("exchanging i and j gives the same physics - bit for bit") {
  rc::prop("pair law", [] {
    const PairCase p = *pair_case(false);
    const RotationSlip reading = *rc::gen::element(RotationSlip::contact_point, RotationSlip::unbonded_only);
    PairCase q = p;
    q.d = -p.d;
    q.d_prev = -p.d_prev;
    q.dphi_i = p.dphi_j;
    q.dphi_j = p.dphi_i;
    q.fs_prev = -p.fs_prev;
    const PairStep a = run(p, reading), b = run(q, reading);
    RC_ASSERT(a.state == b.state);
    RC_ASSERT(a.broke == b.broke);
    RC_ASSERT(a.fn == b.fn);
    RC_ASSERT(a.fs == -b.fs);
    RC_ASSERT(a.f_on_i == -b.f_on_i);
    RC_ASSERT(a.moment == b.moment);
    RC_ASSERT(a.viscous == b.viscous);
    RC_ASSERT(a.friction == b.friction);
    RC_ASSERT(a.released == b.released);
  });
}

// The literal eq. (6) reading, rotational slip -r0 (dphi_j - dphi_i) x n, is even under the
// exchange of i and j (both factors change sign) while a slip of j relative to i must be odd:
// a contact that rolls (dphi_j = -dphi_i) gets a shear force whose direction depends on which
// element is called i. A documented property of that reading (MODEL.md lists it as neither
// objective nor conserving), asserted here so that a change to it is noticed.
TEST_CASE("relative_rotation reading: a rolling contact is not exchange-symmetric") {
  Material m;
  m.hn = m.hs = m.hr = 0.0;
  const double a = 2.0 * m.r0 - 1e-4;  // overlapping contact
  const Vec3 d(a, 0, 0), w(0, 0, 1e-4);
  auto force_on_i = [&](const Vec3& dd, const Vec3& wi, const Vec3& wj) {
    return pair_law(dd, dd, {wi, wj}, {PairState::contact, 0.0, 0.0, Vec3::Zero()}, m,
                    RotationSlip::relative_rotation, 1e-4)
        .f_on_i;
  };
  const Vec3 f_ij = force_on_i(d, w, -w);   // i spins +w, j spins -w: rolling
  const Vec3 f_ji = force_on_i(-d, -w, w);  // the same pair labelled the other way: force on j
  // action-reaction would need f_ji = -f_ij; the shear parts are equal instead
  const Vec3 n(1, 0, 0);
  const Vec3 s_ij = f_ij - f_ij.dot(n) * n, s_ji = f_ji - f_ji.dot(n) * n;
  CHECK(s_ij.norm() > 0.0);
  CHECK((s_ij - s_ji).norm() <= 1e-12 * s_ij.norm());
  // the contact-point reading on the same motion: rolling moves no contact point, no shear
  const Vec3 f_cp = pair_law(d, d, {w, -w}, {PairState::contact, 0.0, 0.0, Vec3::Zero()}, m,
                             RotationSlip::contact_point, 1e-4)
                        .f_on_i;
  CHECK((f_cp - f_cp.dot(n) * n).norm() <= 1e-12 * s_ij.norm());
}

// Dissipation: with the paper's kr = 2 r0 ks and hr = hs (any hn, hs in [0, 1]) the
// dampers of eqs. (15)-(17), (20) do non-positive work on the elements in every step, for
// every reading: the ledger's viscous term is a_n dn^2/dt + a_s |ds + ds_rot|^2/dt >= 0. For the
// contact-point reading it is also checked against the work of the viscous force and moment
// on the elements' own increments (du_j - du_i = d - d', rotations dphi_i, dphi_j).
TEST_CASE("viscous work of a pair step is never negative when hs = hr") {
  rc::prop("pair law", [] {
    const PairCase p = *pair_case(true);
    const RotationSlip reading = *rotation_reading();
    const PairStep r = run(p, reading);
    RC_ASSERT(r.viscous >= 0.0);
    if (reading != RotationSlip::contact_point) return;
    const Vec3 n = p.d.normalized();
    const Vec3 f_visc = r.f_on_i - (-r.fn * n + r.fs);  // on i; -f_visc on j
    const Vec3 m_visc = p.m.r0 * n.cross(f_visc - f_visc.dot(n) * n);
    const double work_on_elements = -f_visc.dot(p.d - p.d_prev) + m_visc.dot(p.dphi_i + p.dphi_j);
    const double scale = f_visc.norm() * ((p.d - p.d_prev).norm() + p.m.r0 * (p.dphi_i + p.dphi_j).norm());
    RC_ASSERT(std::abs(r.viscous + work_on_elements) <= 1e-9 * scale + 1e-300);
  });
}

// Eq. (20) with hr != hs: b dtheta/dt and a_s ds/dt are separate dampers on the translational
// and rotational parts of one slip, so the power is the quadratic form
//   a_s |ds|^2 + (a_s + b/r0) ds.ds_rot + (b/r0) |ds_rot|^2   (over dt),
// indefinite when a_s != b/r0. Counterexample: hs = 0, hr = 1, ds = -2 ds_rot gives
// -(b/r0) |ds_rot|^2 / dt < 0: the dampers feed energy in. A documented property of eq. (20)
// as printed (MODEL.md, viscous terms), not of the code.
TEST_CASE("eq 20 with hs != hr: the viscous power can be positive - explicit counterexample") {
  Material m;
  m.hn = 0.0;
  m.hs = 0.0;
  m.hr = 1.0;
  const double dt = 1e-4, a = 2.0 * m.r0, w = 1e-5;
  const Vec3 dphi(0, 0, w);  // both elements spin about z: ds_rot = -r0 (2 w z) x x = -2 r0 w y
  const Vec3 ds_rot(0, -2.0 * m.r0 * w, 0), ds = -2.0 * ds_rot;
  const Vec3 d(a, 0, 0);
  const PairStep r = pair_law(d, d - ds, {dphi, dphi}, {PairState::bonded, 1e9, 0.0, Vec3::Zero()}, m, RotationSlip::contact_point, dt);
  const double expected = -(m.b() / m.r0) * ds_rot.squaredNorm() / dt;
  CHECK(r.viscous < 0.0);
  CHECK(std::abs(r.viscous - expected) <= 1e-6 * std::abs(expected));
}

// Mohr-Coulomb, eq. (12): a bond survives the step exactly when its updated forces satisfy
// |fs| < c + mu fn; when it fails, the trial forces reported met |fs| >= c + mu fn. The normal
// force is checked against eq. (7), (10) computed here from the geometry: fn' - kn dn with
// dn = |d| - d'.d/|d|. Tolerance on fn: round-off of dn times kn.
TEST_CASE("a bond survives exactly when its updated forces are inside the envelope") {
  rc::prop("pair law", [] {
    PairCase p = *pair_case(false);
    p.state = PairState::bonded;
    p.cohesion = std::max(p.cohesion, 1.0);
    if (p.cohesion + p.m.mu * p.fn_prev <= 0.0) p.fn_prev = -0.5 * p.cohesion / p.m.mu;
    p.fs_prev = p.fs_prev.norm() < p.cohesion + p.m.mu * p.fn_prev
                    ? p.fs_prev
                    : Vec3(0.5 * (p.cohesion + p.m.mu * p.fn_prev) * p.fs_prev.normalized());
    const RotationSlip reading = *rotation_reading();
    const PairStep r = run(p, reading);
    const double dist = p.d.norm();
    const double fn_trial = p.fn_prev - p.m.kn * (dist - p.d_prev.dot(p.d) / dist);
    const double tol = 1e3 * eps * (p.m.kn * dist + std::abs(p.fn_prev));
    RC_TAG(r.broke ? "broke" : "survived");
    if (r.state == PairState::bonded) {
      RC_ASSERT(!r.broke);
      RC_ASSERT(r.fs.norm() < p.cohesion + p.m.mu * r.fn);
      RC_ASSERT(std::abs(r.fn - fn_trial) <= tol);
    } else {
      RC_ASSERT(r.broke);
      RC_ASSERT(r.state == PairState::broken);
      RC_ASSERT(r.break_fs >= p.cohesion + p.m.mu * r.break_fn);
      RC_ASSERT(std::abs(r.break_fn - fn_trial) <= tol);
    }
  });
}

#include "rockdem/laws/bond_moment_law.hpp"

// The bond moment (bond_moment_law.hpp) over random pair states: swapping i and j (d, d' and n
// flip, the spins trade places, the stored bending moment on i becomes the one on j, minus it;
// the twist about n is the same scalar) gives exactly the negated moment on the new i, the same
// dissipation and energy; the dampers never create energy; a rigid turn of both elements
// (dphi_i = dphi_j) adds nothing to the stored moment's size beyond its turn with the pair.
TEST_CASE("the bond moment is antisymmetric in i and j, dissipative and objective") {
  rc::prop("bond moment", [] {
    const PairCase p = *pair_case(*rc::gen::arbitrary<bool>());
    const PairConstants pc(p.m);
    const Vec3 n_prev = p.d_prev.normalized();
    const Vec3 bend = tangent_part(*vec(10.0), n_prev);
    const double twist = *real(-10.0, 10.0);
    const bool intact = *rc::gen::arbitrary<bool>(), broke = !intact && *rc::gen::arbitrary<bool>();
    const BondMoment<Vec3> a = bond_moment(pair_kinematics(p.d, p.d_prev), p.dphi_i, p.dphi_j, bend,
                                           twist, intact, broke, pc, p.dt);
    const BondMoment<Vec3> b = bond_moment(pair_kinematics(Vec3(-p.d), Vec3(-p.d_prev)), p.dphi_j,
                                           p.dphi_i, Vec3(-bend), twist, intact, broke, pc, p.dt);
    RC_ASSERT(b.on_i == Vec3(-a.on_i));
    RC_ASSERT(b.bend == Vec3(-a.bend));
    RC_ASSERT(b.twist == a.twist);
    RC_ASSERT(b.viscous == a.viscous);
    RC_ASSERT(b.released == a.released);
    RC_ASSERT(a.viscous >= 0.0);
    RC_ASSERT(a.released >= 0.0);
    // a rigid turn: no relative rotation, the moment only turned with the pair (its size kept to
    // the twist's O(t^4) of shear_history.hpp, t = dphi . n, plus round-off; no damper moment)
    const BondMoment<Vec3> r = bond_moment(pair_kinematics(p.d, p.d_prev), p.dphi_i, p.dphi_i, bend,
                                           twist, true, false, pc, p.dt);
    const double t = p.dphi_i.dot(p.d.normalized());
    RC_ASSERT(std::abs(r.bend.norm() - bend.norm()) <= (0.25 * std::pow(t, 4) + 1e-12) * (1.0 + bend.norm()));
    RC_ASSERT(r.twist == twist);
    RC_ASSERT(r.viscous == 0.0);
  });
}
