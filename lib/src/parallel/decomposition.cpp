#include "rockdem/parallel/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "rockdem/model/sample.hpp"

namespace rockdem {

std::array<int, 3> Decomposition::coords_of(int rank) const {
  return {rank / (dims[1] * dims[2]), rank / dims[2] % dims[1], rank % dims[2]};
}

int Decomposition::owner(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a)
    c[a] = static_cast<int>(std::upper_bound(cuts[a].begin(), cuts[a].end(), p[a]) - cuts[a].begin());
  return rank_of(c);
}

bool Decomposition::near(int rank, const Vec3& p) const {
  const std::array<int, 3> c = coords_of(rank);
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double lower = c[a] > 0 ? cuts[a][c[a] - 1] : -inf;
    const double upper = c[a] < dims[a] - 1 ? cuts[a][c[a]] : inf;
    if (!(p[a] > lower - halo && p[a] < upper + halo)) return false;
  }
  return true;
}

std::vector<int> Decomposition::needed_by(const Vec3& p) const {
  const int own = owner(p);
  const std::array<int, 3> c = coords_of(own);
  std::vector<int> out;
  for (int x = std::max(0, c[0] - 1); x <= std::min(dims[0] - 1, c[0] + 1); ++x)
    for (int y = std::max(0, c[1] - 1); y <= std::min(dims[1] - 1, c[1] + 1); ++y)
      for (int z = std::max(0, c[2] - 1); z <= std::min(dims[2] - 1, c[2] + 1); ++z) {
        const int r = rank_of({x, y, z});
        if (r != own && near(r, p)) out.push_back(r);  // row-major loops: ascending
      }
  return out;
}

namespace {

std::string grid_text(const std::array<int, 3>& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace

Decomposition decompose(int processes, const Vec3& lo, const Vec3& hi, double halo,
                        std::array<int, 3> dims) {
  if (processes < 1) throw DecompositionError("the number of processes must be at least 1");
  if (!(halo > 0.0) || !std::isfinite(halo)) throw DecompositionError("the halo width must be positive");
  const Vec3 span = hi - lo;
  // the most bricks along each axis that are still at least the halo wide
  std::array<long, 3> most{};
  for (int a = 0; a < 3; ++a) most[a] = std::max(1L, static_cast<long>(std::floor(span[a] / halo)));
  auto fits = [&](const std::array<int, 3>& d) {
    for (int a = 0; a < 3; ++a)
      if (d[a] > 1 && span[a] / d[a] < halo) return false;
    return true;
  };
  std::ostringstream block;
  block << "the centres span " << span.x() << " x " << span.y() << " x " << span.z()
        << " m and the halo is " << halo << " m wide";
  const bool given = dims != std::array<int, 3>{0, 0, 0};
  if (given) {
    if (std::min({dims[0], dims[1], dims[2]}) < 1 ||
        static_cast<long>(dims[0]) * dims[1] * dims[2] != processes)
      throw DecompositionError("grid " + grid_text(dims) + " is not " + std::to_string(processes) +
                               " bricks, one per process");
    if (!fits(dims))
      throw DecompositionError("grid " + grid_text(dims) + " cuts bricks thinner than the halo (" +
                               block.str() + "); at most " + std::to_string(most[0]) + "x" +
                               std::to_string(most[1]) + "x" + std::to_string(most[2]) + " fit");
  } else {
    // the cut area between bricks, each brick's faces thickened by the halo (a flat sample has area)
    auto cut_area = [&](const std::array<int, 3>& d) {
      double area = 0.0;
      for (int a = 0; a < 3; ++a)
        area += (d[a] - 1) * (span[(a + 1) % 3] + halo) * (span[(a + 2) % 3] + halo);
      return area;
    };
    bool found = false;
    double best = 0.0;
    for (int x = 1; x <= processes; ++x) {
      if (processes % x) continue;
      for (int y = 1; y <= processes / x; ++y) {
        if ((processes / x) % y) continue;
        const std::array<int, 3> d{x, y, processes / x / y};
        if (!fits(d)) continue;
        const double area = cut_area(d);
        // least area; then more along z, then along y (the loops visit x ascending)
        if (!found || area < best || (area == best && (d[2] > dims[2] || (d[2] == dims[2] && d[1] > dims[1])))) {
          found = true;
          best = area;
          dims = d;
        }
      }
    }
    if (!found) {
      long fit = 1;  // the most processes up to `processes` that some grid holds
      for (long x = 1; x <= most[0]; ++x)
        for (long y = 1; y <= most[1] && x * y <= processes; ++y)
          fit = std::max(fit, x * y * std::min(most[2], processes / (x * y)));
      throw DecompositionError(std::to_string(processes) + " processes: no grid of bricks at least the halo wide fits (" +
                               block.str() + "); at most " + std::to_string(fit) + " processes do");
    }
  }
  Decomposition d;
  d.dims = dims;
  d.halo = halo;
  for (int a = 0; a < 3; ++a)
    for (int k = 1; k < dims[a]; ++k) d.cuts[a].push_back(lo[a] + span[a] * k / dims[a]);
  return d;
}

std::vector<PartElements> part_elements(const Decomposition& d, const Array<Vec3>& u) {
  std::vector<PartElements> out(d.processes());
  for (std::size_t e = 0; e < u.size(); ++e) {
    out[d.owner(u[e])].owned.push_back(static_cast<int>(e));
    for (int r : d.needed_by(u[e])) out[r].halo.push_back(static_cast<int>(e));
  }
  return out;
}

void require_every_process_owns(const Decomposition& d, const Array<Vec3>& u) {
  std::vector<long> count(d.processes(), 0);
  for (const Vec3& p : u) ++count[d.owner(p)];
  for (int r = 0; r < d.processes(); ++r)
    if (count[r] == 0) {
      const std::array<int, 3> c = d.coords_of(r);
      throw DecompositionError("grid " + grid_text(d.dims) + ": process " + std::to_string(r) + " (brick " +
                               std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) +
                               ") would own no element; use fewer processes or another grid");
    }
}

Decomposition case_decomposition(const CaseConfig& cfg, int processes, std::array<int, 3> dims) {
  const FccBlock sample = case_sample(cfg);
  const Array<Vec3> u(sample.positions.begin(), sample.positions.end());
  Vec3 lo = u[0], hi = u[0];
  for (const Vec3& p : u) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Decomposition d = decompose(processes, lo, hi, halo_width(cfg.material.r0), dims);
  require_every_process_owns(d, u);
  return d;
}

}  // namespace rockdem
