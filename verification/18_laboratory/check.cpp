// Case 18: the laboratory's tests (loading.test, sample.shape = "disc"; MODEL.md, "The
// laboratory's tests") against the static equilibrium of the same linear spring network with
// the same boundary, assembled here from the bond and wall energies (as case 13) and solved
// with Eigen's ConjugateGradient: the confined block's lateral strains under p, its Poisson's
// ratio under the platens; the held end layers' modulus in tension; the disc's load-displacement
// slope and the stress at its centre, also against Hondros' point-load field (README.md).
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <vector>

#include "rockdem/model/sample.hpp"
#include "verify.hpp"

using rockdem::Vec3;

namespace {

const double kPi = std::acos(-1.0);

Eigen::Matrix3d cross_matrix(const Vec3& a) {  // cross_matrix(a) * x = a x x
  Eigen::Matrix3d c;
  c << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return c;
}

struct Springs {  // the static model's constants (from expected.json, not from the library)
  double r0, kn, ks, kw, ksw;
};

// The boundary of a static problem. Walls: the end layers' wall springs (normal kw, sticking
// shear ksw; case 13) with the walls displaced by w_bottom, w_top along z. Held: the end layers'
// six degrees of freedom held by penalty springs (penalty x kn) at u_z = w_bottom, w_top,
// everything else zero. Plus external forces on the elements (the membrane). With sliding
// walls the x, y translations and the spin about z are free, with no walls every rigid mode:
// the loads are balanced, so the system is consistent and CG converges to a solution (the
// strains do not see the rigid modes).
struct Boundary {
  bool held = false;
  bool sliding = false;  // walls: no shear springs (the contacts slide: Coulomb's mu fn ~ 0)
  bool no_walls = false;  // no end-layer springs at all (the sample floats in the membrane)
  double w_bottom = 0.0, w_top = 0.0;
  std::vector<Vec3> force;  // per element, or empty
};

struct Solution {
  Eigen::VectorXd q;             // 6 per element: u, phi
  double top_force = 0.0;        // compressive force of the top wall / platen, N
  double residual = 0.0;
};

// Degrees of freedom and springs as in case 13 (its README): bond i-j with n from i to j,
// e = n.du, s = P du + r0 n x (phi_i + phi_j), energy kn/2 e^2 + ks/2 |s|^2; wall contact with
// outward normal o: g = o (u_z - w), t = P_o (u + r0 phi x o), energy kw/2 g^2 + ksw/2 |t|^2.
Solution solve(const rockdem::Simulation& sim, const Springs& k, const Boundary& bc) {
  const auto& x = sim.el.u;
  const int ne = static_cast<int>(x.size());
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(6 * ne);
  for (std::size_t b = 0; b < sim.pairs.bonds_initial; ++b) {
    const int i = sim.pairs.i[b], j = sim.pairs.j[b];
    const Vec3 n = (x[j] - x[i]).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    Eigen::Matrix<double, 1, 12> bn;
    bn << -n.transpose(), 0, 0, 0, n.transpose(), 0, 0, 0;
    Eigen::Matrix<double, 3, 12> bs;
    bs << -P, k.r0 * cross_matrix(n), P, k.r0 * cross_matrix(n);
    const Eigen::Matrix<double, 12, 12> kb = k.kn * bn.transpose() * bn + k.ks * bs.transpose() * bs;
    const int base[2] = {6 * i, 6 * j};
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        if (kb(r, c) != 0.0) trip.emplace_back(base[r / 6] + r % 6, base[c / 6] + c % 6, kb(r, c));
  }
  const double penalty = 1e6 * k.kn;
  auto end_layer = [&](int e, double o, double w) {
    if (bc.no_walls) return;
    if (bc.held) {
      for (int d = 0; d < 6; ++d) trip.emplace_back(6 * e + d, 6 * e + d, penalty);
      f[6 * e + 2] += penalty * w;
      return;
    }
    const Vec3 ov(0, 0, o);
    const Eigen::Matrix3d Po = Eigen::Matrix3d::Identity() - ov * ov.transpose();
    Eigen::Matrix<double, 3, 6> bt;
    bt << Po, -k.r0 * Po * cross_matrix(ov);
    Eigen::Matrix<double, 6, 6> kw = (bc.sliding ? 0.0 : k.ksw) * bt.transpose() * bt;
    kw(2, 2) += k.kw;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c)
        if (kw(r, c) != 0.0) trip.emplace_back(6 * e + r, 6 * e + c, kw(r, c));
    f[6 * e + 2] += k.kw * w;
  };
  for (int e : sim.ref.top_layer) end_layer(e, +1.0, bc.w_top);
  for (int e : sim.ref.bottom_layer) end_layer(e, -1.0, bc.w_bottom);
  for (std::size_t e = 0; e < bc.force.size(); ++e) f.segment<3>(6 * e) += Eigen::Vector3d(bc.force[e]);
  Eigen::SparseMatrix<double> K(6 * ne, 6 * ne);
  K.setFromTriplets(trip.begin(), trip.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-13);
  cg.setMaxIterations(100000);
  cg.compute(K);
  Solution s;
  s.q = cg.solve(f);
  s.residual = (K * s.q - f).norm() / f.norm();
  for (int e : sim.ref.top_layer)  // the force the wall / platen exerts on the layer, -z
    s.top_force += bc.held ? penalty * (s.q[6 * e + 2] - bc.w_top) : k.kw * (s.q[6 * e + 2] - bc.w_top);
  return s;
}

// Displacement of element e in a solution
Vec3 disp(const Solution& s, int e) { return Vec3(s.q.segment<3>(6 * e)); }

// The lateral strains of a solution, as the library's (lateral_strains: the faces' mean centres)
std::array<double, 2> lateral(const rockdem::Simulation& sim, const Solution& s) {
  std::array<double, 2> e{};
  for (int a = 0; a < 2; ++a) {
    double mean[2] = {0.0, 0.0};
    for (int side = 0; side < 2; ++side) {
      for (int el : sim.ref.lateral_faces[2 * a + side]) mean[side] += disp(s, el)[a];
      mean[side] /= static_cast<double>(sim.ref.lateral_faces[2 * a + side].size());
    }
    e[a] = -(mean[1] - mean[0]) / sim.ref.lateral0[a];
  }
  return e;
}

// The membrane's forces at p on the six faces at t = 0 (the library's load_membrane at the
// initial geometry): p times the face's envelope area over its elements, inward
std::vector<Vec3> membrane(const rockdem::Simulation& sim, double p) {
  std::vector<Vec3> f(sim.el.size(), Vec3::Zero());
  const double r0 = sim.cfg.material.r0, height = sim.ref.gap0;
  const std::vector<int>* faces[6] = {&sim.ref.lateral_faces[0], &sim.ref.lateral_faces[1], &sim.ref.lateral_faces[2],
                                      &sim.ref.lateral_faces[3], &sim.ref.bottom_layer, &sim.ref.top_layer};
  for (int face = 0; face < 6; ++face) {
    const int a = face / 2;
    const double area = a == 2 ? (sim.ref.lateral0[0] + 2.0 * r0) * (sim.ref.lateral0[1] + 2.0 * r0)
                               : (sim.ref.lateral0[1 - a] + 2.0 * r0) * height;
    const double each = p * area / static_cast<double>(faces[face]->size());
    for (int e : *faces[face]) f[e][a] += face % 2 == 0 ? each : -each;
  }
  return f;
}

// The end-layer strain of a solution, as the library's (compression positive)
double end_layers(const rockdem::Simulation& sim, const Solution& s) {
  double top = 0.0, bottom = 0.0;
  for (int e : sim.ref.top_layer) top += disp(s, e).z();
  for (int e : sim.ref.bottom_layer) bottom += disp(s, e).z();
  return -(top / sim.ref.top_layer.size() - bottom / sim.ref.bottom_layer.size()) / sim.ref.layers0;
}

// The mean stress (tension positive) over the elements within `radius` of the disc's centre in
// the x-z plane, by Love's formula: sigma = (1 / V) sum over the pairs (x_j - x_i) (x) f_on_i, a
// pair with one element inside counted half, V = 4 sqrt(2) r0^3 per element (the fcc lattice's
// volume per site). `pair_force(b)` gives the force on i of bond b.
Eigen::Matrix3d love_stress(const rockdem::Simulation& sim, const Vec3& centre, double radius,
                            const std::function<Vec3(std::size_t)>& pair_force, int* count = nullptr) {
  auto inside = [&](int e) { return std::hypot(sim.el.u[e].x() - centre.x(), sim.el.u[e].z() - centre.z()) <= radius; };
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  int n = 0;
  for (std::size_t e = 0; e < sim.el.size(); ++e) n += inside(static_cast<int>(e));
  for (std::size_t b = 0; b < sim.pairs.bonds_initial; ++b) {
    const int i = sim.pairs.i[b], j = sim.pairs.j[b];
    const double w = 0.5 * (inside(i) + inside(j));
    if (w == 0.0) continue;
    sum += w * (sim.el.u[j] - sim.el.u[i]) * pair_force(b).transpose();
  }
  if (count) *count = n;
  const double r0 = sim.cfg.material.r0;
  return sum / (n * 4.0 * std::sqrt(2.0) * r0 * r0 * r0);
}

// Hondros' point-load field (Frocht's closed form: two Flamant solutions and a uniform tension)
// of a disc of diameter D and thickness t under P across the z diameter: sigma_xx at (x, z) from
// the centre, tension positive. At the centre 2 P / (pi D t).
double hondros_sxx(double x, double z, double D, double t, double P) {
  const double R = 0.5 * D;
  double s = 2.0 * P / (kPi * D * t);
  for (double zc : {R, -R}) {  // the loads at (0, +-R), pointing into the disc
    const double dx = x, dz = z - zc, r2 = dx * dx + dz * dz;
    s -= 2.0 * P / (kPi * t) * dx * dx * std::fabs(dz) / (r2 * r2);
  }
  return s;
}

void checks(verif::Check& check, const rockdem::CaseConfig& base) {
  const Springs k{base.material.r0, base.material.kn, base.material.ks,
                  base.walls.stiffness_factor * base.material.kn, base.walls.stiffness_factor * base.material.ks};
  const double off = check.param("control_stiffness");  // the controls' stiffness error
  const Springs k_off{k.r0, k.kn * (1 + off), k.ks * (1 + off), k.kw * (1 + off), k.ksw * (1 + off)};
  const std::array<int, 3> grid{static_cast<int>(check.param("grid_x")), static_cast<int>(check.param("grid_x")),
                                static_cast<int>(check.param("grid_z"))};

  // --- confined: p ramped on all six faces, the platens following the end layers untouched;
  // then the platens close
  {
    rockdem::CaseConfig cfg = base;
    cfg.sample.grid = grid;
    cfg.loading.test = rockdem::LabTest::confined;
    cfg.walls.mu = 0.0;  // frictionless platens: the end contacts slide, a linear problem (README)
    const double p = check.param("pressure");
    cfg.loading.confining_pressure = p;
    cfg.loading.confining_ramp = check.param("ramp");
    cfg.loading.strain_rate = check.param("strain_rate");
    const double rate = cfg.loading.strain_rate;
    rockdem::Simulation sim = rockdem::make_simulation(cfg);
    const long ramp = cfg.loading.ramp_steps();
    long broken = 0;
    double platen_force = 0.0;  // largest |force| of either platen during the ramp, N
    for (long n = 0; n < ramp; ++n) {
      rockdem::advance(sim);
      broken += static_cast<long>(sim.breaks.size());
      const rockdem::Observation o = rockdem::observe(sim);
      platen_force = std::max({platen_force, std::fabs(o.force_top), std::fabs(o.force_bottom)});
    }
    // the membrane's total force on each face over p times the face's area now (from positions)
    double worst_face = 0.0;
    {
      rockdem::Simulation probe = sim;
      rockdem::load_membrane(probe);
      const double r0 = cfg.material.r0, height = probe.walls[1].z - probe.walls[0].z;
      auto mean = [&](int face, int a) {
        double m = 0.0;
        for (int e : probe.ref.lateral_faces[face]) m += probe.el.u[e][a];
        return m / static_cast<double>(probe.ref.lateral_faces[face].size());
      };
      const double span[2] = {mean(1, 0) - mean(0, 0), mean(3, 1) - mean(2, 1)};
      const std::vector<int>* faces[6] = {&probe.ref.lateral_faces[0], &probe.ref.lateral_faces[1],
                                          &probe.ref.lateral_faces[2], &probe.ref.lateral_faces[3],
                                          &probe.ref.bottom_layer, &probe.ref.top_layer};
      for (int face = 0; face < 6; ++face) {
        const int a = face / 2;
        const double area = a == 2 ? (span[0] + 2.0 * r0) * (span[1] + 2.0 * r0) : (span[1 - a] + 2.0 * r0) * height;
        double sum = 0.0;
        for (int e : *faces[face]) sum += std::fabs(probe.membrane[e][a]);
        // an edge element carries both faces' forces, each along its own axis: counted once here
        worst_face = std::max(worst_face, std::fabs(sum / (p * area) - 1.0));
      }
    }
    const rockdem::Observation ob = rockdem::observe(sim);
    Boundary floating{false, false, true, 0.0, 0.0, membrane(sim, p)};
    const Solution st = solve(sim, k, floating), st_off = solve(sim, k_off, floating);
    const auto lat = lateral(sim, st), lat_off = lateral(sim, st_off);
    const double ax = end_layers(sim, st), ax_off = end_layers(sim, st_off);
    const double c11 = 2.0 * k.kn / (std::sqrt(2.0) * k.r0);  // the bulk's C11 (README)
    std::printf("confined: %zu elements, p = %.4g Pa; lateral strain dynamic %.6e %.6e, static %.6e %.6e; "
                "axial (end layers) dynamic %.6e static %.6e; bulk p / C11 %.6e; residual %.2e\n",
                sim.el.size(), p, ob.strain_lateral_x, ob.strain_lateral_y, lat[0], lat[1],
                ob.strain_end_layers, ax, p / c11, st.residual);
    check.compare("confined_bonds_broken", static_cast<double>(broken));
    check.compare("confined_platen_force_during_ramp", platen_force);
    check.compare("confined_membrane_force_over_p_area", worst_face);
    check.compare("confined_static_residual", st.residual);
    check.compare("confined_lateral_x_ratio", ob.strain_lateral_x / lat[0]);
    check.compare("confined_lateral_y_ratio", ob.strain_lateral_y / lat[1]);
    check.compare("confined_axial_ratio", ob.strain_end_layers / ax);
    check.control("confined_lateral_x_ratio", ob.strain_lateral_x / lat_off[0]);
    check.control("confined_lateral_y_ratio", ob.strain_lateral_y / lat_off[1]);
    check.control("confined_axial_ratio", ob.strain_end_layers / ax_off);

    // then the platens: Poisson's ratio of the elastic part against the static one (the
    // response to a platen displacement alone, by linearity)
    std::vector<double> axial, lat_mean;
    double lateral_p_dev = 0.0;  // largest |applied lateral stress - p| while the platens load, Pa
    const long load_steps = std::lround(check.param("axial_strain") / (rate * cfg.loading.dt));
    const std::array<double, 2> l0{ob.strain_lateral_x, ob.strain_lateral_y};
    const double a0 = ob.strain_wall_gap;
    for (long n = 0; n < load_steps; ++n) {
      rockdem::advance(sim);
      broken += static_cast<long>(sim.breaks.size());
      if (n > load_steps / 5 && n % 50 == 0) {
        const rockdem::Observation o = rockdem::observe(sim);
        lateral_p_dev = std::max(lateral_p_dev, std::fabs(o.stress_lateral - p));
        axial.push_back(o.strain_wall_gap - a0);
        lat_mean.push_back(0.5 * (o.strain_lateral_x - l0[0] + o.strain_lateral_y - l0[1]));
      }
    }
    const double nu_dyn = -verif::line_fit(axial, lat_mean).slope;
    const Solution sw = solve(sim, k, Boundary{false, true, false, 0.5 * sim.ref.gap0, -0.5 * sim.ref.gap0, {}});
    const auto lw = lateral(sim, sw);
    const double nu_static = -0.5 * (lw[0] + lw[1]);  // per unit wall-gap strain
    std::printf("confined, platens: Poisson's ratio dynamic %.6f static %.6f\n", nu_dyn, nu_static);
    check.compare("confined_loading_bonds_broken", static_cast<double>(broken));
    check.compare("confined_lateral_stress_deviation", lateral_p_dev);
    check.compare("confined_poisson_difference", nu_dyn - nu_static);
  }

  // --- direct tension: the end layers held by the platens and pulled apart
  {
    rockdem::CaseConfig cfg = base;
    cfg.sample.grid = grid;
    cfg.loading.test = rockdem::LabTest::tension;
    cfg.loading.strain_rate = check.param("strain_rate");
    rockdem::Simulation sim = rockdem::make_simulation(cfg);
    const long steps = std::lround(check.param("tension_strain") / (cfg.loading.strain_rate * cfg.loading.dt));
    std::vector<double> strain, stress;
    long broken = 0;
    for (long n = 0; n < steps; ++n) {
      rockdem::advance(sim);
      broken += static_cast<long>(sim.breaks.size());
      if (n > steps / 5 && n % 50 == 0) {
        const rockdem::Observation o = rockdem::observe(sim);
        strain.push_back(-o.strain_wall_gap);
        stress.push_back(-o.force_top / sim.ref.area_envelope);
      }
    }
    const double slope = verif::line_fit(strain, stress).slope;
    // unit tensile strain of the wall gap: the platens apart by gap0 in all
    const Solution st = solve(sim, k, Boundary{true, false, false, -0.5 * sim.ref.gap0, 0.5 * sim.ref.gap0, {}});
    const Solution st_off = solve(sim, k_off, Boundary{true, false, false, -0.5 * sim.ref.gap0, 0.5 * sim.ref.gap0, {}});
    const double e_static = -st.top_force / sim.ref.area_envelope, e_off = -st_off.top_force / sim.ref.area_envelope;
    std::printf("tension: modulus dynamic %.6e static %.6e Pa (bulk C11 %.6e)\n", slope, e_static,
                2.0 * k.kn / (std::sqrt(2.0) * k.r0));
    check.compare("tension_bonds_broken", static_cast<double>(broken));
    check.compare("tension_modulus_ratio", slope / e_static);
    check.control("tension_modulus_ratio", slope / e_off);
  }

  // --- the Brazilian disc between the platens
  {
    rockdem::CaseConfig cfg = base;
    cfg.sample.shape = rockdem::SampleShape::disc;
    cfg.sample.diameter = check.param("disc_diameter");
    cfg.sample.thickness = check.param("disc_thickness");
    cfg.sample.grid = rockdem::Sample::disc_grid(cfg.sample.diameter, cfg.sample.thickness, cfg.material.r0);
    cfg.loading.strain_rate = check.param("strain_rate");
    rockdem::Simulation sim = rockdem::make_simulation(cfg);
    const long steps = std::lround(check.param("disc_strain") / (cfg.loading.strain_rate * cfg.loading.dt));
    std::vector<double> disp_z, load;
    long broken = 0;
    for (long n = 0; n < steps; ++n) {
      rockdem::advance(sim);
      broken += static_cast<long>(sim.breaks.size());
      if (n > steps / 5 && n % 50 == 0) {
        const rockdem::Observation o = rockdem::observe(sim);
        disp_z.push_back(o.strain_wall_gap * sim.ref.gap0);
        load.push_back(o.force_top);
      }
    }
    const double slope = verif::line_fit(disp_z, load).slope;  // N/m
    const Solution st = solve(sim, k, Boundary{false, false, false, 0.5 * sim.ref.gap0, -0.5 * sim.ref.gap0, {}});
    const Solution st_off = solve(sim, k_off, Boundary{false, false, false, 0.5 * sim.ref.gap0, -0.5 * sim.ref.gap0, {}});
    const double static_slope = st.top_force / sim.ref.gap0, off_slope = st_off.top_force / sim.ref.gap0;
    // the centre stress, static (forces of the linear springs) and dynamic (the bonds' forces),
    // each over the load that goes with it
    const double r0 = cfg.material.r0, site = r0 * std::sqrt(2.0);
    const Vec3 centre(0.5 * (cfg.sample.grid[0] - 1) * site, 0.0, 0.5 * (cfg.sample.grid[2] - 1) * site);
    const double radius = check.param("centre_radius_over_d") * cfg.sample.diameter;
    auto static_force = [&](std::size_t b) {
      const int i = sim.pairs.i[b], j = sim.pairs.j[b];
      const Vec3 n = (sim.el.u[j] - sim.el.u[i]).normalized();
      const Vec3 du = disp(st, j) - disp(st, i), Phi = Vec3(st.q.segment<3>(6 * i + 3) + st.q.segment<3>(6 * j + 3));
      const double fn = -k.kn * n.dot(du);
      const Vec3 fs = k.ks * (du - n.dot(du) * n + k.r0 * n.cross(Phi));
      return Vec3(-fn * n + fs);
    };
    auto dynamic_force = [&](std::size_t b) {
      const Vec3 n = (sim.el.u[sim.pairs.j[b]] - sim.el.u[sim.pairs.i[b]]).normalized();
      return Vec3(-sim.pairs.fn[b] * n + sim.pairs.fs[b]);
    };
    int inside = 0;
    // the static solution is the linear network at the undeformed positions: its stress from
    // the t = 0 geometry (the dynamic state has moved by the strain, O(1e-3), negligible)
    const double P_static = st.top_force, P_dyn = rockdem::observe(sim).force_top;
    const double sxx_static = love_stress(sim, centre, radius, static_force, &inside)(0, 0);
    const double sxx_dyn = love_stress(sim, centre, radius, dynamic_force)(0, 0);
    // Hondros' field averaged over the same elements; the line load over the lattice's own
    // thickness (ny layers of r0 sqrt 2 each, the volume Love's formula divides by), D the
    // envelope's diameter
    const double t_lattice = cfg.sample.grid[1] * site, D = 2.0 * (0.5 * cfg.sample.diameter);
    double sxx_hondros = 0.0;
    int m = 0;
    for (const Vec3& x : sim.el.u)
      if (std::hypot(x.x() - centre.x(), x.z() - centre.z()) <= radius) {
        sxx_hondros += hondros_sxx(x.x() - centre.x(), x.z() - centre.z(), D, t_lattice, 1.0);
        ++m;
      }
    sxx_hondros /= m;
    const double alpha = check.param("control_arc") / 2.0;  // the control: a load spread over 2 alpha
    const double sxx_arc = sxx_hondros * std::sin(2.0 * alpha) / (2.0 * alpha);
    std::printf("disc: %zu elements, %d in the centre region; slope dynamic %.6e static %.6e N/m; "
                "centre sigma_xx / P: static %.6e dynamic %.6e Hondros %.6e (point value 2/(pi D t) %.6e)\n",
                sim.el.size(), inside, slope, static_slope, sxx_static / P_static, sxx_dyn / P_dyn,
                sxx_hondros, 2.0 / (kPi * D * t_lattice));
    check.compare("disc_bonds_broken", static_cast<double>(broken));
    check.compare("disc_slope_ratio", slope / static_slope);
    check.control("disc_slope_ratio", slope / off_slope);
    check.compare("disc_centre_static_over_hondros", sxx_static / P_static / sxx_hondros);
    check.compare("disc_centre_dynamic_over_static", (sxx_dyn / P_dyn) / (sxx_static / P_static));
    check.control("disc_centre_static_over_hondros", sxx_static / P_static / sxx_arc);
  }
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "18_laboratory", checks); }
