// pair_schedule.hpp: which pairs the step loop evaluates, in which order, and what it keeps
// between steps to go faster: chosen at every contact search (simulation.cpp), it changes no
// physics and no bit of a result (MODEL.md, "Contact detection").
#pragma once
#include <cstdint>
#include <vector>

#include "rockdem/model/state.hpp"

namespace rockdem {

// The pair loop's unit of work: a block of kBlock slots, taken whole by one thread (which
// thread changes no result: every pair's law is its own, and sums are per element or exact).
constexpr long kBlock = 1024;
inline long blocks_of(long n) { return (n + kBlock - 1) / kBlock; }
constexpr long kElementBlock = 128;  // elements per block of the element loop
// The step runs in tiles of kTileBlocks blocks of slots: a tile's pairs, then the element
// blocks whose evaluated pairs all lie in that tile or an earlier one, so that the records an
// element gathers were written moments before and are still in cache (PairSchedule::tile_first).
constexpr long kTileBlocks = 32;

// The contact search's skin, and the distance apart at a search within which a pair is
// evaluated until the next one (the skin plus 5% to spare for round-off: schedule_pairs()).
inline double search_skin(double r0) { return 0.2 * r0; }
inline double evaluation_reach(double r0, double skin) { return 2.0 * r0 + 1.05 * skin; }

struct PairSchedule {
  // The contact search: positions at the last one, the skin its candidates reach beyond
  // contact, and how many there have been.
  Array<Vec3> u_at_search;
  double skin = 0.0;  // m
  long searches = 0;
  // The pairs evaluated, slot by slot, chosen at every contact search: group by group (a block
  // of 1024 bonds, with the contacts whose element i lies among theirs), its intact bonds, its
  // unbonded pairs touching at the search, then those apart, each in pair order, without the
  // idle pairs (unbonded, no force stored, and further than 2 r0 + skin apart at the search, so
  // apart until the next one: their law gives zero). Kept in checkpoints (MODEL.md).
  std::vector<int> eval_pair;
  // from eval_pair (rebuild_pair_lists()): the elements of each slot
  std::vector<int> eval_i, eval_j;
  // The lane width (pairs per operation) of the step kernel that the lists by chunks of slots
  // (eval_consecutive, last_d) are laid out for. The kernel that steps next lays them out for
  // its own when this differs (prepare_step_scratch(), step_kernel.hpp); rebuild_pair_lists()
  // sets 0, so the lists are laid out again for new slots and for whichever kernel steps.
  int lanes = 0;
  // per chunk of `lanes` slots, whether they hold consecutive pairs p, p + 1, ...
  std::vector<char> eval_consecutive;
  // gather lists: element e's pairs but the idle ones (whose records are zero), in ascending
  // pair order, cut into runs of one side (the element is i of each pair of the run, or j of
  // each): runs gather_run_start[e] .. gather_run_start[e + 1]; run r holds the pairs
  // gather_pair[gather_run_first[r] .. gather_run_first[r + 1]), on side gather_run_side[r]
  // (0: i, 1: j). Sorted bond lists give an element at most two runs of bonds and two of contacts.
  std::vector<int> gather_run_start, gather_run_first, gather_pair;
  std::vector<char> gather_run_side;
  // the tiles of tile_blocks blocks of slots each: after tile t's slots, the element blocks
  // tile_block[tile_first[t] .. tile_first[t + 1]) are integrated, ascending; a block goes after
  // the tile of the last slot any of its elements is in (no later pair reads or gathers it, so
  // it may move). Any tile size gives the same bits (a unit test steps tiles of one block).
  long tile_blocks = kTileBlocks;
  std::vector<int> tile_first, tile_block;
  Array<Vec3> dphi;  // scratch of advance(): phi - phi_prev per element
  // d = u_j - u_i of the evaluated pairs at the last step, by chunks of `lanes` slots (x, y
  // and z of the chunk in turn): the next step's d' (eq. 4), read instead of gathering u_prev
  // again. advance() reads it only while `last_d_key` is the fingerprint of el.u_prev, so a
  // state edited between steps is never stepped from stale values; rebuild_pair_lists() drops it.
  Array<double> last_d;
  std::uint64_t last_d_key = 0;
};

}  // namespace rockdem
