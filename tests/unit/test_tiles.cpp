// The step in tiles (pair_schedule.hpp, PairSchedule::tile_first): a tile's pairs, then the
// element blocks none of whose pairs lies in a later tile. Expected: (1) that ordering holds
// for every element and pair after every contact search; (2) any tile size gives the one-tile
// step's bits in every element, pair and break event at every step, for any thread count
// (exact: every pair's law and every element's gather and update are the same operations on
// the same inputs, only done in another order).
#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>

#include "rockdem/io/case_file.hpp"
#include "rockdem/model/simulation.hpp"

using namespace rockdem;

namespace {

// pairs of an element evaluated in a later tile than its block is integrated after
long out_of_order(const Simulation& s) {
  const PairSchedule& q = s.schedule;
  const long tile_slots = q.tile_blocks * kBlock;
  std::vector<long> tile_of_block(q.tile_block.size(), -1);
  for (std::size_t t = 0; t + 1 < q.tile_first.size(); ++t)
    for (int k = q.tile_first[t]; k < q.tile_first[t + 1]; ++k) tile_of_block[q.tile_block[k]] = static_cast<long>(t);
  long bad = 0;
  for (long k = 0; k < static_cast<long>(q.eval_pair.size()); ++k)
    for (int e : {q.eval_i[k], q.eval_j[k]})
      if (static_cast<std::size_t>(e) < s.integrated()) bad += tile_of_block[e / kElementBlock] < k / tile_slots;
  return bad;
}

bool same_state(const Simulation& a, const Simulation& b) {
  const Elements &x = a.el, &y = b.el;
  const Pairs &p = a.pairs, &r = b.pairs;
  return x.u == y.u && x.u_prev == y.u_prev && x.v == y.v && x.phi == y.phi && x.phi_prev == y.phi_prev &&
         x.omega == y.omega && x.force == y.force && x.moment == y.moment && x.viscous == y.viscous &&
         x.friction == y.friction && x.wall_work == y.wall_work && p.i == r.i && p.j == r.j &&
         p.state == r.state && p.fn == r.fn && p.fs == r.fs && a.rotation_held == b.rotation_held;
}

bool same_breaks(const Simulation& a, const Simulation& b) {
  if (a.breaks.size() != b.breaks.size()) return false;
  for (std::size_t k = 0; k < a.breaks.size(); ++k)
    if (a.breaks[k].pair != b.breaks[k].pair || a.breaks[k].fn != b.breaks[k].fn ||
        a.breaks[k].fs != b.breaks[k].fs || a.breaks[k].released != b.breaks[k].released)
      return false;
  return true;
}

}  // namespace

TEST_CASE("the step in tiles of any size gives the one-tile step's bits") {
  // an 11 x 11 x 25 block with 5% weak bonds loaded 50 times faster than the paper's cases, its
  // rotations held while bonded: by e = 0.04 it has broken apart into fragments in contact, so
  // bonds break, rotations are released and contacts are found in every tile
  const CaseConfig cfg = read_case_file(ROCKDEM_CASES_DIR "/case_a.toml",
                                        {"sample.grid=[11, 11, 25]",
                                         "sample.weak_fraction=0.05", "sample.weak_seed=7",
                                         "loading.strain_rate=0.05"});
  const long steps = 8000;
  for (const int threads : {1, 3}) {
    omp_set_num_threads(threads);
    Simulation whole = make_simulation(cfg), tiled = make_simulation(cfg);
    whole.schedule.tile_blocks = 1 << 20;  // one tile
    tiled.schedule.tile_blocks = 1;        // a tile per block of 1024 slots
    rebuild_pair_lists(whole);
    rebuild_pair_lists(tiled);
    REQUIRE(whole.schedule.tile_first.size() == 2);
    REQUIRE(tiled.schedule.tile_first.size() - 1 == static_cast<std::size_t>(blocks_of(tiled.schedule.eval_pair.size())));
    REQUIRE(tiled.schedule.tile_first.size() - 1 >= 8);
    long differing = 0, differing_breaks = 0, misordered = 0, searches = 0, breaks = 0;
    std::size_t contacts = 0;  // most pairs never bonded at once
    for (long step = 0; step < steps; ++step) {
      const long searched = tiled.schedule.searches;
      advance(whole);
      advance(tiled);
      if (tiled.schedule.searches != searched) {
        ++searches;
        misordered += out_of_order(tiled);
        contacts = std::max(contacts, tiled.pairs.size() - tiled.pairs.bonds_initial);
      }
      differing += !same_state(whole, tiled);
      differing_breaks += !same_breaks(whole, tiled);
      breaks += static_cast<long>(whole.breaks.size());
    }
    INFO(threads << " threads: " << searches << " searches, " << breaks << " breaks, " << contacts << " contacts");
    CHECK(searches >= 5);
    CHECK(breaks >= 500);
    CHECK(misordered == 0);
    CHECK(differing == 0);
    CHECK(differing_breaks == 0);
    CHECK(contacts >= 100);
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST_CASE("with bond moments, the step in tiles and threads gives the one-tile, one-thread step's bits") {
  // the block above with every element free and intact bonds carrying moments: the moments'
  // gather comes after the pair records, in the same pair order, on every tile and thread
  const CaseConfig cfg = read_case_file(ROCKDEM_CASES_DIR "/case_a.toml",
                                        {"sample.grid=[11, 11, 25]", "sample.weak_fraction=0.05",
                                         "sample.weak_seed=7", "loading.strain_rate=0.05",
                                         "model.rotation_constraint=\"bond_moment\""});
  omp_set_num_threads(1);
  Simulation whole = make_simulation(cfg);
  whole.schedule.tile_blocks = 1 << 20;
  rebuild_pair_lists(whole);
  omp_set_num_threads(3);
  Simulation tiled = make_simulation(cfg);
  tiled.schedule.tile_blocks = 1;
  rebuild_pair_lists(tiled);
  long differing = 0, breaks = 0, turning = 0;
  for (long step = 0; step < 6000; ++step) {
    omp_set_num_threads(1);
    advance(whole);
    omp_set_num_threads(3);
    advance(tiled);
    differing += !same_state(whole, tiled) || !same_breaks(whole, tiled) ||
                 whole.pairs.bend != tiled.pairs.bend || whole.pairs.twist != tiled.pairs.twist;
    breaks += static_cast<long>(whole.breaks.size());
  }
  for (std::size_t p = 0; p < whole.pairs.bonds_initial; ++p)
    turning += whole.pairs.state[p] == PairState::bonded && whole.pairs.bend[p] != Vec3::Zero();
  INFO(breaks << " breaks, " << turning << " intact bonds bent");
  CHECK(breaks >= 500);
  CHECK(turning >= 1000);  // the moments are at work, not all zero
  CHECK(differing == 0);
  omp_set_num_threads(omp_get_num_procs());
}
