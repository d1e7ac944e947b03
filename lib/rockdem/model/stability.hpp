// stability.hpp: the largest stable time step of the damped leapfrog scheme (MODEL.md,
// "Time integration", stability).
//
// The dampers of eq. (20) use the last step's increments, so a mode x'' + c x' + w^2 x = 0
// is stepped as x+ - 2x + x- = -(w dt)^2 x - c dt (x - x-), stable iff
//     (w dt)^2 + 2 c dt < 4                       (Jury criterion; MODEL.md derives it).
// For the whole network the scheme is stable if dt^2 M^-1 K + 2 dt M^-1 C < 4 (as symmetric
// forms); with w_max^2 and c_max the largest eigenvalues of M^-1 K and M^-1 C of the t = 0
// bond network and wall contacts (six dofs per element, m0 and I0; Lanczos on
// M^-1/2 K M^-1/2 and M^-1/2 C M^-1/2), the step bound is the positive root of
//     w_max^2 dt^2 + 2 c_max dt = 4:
// safe in general, and the exact limit when C = r K (one ratio a/k for every damper, as in
// Table 2: h = 0.2 throughout, kn = ks, kr = 2 r0 ks), where c_max = r w_max^2.
// Every pair is taken with the rotation term of the contact point (the stiffest reading, and
// the one contacts use after fracture).
#pragma once
#include <utility>
#include <string>
#include <vector>

#include "rockdem/model/case_config.hpp"
#include "rockdem/model/state.hpp"

namespace rockdem {

// An element touching a wall; `normal` is the unit vector from its centre toward the wall.
struct WallTouch {
  int element;
  Vec3 normal;
};

struct StabilityBound {
  double omega2_max;    // largest eigenvalue of M^-1 K, 1/s^2
  double damping_rate;  // c_max, largest eigenvalue of M^-1 C, 1/s
  double undamped_dt;   // 2 / w_max, s
  double dt;            // positive root of omega2_max dt^2 + 2 damping_rate dt = 4, s
  int iterations;       // Lanczos steps taken, both solves
};

// The bound for any arrangement: `bonds` all intact, `walls` the wall contacts; with the bonds'
// moments where `bond_moments` (model.rotation_constraint = "bond_moment").
StabilityBound stability_bound(const std::vector<Vec3>& positions,
                               const std::vector<std::pair<int, int>>& bonds, const Material& m,
                               const Walls& w, const std::vector<WallTouch>& walls,
                               bool bond_moments = false);

// For the case's material and walls and a sample of it, its end layers on the walls.
StabilityBound stability_bound(const CaseConfig& cfg, const std::vector<Vec3>& positions,
                               const std::vector<std::pair<int, int>>& bonds);
// "loading.time_step: ... is above the stability bound ..." when the case's time step exceeds
// `bound`, else "" (the command line and the Python module each say how to run anyway).
std::string time_step_refusal(const CaseConfig& cfg, double bound);
// For the case's own sample (sample.shape).
StabilityBound stability_bound(const CaseConfig& cfg);
inline double stable_time_step(const CaseConfig& cfg) { return stability_bound(cfg).dt; }

}  // namespace rockdem
