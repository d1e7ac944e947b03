// clusters.hpp: connected units of elements joined by intact bonds (the paper's "dislocated
// units", Fig. 3). Ids are ranked by size, 0 the largest; ties by smallest element index.
#pragma once
#include <vector>

#include "rockdem/model/state.hpp"

namespace rockdem {

std::vector<int> bonded_clusters(std::size_t n_elements, const Pairs& pairs);

}  // namespace rockdem
