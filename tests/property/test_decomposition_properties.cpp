// Properties of the decomposition into process bricks (decomposition.hpp).
// RC_PARAMS="seed=..." reproduces a failure (generators.hpp).
#include <rapidcheck/catch.h>

#include <set>

#include "generators.hpp"
#include "rockdem/model/contact_search.hpp"
#include "rockdem/parallel/decomposition.hpp"

using namespace rockdem;
using namespace rockdem::prop;

namespace {

// The factorisations of n into three counts, by brute force.
std::vector<std::array<int, 3>> grids_of(int n) {
  std::vector<std::array<int, 3>> out;
  for (int x = 1; x <= n; ++x)
    for (int y = 1; y <= n; ++y)
      for (int z = 1; z <= n; ++z)
        if (x * y * z == n) out.push_back({x, y, z});
  return out;
}

bool bricks_at_least(const std::array<int, 3>& g, const Vec3& span, double halo) {
  for (int a = 0; a < 3; ++a)
    if (g[a] > 1 && span[a] < g[a] * halo) return false;
  return true;
}

}  // namespace

// Random fcc blocks (1..10 sites along each axis, r0 log-uniform over six decades) on as many
// processes as some grid of them holds (4 in 5 cases) or on 1..48, then scattered: every element moved by up to a site, and some flown off up to three
// block sizes away (fragments). Each property is exact: it compares sets of integers, found
// once by the decomposition's rules and once by brute force over every element and process.
TEST_CASE("a process's part has every pair of an owned element, and grids it cannot use are refused") {
  rc::prop("random block, process count and scatter", [] {
    // uniform whatever rapidcheck's size (which would keep most blocks tiny)
    const auto uniform = [](int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); };
    const std::array<int, 3> sites{uniform(1, 11), uniform(1, 11), uniform(1, 11)};
    const double r0 = *log_real(1e-4, 1e2);
    const FccBlock block = fcc_block(sites, r0);
    Array<Vec3> u(block.positions.begin(), block.positions.end());
    Vec3 lo = u[0], hi = u[0];
    for (const Vec3& p : u) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Vec3 span = hi - lo;
    const double halo = halo_width(r0);
    // mostly a count some grid holds (bricks along each axis up to the span over the halo),
    // else any count up to 48, which the block may not hold
    int processes = 1;
    if (uniform(0, 5) > 0) {
      for (int a = 0; a < 3; ++a) processes *= uniform(1, std::max(1, static_cast<int>(span[a] / halo)) + 1);
    } else {
      processes = uniform(1, 49);
    }
    const auto fitting = [&] {
      std::vector<std::array<int, 3>> g;
      for (const auto& d : grids_of(processes))
        if (bricks_at_least(d, span, halo)) g.push_back(d);
      return g;
    }();
    RC_CLASSIFY(fitting.empty(), "refused");
    if (fitting.empty()) {  // refused: no grid of bricks at least the halo wide exists
      RC_ASSERT_THROWS_AS(decompose(processes, lo, hi, halo), DecompositionError);
      return;
    }
    const Decomposition d = decompose(processes, lo, hi, halo);
    RC_ASSERT(d.processes() == processes);
    RC_ASSERT(std::find(fitting.begin(), fitting.end(), d.dims) != fitting.end());
    // the least cut area, each face thickened by the halo, among the grids that fit
    auto area = [&](const std::array<int, 3>& g) {
      return (g[0] - 1) * (span.y() + halo) * (span.z() + halo) + (g[1] - 1) * (span.x() + halo) * (span.z() + halo) +
             (g[2] - 1) * (span.x() + halo) * (span.y() + halo);
    };
    // to rounding: grids of equal area (a block as long as it is wide) may differ in the last
    // bits, as the decomposition multiplies the three factors in another order
    for (const auto& g : fitting) RC_ASSERT(area(d.dims) <= area(g) * (1.0 + 1e-12));
    // a given grid is taken as it is, or refused when it is not one brick per process
    RC_ASSERT(decompose(processes, lo, hi, halo, fitting.back()).dims == fitting.back());
    RC_ASSERT_THROWS_AS(decompose(processes + 1, lo, hi, halo, d.dims), DecompositionError);
    for (int r = 0; r < processes; ++r) RC_ASSERT(d.rank_of(d.coords_of(r)) == r);

    const double site = r0 * std::sqrt(2.0);
    for (Vec3& p : u) p += *vec(site);
    const int flown = uniform(0, static_cast<int>(u.size()) + 1);
    for (int k = 0; k < flown && !u.empty(); ++k)
      u[*rc::gen::inRange<std::size_t>(0, u.size())] += *vec(3.0 * (span.norm() + site));

    const std::vector<PartElements> parts = part_elements(d, u);
    // each halo the elements of other processes near the brick, by brute force
    for (int r = 0; r < processes; ++r) {
      std::vector<int> near;
      for (std::size_t e = 0; e < u.size(); ++e)
        if (d.owner(u[e]) != r && d.near(r, u[e])) near.push_back(static_cast<int>(e));
      RC_ASSERT(parts[r].halo == near);
    }
    // every element owned by exactly one process
    std::vector<int> owners(u.size(), 0);
    for (const auto& l : parts)
      for (int e : l.owned) ++owners[e];
    RC_ASSERT(std::all_of(owners.begin(), owners.end(), [](int n) { return n == 1; }));
    // every pair within the evaluation reach of an owned element: its other element in the part
    const auto pairs = pairs_within_brute_force(u, evaluation_reach(r0, search_skin(r0)));
    for (int r = 0; r < processes; ++r) {
      const std::set<int> own(parts[r].owned.begin(), parts[r].owned.end());
      std::set<int> in_part = own;
      in_part.insert(parts[r].halo.begin(), parts[r].halo.end());
      for (const auto& [i, j] : pairs) {
        if (own.count(i)) RC_ASSERT(in_part.count(j) == 1u);
        if (own.count(j)) RC_ASSERT(in_part.count(i) == 1u);
      }
    }
    // the halo's senders: the owner's neighbours that need an element are every process that does
    for (std::size_t e = 0; e < u.size(); ++e) {
      std::vector<int> all;
      for (int r = 0; r < processes; ++r)
        if (r != d.owner(u[e]) && d.near(r, u[e])) all.push_back(r);
      RC_ASSERT(d.needed_by(u[e]) == all);
    }
  });
}

// A grid whose bricks are thinner than the halo along a cut axis is refused, naming what fits;
// so is a grid with a process that owns nothing at t = 0.
TEST_CASE("grids a sample cannot use are refused") {
  const double r0 = 0.01;
  const FccBlock block = fcc_block({5, 5, 9}, r0);  // centres span 4 x 4 x 8 sites of r0 sqrt(2)
  Array<Vec3> u(block.positions.begin(), block.positions.end());
  Vec3 lo = u[0], hi = u[0];
  for (const Vec3& p : u) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // the halo 2.232 r0: across 5.66 r0 two bricks fit, along 11.3 r0 five, six do not
  CHECK_NOTHROW(decompose(5, lo, hi, halo_width(r0), {1, 1, 5}));
  CHECK_THROWS_WITH(decompose(6, lo, hi, halo_width(r0), {1, 1, 6}),
                    Catch::Contains("thinner than the halo") && Catch::Contains("at most 2x2x5 fit"));
  CHECK_THROWS_WITH(decompose(4, lo, hi, halo_width(r0), {2, 2, 2}), Catch::Contains("is not 4 bricks"));
  // 7 is prime: 7 bricks along one axis, which none holds; 6 is the most (1 x 2 x 3)
  CHECK_THROWS_WITH(decompose(7, lo, hi, halo_width(r0)), Catch::Contains("at most 6 processes do"));
  const Decomposition d = decompose(4, lo, hi, halo_width(r0), {2, 2, 1});
  CHECK_NOTHROW(require_every_process_owns(d, u));
  Array<Vec3> corner(u.begin(), u.begin() + 1);  // one element: three processes own nothing
  CHECK_THROWS_WITH(require_every_process_owns(d, corner), Catch::Contains("would own no element"));
}
