// contact_search.hpp: candidate pairs closer than a cutoff, for contacts that appear after
// fracture. The cell list is what runs; the brute-force search is kept for tests.
// Both return pairs (i, j), i < j, |u_j - u_i| < cutoff, sorted.
#pragma once
#include <utility>
#include <vector>

#include "rockdem/kernel/state.hpp"

namespace rockdem {

std::vector<std::pair<int, int>> pairs_within_cells(const Array<Vec3>& u, double cutoff);
std::vector<std::pair<int, int>> pairs_within_brute_force(const Array<Vec3>& u,
                                                          double cutoff);

}  // namespace rockdem
