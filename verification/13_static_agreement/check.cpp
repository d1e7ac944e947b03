// Case 13: the bonded fcc block loaded quasi-statically by the walls, before any failure,
// against the static equilibrium of the same linear spring network with the same walls
// (README.md). The stiffness matrix is assembled here from the per-bond and per-wall-contact
// energies (not with the library's force routines) and solved with Eigen's ConjugateGradient
// (and SimplicialLDLT on the small block, as a cross-check); the dynamic run uses the library
// (make_simulation, advance, observe) at the paper's strain rate, stopped at the first break.
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Matrix3d cross_matrix(const Vec3& a) {  // cross_matrix(a) * x = a x x
  Eigen::Matrix3d c;
  c << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return c;
}

struct Springs {  // the static model's constants (from expected.json, not from the library)
  double r0, kn, ks, kw, ksw, mu, mu_wall, c;
};

// The linear static solution for a wall-gap closure of gap0 (unit nominal strain), i.e. every
// quantity below is "per unit strain".
struct Static {
  double gap0 = 0, area = 0;
  double slope = 0;                   // top-wall force / area per unit strain, Pa
  double bottom_slope = 0;            // the same from the bottom wall (equal: equilibrium)
  std::vector<double> fn, fs;         // per bond: normal force (compression > 0), |shear|, N
  std::vector<double> excess;         // |fs| - mu fn per unit strain, N
  int most = -1;                      // bond with the largest excess
  double break_strain = 0;            // c / max excess
  double wall_stick = 0;              // max over wall contacts |fs_w| / (mu_w fn_w)
  double min_wall_fn = 0;             // smallest wall normal force per unit strain, N
  double residual = 0;                // |K q - f| / |f|
  double c = 0;                       // cohesion, N
  double max_turn = 0;                // largest bond-normal turn per unit strain, rad
  double max_stretch = 0;             // largest |n.du| / (2 r0) per unit strain
  std::vector<double> turn;           // per bond |P du| / (2 r0) per unit strain, rad
  std::vector<double> stretch;        // per bond |n.du| / (2 r0) per unit strain
  Eigen::VectorXd q;                  // the solution
  double min_pivot = 0;               // LDLT only
  int iterations = 0;                 // CG only
};

// Degrees of freedom of element e: 6 e + (0..2) displacement, 6 e + (3..5) rotation vector.
// Bond i-j (n from i to j, du = u_j - u_i, Phi = phi_i + phi_j), MODEL.md contact_point:
//   normal extension  e  = n.du,                        fn = -kn e  (compression > 0)
//   shear slip        s  = P du + r0 n x Phi,           fs = ks s   (on i from j)
//   energy kn/2 e^2 + ks/2 |s|^2; its gradient gives the force -fn n + fs on i, the opposite
//   on j, the moment r0 n x fs on both (eqs. 18-19) -- the library's forces, linearised.
// Wall contact of element e with wall (outward normal o, displacement w along z):
//   overlap  g = o (u_z - w),                           fn_w = kw g      (no pull: checked)
//   slip     t = P_o (u + r0 phi x o),                  fs_w = -ksw t    (stick: checked)
//   energy kw/2 g^2 + ksw/2 |t|^2.
Static solve_static(const std::vector<Vec3>& x, const std::vector<std::pair<int, int>>& bonds,
                    const Springs& k, bool ldlt = false) {
  const int ne = static_cast<int>(x.size());
  Vec3 lo = x[0], hi = x[0];
  for (const Vec3& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Static out;
  out.gap0 = hi.z() - lo.z() + 2 * k.r0;                                 // wall_gap strain
  out.area = (hi.x() - lo.x() + 2 * k.r0) * (hi.y() - lo.y() + 2 * k.r0);  // envelope area
  const double tol = 1e-9 * k.r0;
  std::vector<int> top, bottom;
  for (int e = 0; e < ne; ++e) {
    if (x[e].z() > hi.z() - tol) top.push_back(e);
    if (x[e].z() < lo.z() + tol) bottom.push_back(e);
  }
  // both walls close at the same speed (as the library's walls): w_top = -gap0/2, w_bot = +gap0/2
  const double w_top = -0.5 * out.gap0, w_bot = +0.5 * out.gap0;

  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(6 * ne);
  for (const auto& [i, j] : bonds) {
    const Vec3 n = (x[j] - x[i]).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    Eigen::Matrix<double, 1, 12> bn;  // e = bn q_ij
    bn << -n.transpose(), 0, 0, 0, n.transpose(), 0, 0, 0;
    Eigen::Matrix<double, 3, 12> bs;  // s = bs q_ij
    bs << -P, k.r0 * cross_matrix(n), P, k.r0 * cross_matrix(n);
    const Eigen::Matrix<double, 12, 12> kb = k.kn * bn.transpose() * bn + k.ks * bs.transpose() * bs;
    const int base[2] = {6 * i, 6 * j};
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        if (kb(r, c) != 0.0) trip.emplace_back(base[r / 6] + r % 6, base[c / 6] + c % 6, kb(r, c));
  }
  auto wall = [&](int e, double o, double w) {
    const Vec3 ov(0, 0, o);
    const Eigen::Matrix3d Po = Eigen::Matrix3d::Identity() - ov * ov.transpose();
    Eigen::Matrix<double, 3, 6> bt;  // t = bt q_e; phi x o = -o x phi
    bt << Po, -k.r0 * Po * cross_matrix(ov);
    Eigen::Matrix<double, 6, 6> kw = k.ksw * bt.transpose() * bt;
    kw(2, 2) += k.kw;  // g = o (u_z - w): kw/2 (u_z - w)^2
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c)
        if (kw(r, c) != 0.0) trip.emplace_back(6 * e + r, 6 * e + c, kw(r, c));
    f[6 * e + 2] += k.kw * w;
  };
  for (int e : top) wall(e, +1.0, w_top);
  for (int e : bottom) wall(e, -1.0, w_bot);
  Eigen::SparseMatrix<double> K(6 * ne, 6 * ne);
  K.setFromTriplets(trip.begin(), trip.end());
  // walls hold every rigid mode (normal springs: z, tilts; sticking shear springs: x, y and
  // the spin about z), so K is positive definite and nothing needs pinning
  Eigen::VectorXd q;
  if (ldlt) {  // direct: also proves K positive definite (every pivot > 0)
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> f_ldlt(K);
    if (f_ldlt.info() != Eigen::Success) throw std::runtime_error("LDLT failed: K singular?");
    out.min_pivot = f_ldlt.vectorD().minCoeff();
    q = f_ldlt.solve(f);
  } else {     // conjugate gradients, Jacobi preconditioner (K is SPD): 0.5 s for 25k dof
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(1e-13);
    cg.setMaxIterations(20000);
    cg.compute(K);
    q = cg.solve(f);
    out.iterations = static_cast<int>(cg.iterations());
  }
  out.q = q;
  out.residual = (K * q - f).norm() / f.norm();

  double ft = 0, fb = 0;
  out.min_wall_fn = 1e300;
  auto wall_forces = [&](int e, double o, double w, double& sum) {
    const Vec3 u = q.segment<3>(6 * e), phi = q.segment<3>(6 * e + 3), ov(0, 0, o);
    const double fn = k.kw * o * (u.z() - w);
    Vec3 t = u + k.r0 * phi.cross(ov);
    t.z() = 0;
    sum += fn;
    out.min_wall_fn = std::min(out.min_wall_fn, fn);
    out.wall_stick = std::max(out.wall_stick, k.ksw * t.norm() / (k.mu_wall * fn));
  };
  for (int e : top) wall_forces(e, +1.0, w_top, ft);
  for (int e : bottom) wall_forces(e, -1.0, w_bot, fb);
  out.slope = ft / out.area;
  out.bottom_slope = fb / out.area;

  const std::size_t nb = bonds.size();
  out.fn.resize(nb);
  out.fs.resize(nb);
  out.excess.resize(nb);
  out.turn.resize(nb);
  out.stretch.resize(nb);
  double best = -1e300;
  for (std::size_t b = 0; b < nb; ++b) {
    const int i = bonds[b].first, j = bonds[b].second;
    const Vec3 n = (x[j] - x[i]).normalized();
    const Vec3 du = q.segment<3>(6 * j) - q.segment<3>(6 * i);
    const Vec3 Phi = q.segment<3>(6 * i + 3) + q.segment<3>(6 * j + 3);
    const Vec3 Pdu = du - n.dot(du) * n;
    out.fn[b] = -k.kn * n.dot(du);
    out.fs[b] = k.ks * (Pdu + k.r0 * n.cross(Phi)).norm();
    out.excess[b] = out.fs[b] - k.mu * out.fn[b];
    out.turn[b] = Pdu.norm() / (2 * k.r0);
    out.max_turn = std::max(out.max_turn, out.turn[b]);
    out.stretch[b] = std::fabs(n.dot(du)) / (2 * k.r0);
    out.max_stretch = std::max(out.max_stretch, out.stretch[b]);
    if (out.excess[b] > best) {
      best = out.excess[b];
      out.most = static_cast<int>(b);
    }
  }
  out.break_strain = k.c / best;
  out.c = k.c;
  return out;
}

// The dynamic run, stopped at the first break.
struct Dynamic {
  std::vector<double> strain, stress;  // sampled every `every` steps (top wall, envelope area)
  long break_step = -1;
  int first_pair = -1;                 // lowest pair index among the bonds broken that step
  int breaks_that_step = 0;
  std::vector<int> first_breaks;       // every bond broken in that step
  double break_strain = 0;             // wall-gap strain of the state that broke it
  std::vector<double> excess;          // |fs| - mu fn of every bond at that state (trial forces)
  double wall_stick = 0;               // max |fs_w| / (mu_w fn_w) over contacts and samples
  double min_wall_fn = 1e300;          // smallest wall normal force of the end layers, N
  long contacts = 0;                   // unbonded overlapping pairs seen before the break
  long steps = 0;
};

Dynamic run_dynamic(const rockdem::CaseConfig& cfg, const rockdem::FccBlock& blk, int every,
                    double max_strain) {
  const double c = cfg.material.c, mu = cfg.material.mu;
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, blk.positions, blk.bonds, std::vector<double>(blk.bonds.size(), c), true);
  const long max_steps = std::lround(max_strain / (cfg.loading.strain_rate * cfg.loading.dt));
  Dynamic d;
  std::array<const std::vector<int>*, 2> layer{&sim.ref.bottom_layer, &sim.ref.top_layer};
  for (long n = 0; n < max_steps; ++n) {
    const double strain_before = sim.nominal_strain();   // walls at t: the state the laws see
    rockdem::advance(sim);
    ++d.steps;
    if (!sim.breaks.empty()) {
      d.break_step = sim.breaks.front().step;
      d.first_pair = sim.breaks.front().pair;              // events sorted by pair
      d.breaks_that_step = static_cast<int>(sim.breaks.size());
      d.break_strain = strain_before;
      d.excess.resize(blk.bonds.size());
      for (std::size_t b = 0; b < blk.bonds.size(); ++b)
        d.excess[b] = sim.pairs.fs[b].norm() - mu * sim.pairs.fn[b];
      for (const rockdem::BreakEvent& ev : sim.breaks) {
        d.excess[ev.pair] = ev.fs - mu * ev.fn;
        d.first_breaks.push_back(ev.pair);
      }
      break;
    }
    if (sim.step % every == 0) {
      const rockdem::Observation o = rockdem::observe(sim);
      d.strain.push_back(o.strain_wall_gap);
      d.stress.push_back(o.force_top / sim.ref.area_envelope);
      d.contacts = std::max(d.contacts, o.contacts);
      if (sim.step >= 1000) {  // after the start-up transient (~0.1 s)
        for (int w = 0; w < 2; ++w)
          for (int e : *layer[w]) {
            const auto& C = sim.wall_contacts[w];
            d.min_wall_fn = std::min(d.min_wall_fn, C.fn[e]);
            if (C.fn[e] > 0.0)
              d.wall_stick = std::max(d.wall_stick, C.fs[e].norm() / (cfg.walls.mu * C.fn[e]));
          }
      }
    }
  }
  return d;
}

// Least-squares slope of stress against strain over the samples with strain in [a, b].
double fit_slope(const Dynamic& d, double a, double b) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < d.strain.size(); ++k)
    if (d.strain[k] >= a && d.strain[k] <= b) x.push_back(d.strain[k]), y.push_back(d.stress[k]);
  return verif::line_fit(x, y).slope;
}

// The tie set: the bonds that can break first. For a bond b with per-unit-strain excess S_b,
// the dynamic excess at strain eps is eps S_b (1 + delta_b), |delta_b| <= beta_b with the
// first-order linearisation bound beta_b = A_b (turn_b + stretch_b) eps*, A_b = (|fs| + mu |fn|)
// / S_b (README). b can reach c before the top bond m only if S_b (1 + beta_b) >= S_m (1 - beta_m).
struct Ties {
  std::vector<int> bonds;
  std::vector<double> beta;   // per bond
  int top = -1;
  double max_beta = 0;        // over the set
};
Ties tie_set(const Static& st, const std::vector<double>& excess, double mu) {
  Ties t;
  t.top = static_cast<int>(std::max_element(excess.begin(), excess.end()) - excess.begin());
  const double eps = st.c / excess[t.top];  // the predicted first-break strain
  t.beta.resize(excess.size());
  for (std::size_t b = 0; b < excess.size(); ++b) {
    const double amp = (st.fs[b] + mu * std::fabs(st.fn[b])) / excess[b];
    t.beta[b] = excess[b] > 0 ? amp * (st.turn[b] + st.stretch[b]) * eps : 0.0;
  }
  for (std::size_t b = 0; b < excess.size(); ++b)
    if (excess[b] > 0 && excess[b] * (1 + t.beta[b]) >= excess[t.top] * (1 - t.beta[t.top])) {
      t.bonds.push_back(static_cast<int>(b));
      t.max_beta = std::max(t.max_beta, t.beta[b]);
    }
  return t;
}
bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

struct Outcome {
  rockdem::FccBlock blk;
  Static st;
  Dynamic dyn;
  double slope_dyn = 0, slope_dyn_lo = 0, slope_dyn_hi = 0;
  Ties ties;
  bool in_ties = false;
  double all_in_ties = 0;        // fraction of the first step's breaks in the tie set
  double first_level = 0;        // static excess of the first broken bond / max
  double amplification = 0;      // (|fs| + mu |fn|) / (|fs| - mu fn) of the top static bond
  double turn_at_break = 0;      // its turn at the predicted break strain, rad
  double excess_deviation = 0;   // max over bonds with >= half the top excess of |dyn/static - 1|
  double deviation_over_bound = 0;  // the same, each over its own A_b (turn_b + stretch_b) strain
  double bound_top = 0;          // A (turn + stretch) strain of the top static bond
  double t_static = 0, t_dyn = 0;
};

Outcome study(const char* name, const std::array<int, 3>& grid, const rockdem::CaseConfig& cfg,
              const Springs& k, int every, double fit_lo, double fit_hi, double max_strain) {
  Outcome r;
  r.blk = rockdem::fcc_block(grid, k.r0);
  const auto& blk = r.blk;
  auto t0 = std::chrono::steady_clock::now();
  r.st = solve_static(blk.positions, blk.bonds, k);
  r.t_static = seconds_since(t0);
  r.ties = tie_set(r.st, r.st.excess, k.mu);
  const int m = r.st.most;
  r.amplification = (r.st.fs[m] + k.mu * std::fabs(r.st.fn[m])) / r.st.excess[m];
  r.turn_at_break = r.st.turn[m] * r.st.break_strain;
  r.bound_top = r.amplification * (r.st.turn[m] + r.st.stretch[m]) * r.st.break_strain;
  t0 = std::chrono::steady_clock::now();
  r.dyn = run_dynamic(cfg, blk, every, max_strain);
  r.t_dyn = seconds_since(t0);
  const double eb = r.dyn.break_step >= 0 ? r.dyn.break_strain : max_strain;
  r.slope_dyn = fit_slope(r.dyn, fit_lo * eb, fit_hi * eb);
  r.slope_dyn_lo = fit_slope(r.dyn, fit_lo * eb, 0.5 * (fit_lo + fit_hi) * eb);
  r.slope_dyn_hi = fit_slope(r.dyn, 0.5 * (fit_lo + fit_hi) * eb, fit_hi * eb);
  const int fp = r.dyn.first_pair;
  r.in_ties = contains(r.ties.bonds, fp);
  for (int b : r.dyn.first_breaks)
    r.all_in_ties += contains(r.ties.bonds, b) ? 1.0 / r.dyn.first_breaks.size() : 0.0;
  if (fp >= 0) {
    r.first_level = r.st.excess[fp] / r.st.excess[m];
    for (std::size_t b = 0; b < blk.bonds.size(); ++b)
      if (r.st.excess[b] >= 0.5 * r.st.excess[m]) {
        const double dev = std::fabs(r.dyn.excess[b] / (eb * r.st.excess[b]) - 1.0);
        r.excess_deviation = std::max(r.excess_deviation, dev);
        r.deviation_over_bound = std::max(r.deviation_over_bound, dev / r.ties.beta[b]);
      }
  }
  std::printf(
      "%s: %zu elements, %zu bonds\n"
      "  static (%.2f s, CG %d iterations, residual %.1e): slope %.6e Pa (bottom wall %.6e); "
      "most utilised bond %d (%d-%d): fn %.5g, |fs| %.5g, excess %.5g N per unit strain -> "
      "first break at strain %.6e; amplification (|fs|+mu|fn|)/excess %.3f, its turn at that "
      "strain %.3e rad, A (turn + stretch) strain %.3e; wall stick %.4f; min wall fn %.5g N, max turn %.3g rad, max stretch "
      "%.3g (per unit strain)\n"
      "  dynamic (%.2f s, %ld steps): slope %.6e Pa (halves %.6e, %.6e); first break step %ld, "
      "strain %.6e, pair %d (%d-%d, static excess %.6f of the max), %d break(s) that step; "
      "dynamic/static excess at the break: max deviation %.3e, over its bound %.3f (bonds >= "
      "half the max); wall "
      "stick %.4f, min wall fn %.4g N, contacts %ld\n"
      "  tie set (S_b (1 + beta_b) >= S_m (1 - beta_m); beta_m %.4f, largest beta in the set "
      "%.4f): %zu bonds; first broken bond in it: %s; the first step's breaks in it: %.3f\n",
      name, blk.positions.size(), blk.bonds.size(), r.t_static, r.st.iterations, r.st.residual,
      r.st.slope, r.st.bottom_slope, m, blk.bonds[m].first, blk.bonds[m].second, r.st.fn[m],
      r.st.fs[m], r.st.excess[m], r.st.break_strain, r.amplification, r.turn_at_break, r.bound_top,
      r.st.wall_stick, r.st.min_wall_fn, r.st.max_turn, r.st.max_stretch, r.t_dyn, r.dyn.steps,
      r.slope_dyn, r.slope_dyn_lo, r.slope_dyn_hi, r.dyn.break_step, r.dyn.break_strain, fp,
      fp >= 0 ? blk.bonds[fp].first : -1, fp >= 0 ? blk.bonds[fp].second : -1, r.first_level,
      r.dyn.breaks_that_step, r.excess_deviation, r.deviation_over_bound, r.dyn.wall_stick, r.dyn.min_wall_fn,
      r.dyn.contacts, r.ties.beta[m], r.ties.max_beta, r.ties.bonds.size(),
      r.in_ties ? "yes" : "no", r.all_in_ties);
  // the distinct levels of the excess near the top (symmetry orbits), for the README
  std::vector<double> ex = r.st.excess;
  std::sort(ex.rbegin(), ex.rend());
  std::printf("  top excess levels (relative to max, count):");
  int shown = 0;
  for (std::size_t a = 0; a < ex.size() && shown < 6;) {
    std::size_t b = a;
    while (b < ex.size() && ex[b] >= ex[a] * (1 - 1e-9)) ++b;
    std::printf(" %.6f x%zu", ex[a] / ex[0], b - a);
    a = b;
    ++shown;
  }
  std::printf("\n");
  return r;
}

void checks(verif::Check& check, const rockdem::CaseConfig& base) {
  rockdem::CaseConfig cfg = base;
  cfg.loading.strain_rate = check.param("strain_rate");
  // the static model's constants, straight from expected.json
  auto key = [&](const char* name) { return check.case_keys().at(name).get<double>(); };
  const double wall_factor = key("walls.stiffness_factor");
  const Springs k{key("sample.radius"), key("material.kn"), key("material.ks"),
                  wall_factor * key("material.kn"), wall_factor * key("material.ks"),
                  key("material.friction"), key("walls.friction"), key("material.cohesion")};
  // the energy form needs the rotational slip stiffness kr / (2 r0) to equal ks (MODEL.md)
  if (std::fabs(key("material.kr") / (2 * k.r0) - k.ks) > 1e-12 * k.ks)
    throw std::runtime_error("kr != 2 r0 ks: the static model assumes the paper's kr");
  const int every = static_cast<int>(check.param("sample_every"));
  const double lo = check.param("fit_lo"), hi = check.param("fit_hi");
  const auto t0 = std::chrono::steady_clock::now();

  const Outcome full = study("full", check.grid("grid_full"), cfg, k, every, lo,
                             hi, check.param("max_strain_full"));
  const Outcome small = study("small", check.grid("grid_small"), cfg, k, every,
                              lo, hi, check.param("max_strain_small"));
  for (const auto& [tag, r] : {std::pair<std::string, const Outcome&>{"full", full}, {"small", small}}) {
    check.compare("static_slope_" + tag, r.st.slope);
    check.compare("static_break_strain_" + tag, r.st.break_strain);
    check.compare("tie_set_size_" + tag, static_cast<double>(r.ties.bonds.size()));
    check.compare("slope_ratio_" + tag, r.slope_dyn / r.st.slope);
    check.compare("bottom_over_top_static_" + tag, r.st.bottom_slope / r.st.slope);
    check.compare("static_residual_" + tag, r.st.residual);
    check.compare("broke_before_max_strain_" + tag, r.dyn.break_step >= 0 ? 1.0 : 0.0);
    check.compare("first_break_in_tie_set_" + tag, r.in_ties ? 1.0 : 0.0);
    check.compare("first_break_static_level_" + tag, r.first_level);
    check.compare("all_first_step_breaks_in_tie_set_" + tag, r.all_in_ties);
    check.compare("break_strain_ratio_" + tag, r.dyn.break_strain / r.st.break_strain);
    check.compare("excess_deviation_over_bound_" + tag, r.deviation_over_bound);
    check.compare("static_wall_stick_" + tag, r.st.wall_stick);
    check.compare("dynamic_wall_stick_" + tag, r.dyn.wall_stick);
    check.compare("static_wall_pressed_" + tag, r.st.min_wall_fn > 0.0 ? 1.0 : 0.0);
    check.compare("dynamic_wall_pressed_" + tag, r.dyn.min_wall_fn > 0.0 ? 1.0 : 0.0);
    check.compare("contacts_before_break_" + tag, static_cast<double>(r.dyn.contacts));
  }
  // the direct solver on the small block: same solution, K positive definite
  const Static direct = solve_static(small.blk.positions, small.blk.bonds, k, true);
  check.compare("cg_vs_ldlt_small", (direct.q - small.st.q).norm() / direct.q.norm());
  check.compare("ldlt_min_pivot_positive_small", direct.min_pivot > 0.0 ? 1.0 : 0.0);
  std::printf("small block LDLT: min pivot %.4g, slope %.8e (CG %.8e)\n", direct.min_pivot,
              direct.slope, small.st.slope);
  std::printf("tie set sizes: full %zu, small %zu; case A modulus fit (10-50%% of peak): %.4g Pa\n",
              full.ties.bonds.size(), small.ties.bonds.size(), check.param("case_a_modulus"));

  // negative controls, (a): the static model of the small block with a deliberate error
  struct Bad { const char* what; double kn, ks, kw; };
  const double all = check.param("control_all"), ks3 = check.param("control_ks"),
               kw3 = check.param("control_kw");
  for (const Bad& b : {Bad{"kn, ks, kw", all, all, all}, Bad{"ks", 0.0, ks3, 0.0},
                       Bad{"kw (and ksw)", 0.0, 0.0, kw3}}) {
    Springs bad = k;
    bad.kn *= 1 + b.kn;
    bad.ks *= 1 + b.ks;
    bad.kw *= 1 + b.kw;
    bad.ksw *= 1 + b.kw;
    const Static s = solve_static(small.blk.positions, small.blk.bonds, bad);
    std::printf("control %s (+%.0f%%, +%.0f%%, +%.0f%%): static slope %.6e, ratio to correct %.5f\n",
                b.what, 100 * b.kn, 100 * b.ks, 100 * b.kw, s.slope, s.slope / small.st.slope);
    check.control("slope_ratio_small", small.slope_dyn / s.slope);
  }
  // (b): the sign convention of eq. 12 flipped (fn read as tension positive): |fs| + mu fn
  for (const Outcome* r : {&full, &small}) {
    std::vector<double> flipped(r->st.excess.size());
    for (std::size_t b = 0; b < flipped.size(); ++b) flipped[b] = r->st.fs[b] + k.mu * r->st.fn[b];
    const Ties flip = tie_set(r->st, flipped, k.mu);
    const std::vector<int>& ties = flip.bonds;
    const double top = flipped[flip.top];
    const std::string tag = r == &full ? "full" : "small";
    std::printf("control %s, sign of fn flipped: tie set %zu bonds, predicted first break strain %.4e\n",
                tag.c_str(), ties.size(), k.c / top);
    check.control("first_break_in_tie_set_" + tag, contains(ties, r->dyn.first_pair) ? 1.0 : 0.0);
    check.control("break_strain_ratio_" + tag, r->dyn.break_strain / (k.c / top));
  }
  std::printf("case 13: static %.2f + %.2f s, dynamic %.1f + %.1f s, total %.1f s\n", full.t_static,
              small.t_static, full.t_dyn, small.t_dyn, seconds_since(t0));
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "13_static_agreement", checks); }
