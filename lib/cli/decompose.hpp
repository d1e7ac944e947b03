// decompose.hpp: `rockdem decompose` (decompose.cpp).
#pragma once
#include <array>

#include "rockdem/model/case_config.hpp"

// Prints how `processes` bricks (grid {0,0,0}: chosen, decomposition.hpp) divide the sample of
// `cfg` at t = 0: per process its brick, the elements it owns and those of its halo, the pairs it
// evaluates and how many of them cross to another process, its neighbours and the halo bytes
// it receives per step; as JSON with `json`. Throws DecompositionError for a grid that cannot
// be used; returns the exit code.
int decompose_main(const rockdem::CaseConfig& cfg, int processes, std::array<int, 3> grid, bool json);
