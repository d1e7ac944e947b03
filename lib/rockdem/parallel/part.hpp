// part.hpp: a process's part of a run (decomposition.hpp): its share of the whole state, and
// its halo brought up to date from the processes that own it.
//
// A part is its own elements, then its halo, each in ascending number (an element's number is
// its index in the whole), and every pair with an own element, in the whole's pair order. So
// each own element has all its pairs, sums them in the order the one-process run does
// (ascending pair, simulation.hpp), counts its intact and broken bonds as it does (the
// rotation constraint), and a pair keeps the whole's orientation (i the lower number): an own
// element's force, moment and motion are bitwise those of the one-process run. A pair across
// a cut is evaluated in both parts, from the same inputs, to the same bits. The halo is every
// element within the halo width of the brick, and the other element of any pair of an own
// element that reaches farther (a broken bond whose ends moved apart; an intact bond or a
// contact with a stored force, stretched by an unstable time step). Halo elements are not
// integrated (Simulation::halo_begin): after each step their u, u_prev, phi and phi_prev are
// those of their owner.
#pragma once
#include <vector>

#include "rockdem/parallel/decomposition.hpp"
#include "rockdem/model/simulation.hpp"

namespace rockdem {

struct Part {
  Simulation sim;            // the part's elements and pairs; sim.halo_begin = own elements
  std::vector<int> element;  // each element's number in the whole
  std::vector<int> pair;     // each pair's number in the whole: a bond's index; a contact's
                             // number in the whole the part was taken from, or -1 once the
                             // processes have searched their own contacts (a contact is then
                             // known by its two elements)
  // each halo element's owner and its place there: (process, index in the owner's part)
  std::vector<std::pair<int, int>> halo_from;
};

// Each process's part of `whole`, found in one pass over it: its elements (own ascending, then
// halo ascending), its pairs (ascending), those of them evaluated (in whole.schedule's order),
// and its halo's owners; numbers in the whole.
struct PartLists {
  std::vector<int> element, pair, evaluated;
  std::size_t owned = 0;
  std::vector<std::pair<int, int>> halo_from;
};
std::vector<PartLists> part_lists(const Simulation& whole, const Decomposition& d);

// The index in a part of element `e` of the whole, from the part's `element` list, whose first
// `owned` are its own elements ascending and the rest its halo ascending (e must be in the part)
int index_in_part(const std::vector<int>& element, std::size_t owned, int e);

// A process's part of `whole` (its lists from part_lists()), taken at a contact search; the
// lists the step works from are made by rebuild_pair_lists(part.sim) where it is stepped.
Part part_of(const Simulation& whole, const PartLists& lists);

// Each part's halo from the owners' elements (the parts of one run, in one place).
void refresh_halos(std::vector<Part>& parts);

// The own elements' and pairs' state of every part written back into `whole` (whose elements
// and pairs the parts were taken from): a pair's from the owner of its element i.
void gather_into(Simulation& whole, const std::vector<Part>& parts, const Decomposition& d);

}  // namespace rockdem
