// case_config.hpp: every input of a run, with SI units, and the paper's ambiguities as enums.
//
// Values of the paper's Table 2 live in cases/*.toml; this header only names them.
// Derived quantities (eqs. 15-17, I0) are computed here, in one place.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace rockdem {

// How element rotations enter the shear slip (MODEL.md, "eqs. 6, 9, 11").
enum class RotationSlip {
  contact_point,      // default: slip of the contact point, -r0 (dphi_i + dphi_j) x n, every pair
  unbonded_only,      // "connected -> no rotation": bonds ignore rotations, contacts use contact_point
  relative_rotation,  // eq. 6 literally: -r0 (dphi_j - dphi_i) x n, contacts only
};
// Whether a bonded element may rotate (MODEL.md, "constrained rotation"): the paper's
// "Provided that elements are connected to each other, no rotation occurs".
enum class RotationConstraint {
  none,                    // every element rotates under its moment (eq. 1)
  held_while_bonded,       // an element with at least one intact bond does not rotate
  held_until_first_break,  // an element rotates once any of its bonds has broken
  bond_moment,             // every element rotates; an intact bond resists the relative
                           // rotation of its elements with an elastic moment (bond_moment_law.hpp)
};
// Which strain the headline numbers use (both are always recorded).
enum class StrainDefinition { wall_gap, end_layers };
// Which area divides the wall force for the headline numbers (both are always recorded).
enum class StressArea { envelope, centres };
// The sample's outline (sample.hpp): the fcc block of the paper, or a cylinder cut from the
// same lattice (the laboratory's uniaxial specimen), or a disc (a cylinder with its axis along
// y, loaded across a diameter: the Brazilian test).
enum class SampleShape { block, cylinder, disc };
// The laboratory test (MODEL.md, "The laboratory's tests"): the paper's compression between
// the platens; the same with the lateral faces under a confining pressure (a membrane); or the
// end layers held by the platens and pulled apart.
enum class LabTest { compression, confined, tension };

const char* to_string(RotationSlip v);
const char* to_string(RotationConstraint v);
const char* to_string(StrainDefinition v);
const char* to_string(StressArea v);
const char* to_string(SampleShape v);
const char* to_string(LabTest v);

struct Sample {
  SampleShape shape = SampleShape::block;
  std::array<int, 3> grid{15, 15, 37};  // fcc sites per axis: grid points with even index sum
                                        // (a cylinder: the block it is cut from)
  double diameter = 0.0, height = 0.0;  // of a cylinder, m: every sphere lies inside it
  double thickness = 0.0;               // of a disc (along y), m; its diameter is `diameter`
  double weak_fraction = 0.0;           // fraction of bonds whose cohesion is c * U[0,1)
  std::uint64_t weak_seed = 0;          // gsl_rng_mt19937 seed for the weak bonds

  // The fcc sites per axis of the smallest block that holds a cylinder of diameter d and
  // height h: spheres of radius r0 whose centres span d - 2 r0 across and h - 2 r0 up.
  static std::array<int, 3> cylinder_grid(double d, double h, double r0) {
    const double site = r0 * std::sqrt(2.0), slack = 1e-9;  // slack: a span of whole sites
    auto sites = [&](double span) { return static_cast<int>(std::floor(span / site + slack)) + 1; };
    return {sites(d - 2.0 * r0), sites(d - 2.0 * r0), sites(h - 2.0 * r0)};
  }
  // ... of a disc of diameter d (in x and z) and thickness t (along y)
  static std::array<int, 3> disc_grid(double d, double t, double r0) {
    const std::array<int, 3> g = cylinder_grid(d, t, r0);
    return {g[0], g[2], g[1]};
  }
};

struct Material {
  double r0 = 0.05;   // element radius, m
  double m0 = 1.12;   // element mass, kg
  double kn = 1e6;    // normal elastic constant, N/m
  double ks = 1e6;    // shear elastic constant, N/m
  double kr = 1e5;    // rotational elastic constant, N (paper: kr = 2 r0 ks)
  double c = 127.0;   // cohesion, N
  double mu = 0.6;    // coefficient of friction between elements
  double hn = 0.2;    // normal damping factor, 0..1
  double hs = 0.2;    // shear damping factor, 0..1
  double hr = 0.2;    // rotational damping factor, 0..1

  double I0() const { return 0.4 * m0 * r0 * r0; }                  // solid sphere, kg m^2
  double an() const { return 2.0 * hn * std::sqrt(m0 * kn); }       // eq. (15), kg/s
  double as() const { return 2.0 * hs * std::sqrt(m0 * ks); }       // eq. (16), kg/s
  double b() const { return 2.0 * hr * std::sqrt(m0 * r0 * kr / 2.0); }  // eq. (17), kg m/s
  // Stiffness of the rotational part of the slip: eq. (11)'s kr/r0 read as kr/(2 r0) (MODEL.md).
  double ks_rot() const { return kr / (2.0 * r0); }                 // N/m
  // The bond's bending and twisting stiffness under model.rotation_constraint = "bond_moment":
  // the spring kr / (2 r0) spread over a disc of radius r0, times its second moments of area
  // pi r0^4 / 4 and pi r0^4 / 2 (MODEL.md, "bond moment")
  double k_bend() const { return kr * r0 / 8.0; }                    // N m / rad
  double k_twist() const { return kr * r0 / 4.0; }                   // N m / rad
  // their dampers, 2 hr sqrt(I0 k) as eqs. (15)-(17) build theirs
  double c_bend() const { return 2.0 * hr * std::sqrt(I0() * k_bend()); }    // N m s / rad
  double c_twist() const { return 2.0 * hr * std::sqrt(I0() * k_twist()); }  // N m s / rad
};

struct Walls {
  double mu = 0.6;               // wall friction (paper: same as between elements)
  double stiffness_factor = 1.0; // wall contact stiffness = factor * kn (normal), factor * ks (shear)
};

// The constants the pair law uses, derived from a Material once (not per pair and step).
struct PairConstants {
  double r0, kn, ks, ks_rot, mu;
  double an, as, b_over_r0;  // eqs. (15), (16), (17) / r0
  double k_bend, k_twist, c_bend, c_twist;  // the bond moment's springs and dampers
  PairConstants(const Material& m)  // implicit: a law may be called with a Material
      : r0(m.r0), kn(m.kn), ks(m.ks), ks_rot(m.ks_rot()), mu(m.mu), an(m.an()), as(m.as()),
        b_over_r0(m.b() / m.r0), k_bend(m.k_bend()), k_twist(m.k_twist()), c_bend(m.c_bend()),
        c_twist(m.c_twist()) {}
};

// The constants of the wall contact: a flat element with stiffness factor * (kn, ks).
struct WallConstants {
  double r0, kw, ksw, mu, an, as;  // an, as: eqs. (15), (16) with kw, ksw
  WallConstants(const Material& m, const Walls& w)
      : r0(m.r0), kw(w.stiffness_factor * m.kn), ksw(w.stiffness_factor * m.ks), mu(w.mu),
        an(2.0 * m.hn * std::sqrt(m.m0 * kw)), as(2.0 * m.hs * std::sqrt(m.m0 * ksw)) {}
};

struct Loading {
  double strain_rate = 1e-3;   // nominal rate of wall-gap closure / initial gap, 1/s
  double final_strain = 0.010; // run ends when the nominal strain reaches this
  double dt = 1e-4;            // time step, s
  LabTest test = LabTest::compression;
  double confining_pressure = 0.0;  // p of the confined test, Pa
  double confining_ramp = 0.0;      // p rises linearly over this time before the platens move, s

  // steps before the platens move: the confining pressure's ramp
  long ramp_steps() const { return test == LabTest::confined ? std::lround(confining_ramp / dt) : 0; }
};

struct ModelOptions {
  RotationSlip rotation_slip = RotationSlip::contact_point;
  RotationConstraint rotation_constraint = RotationConstraint::none;
  StrainDefinition strain_definition = StrainDefinition::wall_gap;
  StressArea stress_area = StressArea::envelope;
};
// Whether intact bonds carry a moment, and the pairs hold its fields (Pairs::moments)
inline bool holds_bond_moments(const ModelOptions& m) {
  return m.rotation_constraint == RotationConstraint::bond_moment;
}

struct OutputSpec {
  int sample_every = 10;                 // steps between rows of stress_strain.csv
  long checkpoint_every = 10000;         // steps between checkpoints (for --resume)
  std::vector<double> snapshot_strains;  // nominal strains at which VTK snapshots are written
  std::vector<double> snapshot_broken;   // and the fractions of broken bonds at which they are
  std::vector<double> snapshot_drop;     // and the fractions of the peak stress, falling after it
};

struct CaseConfig {
  std::string name = "case";
  Sample sample;
  Material material;
  Walls walls;
  Loading loading;
  ModelOptions model;
  OutputSpec output;

  long total_steps() const {
    return std::lround(loading.final_strain / (loading.strain_rate * loading.dt)) + loading.ramp_steps();
  }
};

}  // namespace rockdem
