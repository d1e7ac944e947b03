// Case 10: energy ledger closure of a damped bonded block compressed by the walls through
// failure (README.md). The ledger (rockdem::observe + sim.ledger, the stress_strain.csv
// columns) is compared with the leapfrog's exact discrete energy identity; the three terms by
// which they differ at O(dt) are derived in the README and computed here from the element
// states alone (not from the library's laws): the half-step boundary terms, the friction
// trial-energy excess and the damper lag.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

using Key = std::pair<int, int>;

struct Damper {  // viscous force of a step: normal part (vector) and shear part, on i
  Vec3 fn = Vec3::Zero(), fs = Vec3::Zero(), n = Vec3::UnitX();
};

// Dissipation of a pair damper with forces `f` (force fn + fs on i, -(fn + fs) on j, moment
// r0 n x fs on both) over the increments du_j - du_i = dd and dphi_i + dphi_j = a.
double pair_dissipation(const Damper& f, const Vec3& dd, const Vec3& a, double r0) {
  return (f.fn + f.fs).dot(dd) - r0 * f.n.cross(f.fs).dot(a);
}

struct Energies {
  double wall_work = 0, raw = 0;  // the ledger as output: sum of all terms - wall work
  double boundary = 0;            // leapfrog half-step terms (translation, rotation, walls)
  double friction_excess = 0;     // trial-energy excess of sliding steps
  double damper_lag = 0;          // dampers: same-step increment vs the leapfrog's average
  double friction = 0;            // the ledger's friction term
  double break_term = 0, break_shear_bound = 0;
  double max_turn = 0;            // largest per-step turn of a pair normal, rad
  long first_break = -1;          // step
  double residual_at_probe = 0;   // raw - boundary at the probe time (before any break)
  double raw_at_probe = 0, viscous_at_probe = 0;
  double exact_at_probe = 0;
  double W_at_probe = 0;
  double exact() const { return raw - boundary - friction_excess - damper_lag - break_term; }
};

Energies run(rockdem::CaseConfig cfg, const std::array<int, 3>& grid, double T, double t_probe) {
  const rockdem::Material& m = cfg.material;
  const double dt = cfg.loading.dt, r0 = m.r0;
  const double an = 2 * m.hn * std::sqrt(m.m0 * m.kn), as = 2 * m.hs * std::sqrt(m.m0 * m.ks);
  const double b_r0 = 2 * m.hr * std::sqrt(m.m0 * r0 * m.kr / 2) / r0;   // eqs. (15)-(17)
  const double kw = cfg.walls.stiffness_factor * m.kn, ksw = cfg.walls.stiffness_factor * m.ks;
  const double anw = 2 * m.hn * std::sqrt(m.m0 * kw), asw = 2 * m.hs * std::sqrt(m.m0 * ksw);
  const rockdem::FccBlock blk = rockdem::fcc_block(grid, r0);
  rockdem::Simulation sim = rockdem::make_simulation(
      cfg, blk.positions, blk.bonds, std::vector<double>(blk.bonds.size(), m.c), true);
  const long steps = std::lround(T / dt), probe = std::lround(t_probe / dt);
  const std::size_t ne = blk.positions.size();
  std::map<Key, Damper> prev_pair;                 // dampers of the previous step
  std::array<std::vector<Damper>, 2> prev_wall{std::vector<Damper>(ne), std::vector<Damper>(ne)};
  Energies out;
  for (long n = 0; n < steps; ++n) {
    // the state the step's laws see: u(t), u(t - dt), phi likewise, histories at t - dt
    const auto U = sim.el.u, Up = sim.el.u_prev, Ph = sim.el.phi, Php = sim.el.phi_prev;
    std::map<Key, double> fs_prev;
    for (std::size_t q = 0; q < sim.pairs.size(); ++q)
      fs_prev[{sim.pairs.i[q], sim.pairs.j[q]}] = sim.pairs.fs[q].norm();
    std::array<std::vector<double>, 2> wfs_prev;
    for (int w = 0; w < 2; ++w)
      for (std::size_t e = 0; e < ne; ++e) wfs_prev[w].push_back(sim.wall_contacts[w].fs[e].norm());
    std::array<double, 2> wall_z{sim.walls[0].z, sim.walls[1].z};
    const std::array<double, 2> dzw{sim.walls[0].vz * dt, sim.walls[1].vz * dt};

    rockdem::advance(sim);

    const auto& P = sim.pairs;
    std::map<Key, Damper> now_pair;
    for (std::size_t q = 0; q < P.size(); ++q) {
      const int i = P.i[q], j = P.j[q];
      const Vec3 d = U[j] - U[i], dp = Up[j] - Up[i];
      const Vec3 nn = d / d.norm();
      const double dn = d.norm() - dp.dot(nn);                            // eq. (2)
      const Vec3 a = (Ph[i] - Php[i]) + (Ph[j] - Php[j]);
      const Vec3 ds = d - dp - dn * nn, ds_rot = -r0 * a.cross(nn);      // eq. (3), contact point
      out.max_turn = std::max(out.max_turn, std::acos(std::min(1.0, nn.dot(dp.normalized()))));
      const bool bonded = P.state[q] == rockdem::PairState::bonded;
      if (!bonded && 2 * r0 - d.norm() <= 0.0) continue;                 // not interacting
      // damper lag: the ledger counts the step's damper force on the step's increment; the
      // leapfrog's energy identity pairs each increment with the mean of the forces at its ends
      Damper f{(an * dn / dt) * nn, (as * ds + b_r0 * ds_rot) / dt, nn};
      const auto it = prev_pair.find({i, j});
      const Damper f_prev = it == prev_pair.end() ? Damper{} : it->second;
      out.damper_lag += 0.5 * (pair_dissipation(f, d - dp, a, r0) - pair_dissipation(f_prev, d - dp, a, r0));
      now_pair[{i, j}] = f;
      // friction excess of a sliding contact: (|trial| - mu fn) (t . slip) / 2, with the trial
      // force along the capped one and |trial - ks slip| = |history| (turning keeps magnitude)
      if (bonded) continue;
      const double lim = m.mu * P.fn[q];
      if (lim <= 0.0 || P.fs[q].norm() < lim * (1 - 1e-9)) continue;
      const Vec3 slip = ds + ds_rot, t = P.fs[q] / P.fs[q].norm();
      const auto h = fs_prev.find({i, j});
      const double f0 = h == fs_prev.end() ? 0.0 : h->second, c = m.ks * t.dot(slip);
      const double trial = c + std::sqrt(std::max(0.0, c * c - m.ks * m.ks * slip.squaredNorm() + f0 * f0));
      out.friction_excess += 0.5 * (trial - lim) * t.dot(slip);
    }
    prev_pair.swap(now_pair);
    // bonds broken this step: the ledger's stored energy follows the trial bond force, the
    // elements feel the contact force: half the difference times the step's increment
    for (const rockdem::BreakEvent& ev : sim.breaks) {
      const int i = ev.i, j = ev.j;
      const Vec3 d = U[j] - U[i], dp = Up[j] - Up[i];
      const Vec3 nn = d / d.norm();
      const double dn = d.norm() - dp.dot(nn);
      const double fn_c = std::max(0.0, m.kn * (2 * r0 - d.norm()));
      out.break_term += -0.5 * (ev.fn - fn_c) * dn;
      if (fn_c <= 0.0) {  // apart: the trial shear force is dropped too (bounded, not signed)
        const Vec3 a = (Ph[i] - Php[i]) + (Ph[j] - Php[j]);
        out.break_shear_bound += 0.5 * ev.fs * (d - dp - dn * nn - r0 * a.cross(nn)).norm();
      }
    }
    for (int w = 0; w < 2; ++w) {
      const Vec3 e(0, 0, sim.walls[w].outward);
      for (std::size_t k = 0; k < ne; ++k) {
        const Vec3 du = U[k] - Up[k], dphi = Ph[k] - Php[k];
        const double gap = e.z() * (wall_z[w] - U[k].z());
        if (r0 - gap <= 0.0) {
          prev_wall[w][k] = Damper{};
          continue;
        }
        const double dgap = e.z() * (dzw[w] - du.z());
        Vec3 slip = -(du + r0 * dphi.cross(e));
        slip -= slip.dot(e) * e;
        const Damper f{(anw * dgap / dt) * e, (asw / dt) * slip, e};
        const Damper& fp = prev_wall[w][k];
        out.damper_lag += 0.5 * ((f.fn - fp.fn).dot(dgap * e) + (f.fs - fp.fs).dot(slip));
        prev_wall[w][k] = f;
        const auto& C = sim.wall_contacts[w];
        const double lim = cfg.walls.mu * C.fn[k];
        if (lim <= 0.0 || C.fs[k].norm() < lim * (1 - 1e-9)) continue;
        const Vec3 t = C.fs[k] / C.fs[k].norm();
        const double c = ksw * t.dot(slip), f0 = wfs_prev[w][k];
        const double trial = c + std::sqrt(std::max(0.0, c * c - ksw * ksw * slip.squaredNorm() + f0 * f0));
        out.friction_excess += 0.5 * (trial - lim) * t.dot(slip);
      }
    }
    const rockdem::Observation o = rockdem::observe(sim);
    const rockdem::Ledger L = rockdem::ledger(sim);
    out.wall_work = L.wall_work;
    out.friction = L.friction;
    out.raw = o.kinetic_translation + o.kinetic_rotation + o.elastic_stored + L.viscous +
              L.friction + L.released - L.wall_work;
    // leapfrog: KE(t + dt/2) = sum over steps of F(t_n) . (du_n + du_{n+1})/2; the last half
    // increment, and the wall work's F(t_N) dz/2 ahead of the stored energy at t_N
    double bk = 0.0;
    for (std::size_t k = 0; k < ne; ++k)
      bk += 0.5 * (sim.el.force[k].dot(sim.el.u[k] - sim.el.u_prev[k]) +
                   sim.el.moment[k].dot(sim.el.phi[k] - sim.el.phi_prev[k]));
    out.boundary = bk - 0.5 * (o.force_top * std::fabs(dzw[1]) + o.force_bottom * std::fabs(dzw[0]));
    if (out.first_break < 0 && o.intact_bonds < static_cast<long>(blk.bonds.size())) out.first_break = n;
    if (n == probe) {
      out.residual_at_probe = out.raw - out.boundary;
      out.exact_at_probe = out.exact();
      out.raw_at_probe = out.raw;
      out.viscous_at_probe = L.viscous;
      out.W_at_probe = out.wall_work;
    }
  }
  return out;
}

void checks(verif::Check& check, const rockdem::CaseConfig& base) {
  rockdem::CaseConfig cfg = base;
  cfg.loading.strain_rate = check.param("strain_rate");
  const std::array<int, 3> grid = check.grid("grid");
  const double T = check.param("T"), t_probe = check.param("t_probe");
  const auto t0 = std::chrono::steady_clock::now();
  std::array<Energies, 3> r;
  for (int k = 0; k < 3; ++k) {
    rockdem::CaseConfig c = cfg;
    c.loading.dt = cfg.loading.dt / (1 << k);
    r[k] = run(c, grid, T, t_probe);
    std::printf("dt/%d: W %.5g ledger residual %.4e = boundary %.4e + friction excess %.4e + "
                "damper lag %.4e + breaks %.4e + rest %.4e; probe (t = %g s) W %.5g residual "
                "%.4e rest %.3e; first break step %ld; max turn %.3g rad/step\n",
                1 << k, r[k].wall_work, r[k].raw, r[k].boundary, r[k].friction_excess,
                r[k].damper_lag, r[k].break_term, r[k].exact(), t_probe, r[k].W_at_probe,
                r[k].raw_at_probe, r[k].exact_at_probe, r[k].first_break, r[k].max_turn);
    if (r[k].first_break * c.loading.dt <= t_probe) std::printf("probe is not before the first break\n");
  }
  std::printf("runs: %.2f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (int k = 0; k < 3; ++k) {
    const std::string s = "_dt" + std::to_string(1 << k);
    check.compare("closure_pre_break" + s, r[k].exact_at_probe / r[k].W_at_probe);
    check.compare("closure_through_break" + s, r[k].exact() / r[k].wall_work);
  }
  for (int k = 0; k < 2; ++k) {
    const std::string s = "_" + std::to_string(1 << k) + std::to_string(2 << k);
    check.compare("ledger_order_pre_break" + s, std::log2(r[k].raw_at_probe / r[k + 1].raw_at_probe));
    check.compare("ledger_order_through_break" + s, std::log2(r[k].raw / r[k + 1].raw));
  }
  // held rotations (case 16): the held elements' moments do no work and their rotational
  // kinetic energy is zero, so the same derived terms close the ledger
  // and the bond moments: their energy is stored, their dampers' work viscous, a broken bond's
  // moment energy released (bond_moment_law.hpp): the same terms close the ledger
  for (const auto held : {rockdem::RotationConstraint::held_while_bonded,
                          rockdem::RotationConstraint::held_until_first_break,
                          rockdem::RotationConstraint::bond_moment}) {
    rockdem::CaseConfig c = cfg;
    c.model.rotation_constraint = held;
    const Energies h = run(c, grid, T, t_probe);
    const std::string s = std::string("_") + rockdem::to_string(held);
    std::printf("%s: W %.5g ledger residual %.4e, rest %.4e; first break step %ld\n",
                rockdem::to_string(held), h.wall_work, h.raw, h.exact(), h.first_break);
    check.compare("closure_pre_break" + s, h.exact_at_probe / h.W_at_probe);
    check.compare("closure_through_break" + s, h.exact() / h.wall_work);
  }
  // negative controls on the finest run: the friction term 1% too large, or left out; the
  // damper term 1% too large before any break
  const Energies& f = r[2];
  check.control("closure_through_break_dt4", (f.exact() + 0.01 * f.friction) / f.wall_work);
  check.control("closure_through_break_dt4", (f.exact() - f.friction) / f.wall_work);
  check.control("closure_pre_break_dt4", (f.exact_at_probe + 0.01 * f.viscous_at_probe) / f.W_at_probe);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "10_energy_ledger", checks); }
