#include "rockdem/model/sample.hpp"

#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "rockdem/model/contact_search.hpp"

namespace rockdem {

FccBlock fcc_block(const std::array<int, 3>& grid, double r0) {
  FccBlock b;
  const double h = r0 * std::sqrt(2.0);
  const int nx = grid[0], ny = grid[1], nz = grid[2];
  std::vector<int> index(static_cast<std::size_t>(nx) * ny * nz, -1);
  auto at = [&](int a, int bb, int c) -> int& {
    return index[(static_cast<std::size_t>(c) * ny + bb) * nx + a];
  };
  for (int c = 0; c < nz; ++c)
    for (int bb = 0; bb < ny; ++bb)
      for (int a = 0; a < nx; ++a)
        if ((a + bb + c) % 2 == 0) {
          at(a, bb, c) = static_cast<int>(b.positions.size());
          b.positions.emplace_back(a * h, bb * h, c * h);
        }
  // the 12 fcc neighbours: two of the three indices change by +-1; keep those with j > i
  static const int offsets[6][3] = {{1, 1, 0}, {1, -1, 0}, {1, 0, 1},
                                    {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
  for (int c = 0; c < nz; ++c)
    for (int bb = 0; bb < ny; ++bb)
      for (int a = 0; a < nx; ++a) {
        const int i = at(a, bb, c);
        if (i < 0) continue;
        for (const auto& o : offsets)
          for (int s : {1, -1}) {
            const int a2 = a + s * o[0], b2 = bb + s * o[1], c2 = c + s * o[2];
            if (a2 < 0 || b2 < 0 || c2 < 0 || a2 >= nx || b2 >= ny || c2 >= nz) continue;
            const int j = at(a2, b2, c2);
            if (j > i) b.bonds.emplace_back(i, j);
          }
      }
  std::sort(b.bonds.begin(), b.bonds.end());
  return b;
}

FccBlock case_sample(const CaseConfig& cfg) {
  const double r0 = cfg.material.r0;
  FccBlock block = fcc_block(cfg.sample.grid, r0);
  if (cfg.sample.shape == SampleShape::block) return block;
  const double site = r0 * std::sqrt(2.0);
  const double cx = 0.5 * (cfg.sample.grid[0] - 1) * site, cy = 0.5 * (cfg.sample.grid[1] - 1) * site;
  const double cz = 0.5 * (cfg.sample.grid[2] - 1) * site;
  const double reach = 0.5 * cfg.sample.diameter - r0 + 1e-9 * r0;  // of a centre from the axis
  const bool disc = cfg.sample.shape == SampleShape::disc;  // axis along y, else along z
  FccBlock cut;
  std::vector<int> index(block.positions.size(), -1);  // in the cut, -1 when left out
  for (std::size_t e = 0; e < block.positions.size(); ++e) {
    const Vec3& p = block.positions[e];
    if ((disc ? std::hypot(p.x() - cx, p.z() - cz) : std::hypot(p.x() - cx, p.y() - cy)) > reach) continue;
    index[e] = static_cast<int>(cut.positions.size());
    cut.positions.push_back(p);
  }
  for (const auto& [i, j] : block.bonds)  // the numbering keeps its order: still sorted
    if (index[i] >= 0 && index[j] >= 0) cut.bonds.emplace_back(index[i], index[j]);
  return cut;
}

std::vector<std::pair<int, int>> touching_pairs(const std::vector<Vec3>& positions, double r0,
                                                double tol) {
  const Array<Vec3> u(positions.begin(), positions.end());
  const double contact = 2.0 * r0;
  std::vector<std::pair<int, int>> bonds;
  for (const auto& [i, j] : pairs_within_cells(u, contact * (1.0 + tol))) {
    const double d = (u[j] - u[i]).norm();
    if (d < contact * (1.0 - tol))
      throw std::invalid_argument("elements " + std::to_string(i) + " and " + std::to_string(j) +
                                  " overlap: their centres are " + std::to_string(d) +
                                  " m apart, less than 2 r0 = " + std::to_string(contact) + " m");
    bonds.emplace_back(i, j);
  }
  return bonds;
}

std::vector<double> bond_cohesions(std::size_t n_bonds, double c, double weak_fraction,
                                   std::uint64_t seed) {
  std::vector<double> cohesion(n_bonds, c);
  const auto n_weak = static_cast<std::size_t>(std::llround(weak_fraction * n_bonds));
  if (n_weak == 0) return cohesion;
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937),
                                                         &gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>(seed));
  std::vector<std::size_t> order(n_bonds);
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t k = 0; k < n_weak; ++k) {  // partial Fisher-Yates: the first n_weak
    const std::size_t pick = k + gsl_rng_uniform_int(rng.get(), n_bonds - k);
    std::swap(order[k], order[pick]);
    cohesion[order[k]] = c * gsl_rng_uniform(rng.get());
  }
  return cohesion;
}

}  // namespace rockdem
