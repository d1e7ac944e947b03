#include "rockdem/analysis/clusters.hpp"

#include <algorithm>
#include <numeric>

namespace rockdem {

std::vector<int> bonded_clusters(std::size_t n, const Pairs& pairs) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t p = 0; p < pairs.bonds_initial; ++p)
    if (pairs.state[p] == PairState::bonded) {
      const int a = root(pairs.i[p]), b = root(pairs.j[p]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> size(n, 0);
  for (std::size_t e = 0; e < n; ++e) ++size[root(static_cast<int>(e))];
  std::vector<int> roots;
  for (std::size_t e = 0; e < n; ++e)
    if (root(static_cast<int>(e)) == static_cast<int>(e)) roots.push_back(static_cast<int>(e));
  std::stable_sort(roots.begin(), roots.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> rank(n, -1), id(n);
  for (std::size_t k = 0; k < roots.size(); ++k) rank[roots[k]] = static_cast<int>(k);
  for (std::size_t e = 0; e < n; ++e) id[e] = rank[root(static_cast<int>(e))];
  return id;
}

}  // namespace rockdem
