// sample.hpp: the fcc block of the paper and its bonds.
//
// Sites are the points (a, b, c) * r0 sqrt(2) of a grid with a + b + c even, so that nearest
// neighbours (two indices differing by 1) are 2 r0 apart and the cube axes are x, y, z.
// 15 x 15 x 37 gives the paper's 4163 elements and 22,372 bonds. Elements are numbered in
// spatial order (z, then y, then x), bonds sorted by (i, j).
#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "rockdem/model/case_config.hpp"
#include "rockdem/model/state.hpp"

namespace rockdem {

struct FccBlock {
  std::vector<Vec3> positions;
  std::vector<std::pair<int, int>> bonds;  // i < j, touching pairs
};

FccBlock fcc_block(const std::array<int, 3>& grid, double r0);

// The case's sample (sample.shape): the block of sample.grid, or the cylinder: the sites of
// that block (the smallest holding the cylinder) whose sphere lies inside a cylinder of
// sample.diameter and sample.height about the block's vertical centre line, with their bonds.
FccBlock case_sample(const CaseConfig& cfg);

// The bonds of equal spheres of radius r0 at any centres (a sample cut from the lattice, say):
// every pair whose centre distance is 2 r0 within a relative tolerance `tol`, sorted by (i, j).
// Throws std::invalid_argument naming the first pair closer than 2 r0 (1 - tol): overlapping
// spheres are no sample.
std::vector<std::pair<int, int>> touching_pairs(const std::vector<Vec3>& positions, double r0,
                                                double tol);

// Cohesion of each bond: c, except round(weak_fraction * n) bonds drawn without replacement
// whose cohesion is c * U[0,1). Drawn with GSL's gsl_rng_mt19937 (portable bits).
std::vector<double> bond_cohesions(std::size_t n_bonds, double c, double weak_fraction,
                                   std::uint64_t seed);

}  // namespace rockdem
