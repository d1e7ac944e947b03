// local_state.hpp: the part of a run one process holds (decomposition.hpp), and its halo
// brought up to date from the processes that own it.
//
// A process holds its own elements, then its halo, each in ascending global number, and every
// pair with an own element, in global pair order. So each own element has all its pairs, sums
// them in the order the one-process run does (ascending pair, simulation.hpp), counts its
// intact and broken bonds as it does (the rotation constraint), and a pair keeps its global
// orientation (i the lower global number): an own element's force, moment and motion are
// bitwise those of the one-process run. A pair across a cut is evaluated on both sides, from
// the same inputs, to the same bits. The halo is every element within the halo width of the
// brick, and the other element of any pair of an own element that reaches farther (a broken
// bond whose ends moved apart; an intact bond or a contact with a stored force, stretched by
// an unstable time step). Halo elements are not integrated (Simulation::halo_begin): after
// each step their u, u_prev, phi and phi_prev are those of their owner.
#pragma once
#include <vector>

#include "rockdem/parallel/decomposition.hpp"
#include "rockdem/model/simulation.hpp"

namespace rockdem {

struct LocalState {
  Simulation sim;            // the held elements and pairs; sim.halo_begin = own elements
  std::vector<int> element;  // global number of each held element
  std::vector<int> pair;     // global number of each held pair: a bond's index; a contact's
                             // number in the whole the part was taken from, or -1 once the
                             // processes have searched their own contacts (a contact is then
                             // known by its two elements)
  // each halo element's owner and its place there: (process, held index)
  std::vector<std::pair<int, int>> halo_from;
};

// What each process holds of `global`, found in one pass over it: its elements (own ascending,
// then halo ascending), its pairs (ascending), those of them evaluated (in global.schedule's
// order), and its halo's owners; global numbers.
struct PartLists {
  std::vector<int> element, pair, evaluated;
  std::size_t owned = 0;
  std::vector<std::pair<int, int>> halo_from;
};
std::vector<PartLists> part_lists(const Simulation& global, const Decomposition& d);

// The held index of global element `e` in a part's `element` list, whose first `owned` are its
// own elements ascending and the rest its halo ascending (e must be held)
int held_index(const std::vector<int>& element, std::size_t owned, int e);

// A process's part of `global` (its lists from part_lists()), taken at a contact search; the
// lists the step works from are made by rebuild_pair_lists(part.sim) where it is stepped.
LocalState local_state(const Simulation& global, const PartLists& lists);

// Each held process's halo from the owners' elements (the processes of one run, in one place).
void refresh_halos(std::vector<LocalState>& parts);

// The owned elements' and pairs' state of every part written back into `global` (whose
// elements and pairs the parts were taken from): a pair's from the owner of its element i.
void gather_into(Simulation& global, const std::vector<LocalState>& parts, const Decomposition& d);

}  // namespace rockdem
