// stability.hpp: a guaranteed-stable time step for the undamped leapfrog scheme.
//
// Leapfrog is stable for dt < 2 / w_max, w_max^2 the largest eigenvalue of M^-1 K. We bound
// that eigenvalue by Gershgorin's theorem on M^-1/2 K M^-1/2, with K the stiffness of the
// t = 0 bond network and wall contacts over the six degrees of freedom of each element
// (translation with m0, rotation with I0), the shear slip including rotations at the contact
// point (the stiffest reading; contacts after fracture couple rotations that way). The bound
// is conservative: the true limit (an eigenvalue solve, verification/) is larger.
#pragma once
#include <utility>
#include <vector>

#include "case_config.hpp"
#include "state.hpp"

namespace rockdem {

// Upper bound on w_max^2, 1/s^2.
double gershgorin_omega2(const std::vector<Vec3>& positions,
                         const std::vector<std::pair<int, int>>& bonds, const Material& m,
                         const Walls& w, const std::vector<int>& wall_elements);

// 2 / sqrt(gershgorin_omega2) for the case's own sample, s.
double stable_time_step(const CaseConfig& cfg);

}  // namespace rockdem
