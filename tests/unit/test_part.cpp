// A run divided among processes (part.hpp): each part stepped by the step kernel, its
// halo refreshed from the owners after every step, and the parts taken again from the whole at
// every contact search. Expected: every element and every pair bitwise as in the one-process
// run, at every step, through fracture and the migrations it brings (exact: the parts sum the
// same terms in the same order).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "rockdem/io/case_file.hpp"
#include "rockdem/parallel/part.hpp"
#include "rockdem/kernel/step_kernel.hpp"

using namespace rockdem;

namespace {

std::vector<Part> parts_of(const Simulation& whole, const Decomposition& d) {
  std::vector<Part> parts;
  const std::vector<PartLists> lists = part_lists(whole, d);
  for (int r = 0; r < d.processes(); ++r) {
    parts.push_back(part_of(whole, lists[r]));
    rebuild_pair_lists(parts.back().sim);
  }
  return parts;
}

// the own elements of every part that differ from the one-process run in any bit of state, in
// their counts of intact and broken bonds, or in whether their rotation is held
long differing_elements(const Simulation& serial, const std::vector<Part>& parts) {
  long bad = 0;
  for (const Part& part : parts)
    for (std::size_t k = 0; k < part.sim.halo_begin; ++k) {
      const int e = part.element[k];
      const Elements &a = serial.el, &b = part.sim.el;
      bad += !(a.u[e] == b.u[k] && a.u_prev[e] == b.u_prev[k] && a.v[e] == b.v[k] && a.phi[e] == b.phi[k] &&
               a.phi_prev[e] == b.phi_prev[k] && a.omega[e] == b.omega[k] && a.force[e] == b.force[k] &&
               a.moment[e] == b.moment[k] && serial.bonds_intact_of[e] == part.sim.bonds_intact_of[k] &&
               serial.bonds_broken_of[e] == part.sim.bonds_broken_of[k] &&
               serial.rotation_held[e] == part.sim.rotation_held[k]);
    }
  return bad;
}

}  // namespace

TEST_CASE("processes' parts step every element and pair to the one-process run's bits") {
  // the 5 x 5 x 11 block with 5% weak bonds of the command-line tests, loaded 50 times faster:
  // by e = 0.03 it has broken apart, and its fragments have moved far enough for many contact
  // searches and across the cuts between processes
  const CaseConfig cfg = read_case_file(ROCKDEM_CASES_DIR "/case_a.toml",
                                        {"sample.grid=[5, 5, 11]", "material.cohesion=5.0",
                                         "sample.weak_fraction=0.05", "sample.weak_seed=7",
                                         "loading.strain_rate=0.05"});
  const long steps = 6000;
  long moved_over = 0;  // elements owned at the end by another process than at t = 0, all grids
  for (const std::array<int, 3> grid : {std::array{1, 1, 2}, {1, 1, 3}, {2, 2, 1}, {1, 2, 3}, {2, 2, 2}}) {
    Simulation serial = make_simulation(cfg), whole = make_simulation(cfg);
    Vec3 lo = whole.el.u[0], hi = lo;
    for (const Vec3& p : whole.el.u) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Decomposition d = decompose(grid[0] * grid[1] * grid[2], lo, hi, halo_width(cfg.material.r0), grid);
    std::vector<int> first_owner(whole.el.size());
    for (std::size_t e = 0; e < first_owner.size(); ++e) first_owner[e] = d.owner(whole.el.u[e]);
    std::vector<Part> parts = parts_of(whole, d);
    long differing = 0, differing_breaks = 0, searches = 0, breaks = 0;
    for (long step = 0; step < steps; ++step) {
      advance(serial);
      double moved2 = 0.0;
      std::set<int> broken;  // this step's break events of every part, by pair number in the whole
      for (Part& part : parts) {
        moved2 = std::max(moved2, kernel_of(part.sim).step(part.sim, nullptr).moved2);
        for (const BreakEvent& b : part.sim.breaks) broken.insert(part.pair[b.pair]);
      }
      refresh_halos(parts);
      std::set<int> serial_broken;
      for (const BreakEvent& b : serial.breaks) serial_broken.insert(b.pair);
      differing_breaks += broken != serial_broken;
      breaks += static_cast<long>(serial_broken.size());
      differing += differing_elements(serial, parts);
      if (std::sqrt(moved2) > 0.5 * whole.schedule.skin) {  // the search advance() made
        gather_into(whole, parts, d);
        search_contacts(whole);
        parts = parts_of(whole, d);
        ++searches;
      }
    }
    gather_into(whole, parts, d);
    INFO("grid " << grid[0] << "x" << grid[1] << "x" << grid[2] << ": " << searches << " searches, " << breaks
                 << " breaks");
    CHECK(differing == 0);
    CHECK(differing_breaks == 0);
    CHECK(searches == serial.schedule.searches - 1);  // the serial count includes the one at t = 0
    REQUIRE(whole.pairs.size() == serial.pairs.size());
    long differing_pairs = 0;
    for (std::size_t p = 0; p < serial.pairs.size(); ++p)
      differing_pairs += !(whole.pairs.i[p] == serial.pairs.i[p] && whole.pairs.j[p] == serial.pairs.j[p] &&
                           whole.pairs.state[p] == serial.pairs.state[p] && whole.pairs.fn[p] == serial.pairs.fn[p] &&
                           whole.pairs.fs[p] == serial.pairs.fs[p]);
    CHECK(differing_pairs == 0);
    // what makes the test: fracture, contact searches, and elements that changed process
    for (std::size_t e = 0; e < first_owner.size(); ++e) moved_over += d.owner(whole.el.u[e]) != first_owner[e];
    CHECK(breaks > 100);
    CHECK(searches > 3);
  }
  CHECK(moved_over > 50);
}

TEST_CASE("a process's part has every bond of its own elements, however far their other ends") {
  // a 4 x 4 x 8 block cut in two along z; an element of the lower brick with every bond broken
  // and thrown far past the lower brick's halo (a fragment flown off): the owners of its former
  // partners must still hold those bonds, for an element's broken bonds count in its rotation
  // constraint (here held until the first break), and its new owner likewise. Expected: every
  // own element's counts those of the whole.
  const CaseConfig cfg = read_case_file(ROCKDEM_CASES_DIR "/case_a.toml",
                                        {"sample.grid=[4, 4, 8]", "model.rotation_constraint=\"held_until_first_break\""});
  Simulation whole = make_simulation(cfg);
  Vec3 lo = whole.el.u[0], hi = lo;
  for (const Vec3& p : whole.el.u) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Decomposition d = decompose(2, lo, hi, halo_width(cfg.material.r0), {1, 1, 2});
  int p = 0;  // a bond with both elements in the lower brick, i lowest
  while (d.owner(whole.el.u[whole.pairs.i[p]]) != 0 || d.owner(whole.el.u[whole.pairs.j[p]]) != 0) ++p;
  const int i = whole.pairs.i[p], j = whole.pairs.j[p];
  for (std::size_t q = 0; q < whole.pairs.bonds_initial; ++q)
    if (whole.pairs.i[q] == j || whole.pairs.j[q] == j) {
      whole.pairs.state[q] = PairState::broken;
      whole.pairs.cohesion[q] = 0.0;
    }
  whole.el.u[j] = whole.el.u_prev[j] = hi + Vec3(0.0, 0.0, 40.0 * cfg.material.r0);  // owned by process 1
  search_contacts(whole);  // the whole's counts and lists after the throw
  REQUIRE(d.owner(whole.el.u[j]) == 1);
  REQUIRE(!d.near(0, whole.el.u[j]));
  REQUIRE(!whole.rotation_held[i]);  // one broken bond frees it
  const std::vector<PartLists> lists = part_lists(whole, d);
  for (int r = 0; r < 2; ++r) {
    Part part = part_of(whole, lists[r]);
    rebuild_pair_lists(part.sim);
    CHECK(std::binary_search(part.pair.begin(), part.pair.end(), p));  // in the parts of both ends' owners
    long differing = 0;
    for (std::size_t k = 0; k < part.sim.halo_begin; ++k) {
      const int e = part.element[k];
      differing += part.sim.bonds_intact_of[k] != whole.bonds_intact_of[e] ||
                   part.sim.bonds_broken_of[k] != whole.bonds_broken_of[e] ||
                   part.sim.rotation_held[k] != whole.rotation_held[e];
    }
    INFO("process " << r);
    CHECK(differing == 0);
  }
}
