#include "rockdem/model/contact_search.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace rockdem {

std::vector<std::pair<int, int>> pairs_within_cells(const Array<Vec3>& u, double cutoff) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(u.size());
  if (n < 2) return out;
  Vec3 lo = u[0], hi = u[0];
  for (const Vec3& p : u) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // cells at least `cutoff` wide; never more cells than ~8 per element (scattered fragments)
  double cell = cutoff;
  auto along = [&](int a) { return std::floor((hi[a] - lo[a]) / cell) + 1.0; };  // in double: no overflow
  while (along(0) * along(1) * along(2) > 8.0 * n + 64) cell *= 2.0;
  auto cells_along = [&](int a) { return static_cast<int>(along(a)); };
  const int cx = cells_along(0), cy = cells_along(1), cz = cells_along(2);
  auto coord = [&](const Vec3& p, int a, int nc) {
    return std::min(nc - 1, static_cast<int>((p[a] - lo[a]) / cell));
  };
  auto cell_of = [&](const Vec3& p) {
    return (static_cast<std::size_t>(coord(p, 2, cz)) * cy + coord(p, 1, cy)) * cx + coord(p, 0, cx);
  };
  const std::size_t ncell = static_cast<std::size_t>(cx) * cy * cz;
  std::vector<std::size_t> cell_at(n);  // each element's cell
  for (int i = 0; i < n; ++i) cell_at[i] = cell_of(u[i]);
  std::vector<int> start(ncell + 1, 0), members(n);
  for (int i = 0; i < n; ++i) ++start[cell_at[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < n; ++i) members[fill[cell_at[i]]++] = i;  // ascending i in each cell

  // each thread a contiguous range of i, its pairs in its own list; the lists joined in order
  // give the pairs sorted, whatever the number of threads
  const double cut2 = cutoff * cutoff;
  std::vector<std::vector<std::pair<int, int>>> part(omp_get_max_threads());
#pragma omp parallel
  {
    std::vector<std::pair<int, int>>& mine = part[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const std::size_t first = mine.size();
      const int ax = static_cast<int>(cell_at[i] % cx), ay = static_cast<int>(cell_at[i] / cx % cy),
                az = static_cast<int>(cell_at[i] / cx / cy);
      for (int z = std::max(0, az - 1); z <= std::min(cz - 1, az + 1); ++z)
        for (int y = std::max(0, ay - 1); y <= std::min(cy - 1, ay + 1); ++y)
          for (int x = std::max(0, ax - 1); x <= std::min(cx - 1, ax + 1); ++x) {
            const std::size_t c = (static_cast<std::size_t>(z) * cy + y) * cx + x;
            for (int k = start[c]; k < start[c + 1]; ++k) {
              const int j = members[k];
              if (j > i && (u[j] - u[i]).squaredNorm() < cut2) mine.emplace_back(i, j);
            }
          }
      std::sort(mine.begin() + first, mine.end());  // i ascending, so each i's run sorted is all
    }
  }
  std::size_t total = 0;
  for (const auto& p : part) total += p.size();
  out.reserve(total);
  for (auto& p : part) {  // each list freed once joined: the search's memory peaks lower
    out.insert(out.end(), p.begin(), p.end());
    std::vector<std::pair<int, int>>().swap(p);
  }
  return out;
}

std::vector<std::pair<int, int>> pairs_within_brute_force(const Array<Vec3>& u,
                                                          double cutoff) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(u.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((u[j] - u[i]).squaredNorm() < cutoff * cutoff) out.emplace_back(i, j);
  return out;
}

}  // namespace rockdem
