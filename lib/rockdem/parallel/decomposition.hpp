// decomposition.hpp: space cut into a Cartesian grid of bricks, one per process; which process
// owns an element, and which other elements each process's part must have (its halo) so that
// every pair of one of its elements is evaluated from its part alone (MODEL.md, "Processes").
//
// The cut planes are fixed at t = 0, equally spaced over the span of the centres along each
// axis; the outer bricks reach to infinity, so an element that flies off the block stays owned
// by the process at that side. Ownership and halos are taken from the positions at a contact
// search and hold until the next one: no element moves more than skin / 2 between searches, and
// the halo is the evaluation reach wide, so the pairs evaluated until the next search are those
// the serial run evaluates.
#pragma once
#include <array>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rockdem/model/case_config.hpp"
#include "rockdem/model/pair_schedule.hpp"
#include "rockdem/model/state.hpp"

namespace rockdem {

// The halo of elements of radius r0: the evaluation reach (pair_schedule.hpp), 1% wider so that
// a pair exactly the reach apart along an axis is not lost to the rounding of a brick's bounds.
inline double halo_width(double r0) { return 1.01 * evaluation_reach(r0, search_skin(r0)); }

struct DecompositionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Decomposition {
  std::array<int, 3> dims{1, 1, 1};       // processes along x, y, z
  std::array<std::vector<double>, 3> cuts;  // per axis its dims - 1 cut planes, ascending, m
  double halo = 0.0;                        // width, m

  int processes() const { return dims[0] * dims[1] * dims[2]; }
  // MPI_Cart_create's row-major numbering: rank = (cx dy + cy) dz + cz
  std::array<int, 3> coords_of(int rank) const;
  int rank_of(const std::array<int, 3>& c) const { return (c[0] * dims[1] + c[1]) * dims[2] + c[2]; }
  // the process whose brick holds p (a point on a cut plane belongs to the brick above it)
  int owner(const Vec3& p) const;
  // whether p lies within the halo width of `rank`'s brick, along every axis
  bool near(int rank, const Vec3& p) const;
  // the processes but p's owner whose halo has p, ascending: found among the owner's
  // neighbours (its brick's coordinates +-1), which is all of them, the bricks being at least
  // the halo wide (decompose())
  std::vector<int> needed_by(const Vec3& p) const;
};

// The grid of `processes` bricks over centres spanning lo..hi along x, y, z, with a halo of
// `halo` m. `dims` {0, 0, 0} chooses the grid: of the factorisations into three counts whose
// bricks are at least the halo wide, the one with the least cut area (then the most cuts along
// z, then along y). Given dims (all > 0) are checked the same way. Throws DecompositionError
// saying why a grid cannot be used and what can.
Decomposition decompose(int processes, const Vec3& lo, const Vec3& hi, double halo,
                        std::array<int, 3> dims = {0, 0, 0});

// The elements of each process's part: its own and its halo's (the elements of other processes
// near its brick), each list ascending; one pass over u (owner() and needed_by() of each element).
struct PartElements {
  std::vector<int> owned, halo;
};
std::vector<PartElements> part_elements(const Decomposition& d, const Array<Vec3>& u);

// Throws DecompositionError naming the first process that owns no element of `u` (at t = 0:
// a grid with an idle process does not divide the sample sensibly).
void require_every_process_owns(const Decomposition& d, const Array<Vec3>& u);

// The decomposition of a run of the case over `processes`: decompose() of the sample's centres
// at t = 0, whatever state the run resumes from, and require_every_process_owns() of them
Decomposition case_decomposition(const CaseConfig& cfg, int processes, std::array<int, 3> dims = {0, 0, 0});

}  // namespace rockdem
