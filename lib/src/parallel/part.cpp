#include "rockdem/parallel/part.hpp"

#include <algorithm>
#include <stdexcept>

#include "rockdem/io/state_fields.hpp"

namespace rockdem {

namespace {

void copy_elements(Elements& to, std::size_t k, const Elements& from, std::size_t e) {
  element_fields([&](auto f) { (to.*f.member)[k] = (from.*f.member)[e]; });
}

void copy_wall_contacts(std::array<WallContacts, 2>& to, std::size_t k,
                        const std::array<WallContacts, 2>& from, std::size_t e) {
  for (int w = 0; w < 2; ++w) wall_contact_fields([&](auto f) { (to[w].*f.member)[k] = (from[w].*f.member)[e]; });
}

// every field but its elements, which the caller numbers
void copy_pair(Pairs& to, std::size_t k, const Pairs& from, std::size_t p) {
  pair_fields([&](auto f) {
    if (f.role != FieldRole::ends && to.holds(f)) (to.*f.member)[k] = (from.*f.member)[p];
  });
}

}  // namespace

std::vector<PartLists> part_lists(const Simulation& whole, const Decomposition& d) {
  const std::size_t n = whole.el.size(), np = whole.pairs.size();
  const int processes = d.processes();
  std::vector<PartElements> elements = part_elements(d, whole.el.u);
  std::vector<int> owner(n), place(n);  // each element's process and its index in that part
  for (int r = 0; r < processes; ++r)
    for (std::size_t k = 0; k < elements[r].owned.size(); ++k) {
      owner[elements[r].owned[k]] = r;
      place[elements[r].owned[k]] = static_cast<int>(k);
    }
  const auto in = [](const std::vector<int>& sorted, int e) { return std::binary_search(sorted.begin(), sorted.end(), e); };
  // The halo: the elements within its width of the brick, and the other element of any pair
  // of an own element that reaches farther: a broken bond whose ends have moved apart (it
  // counts in its elements' rotation constraint), a bond stretched that far but intact or a
  // contact whose force is stored (elements thrown by an unstable time step), a contact after a
  // restore (the parts taken from positions moved since the search). So every pair is elements by
  // the owners of both its elements.
  std::vector<std::vector<int>> far(processes);
  for (std::size_t p = 0; p < np; ++p)
    for (auto [a, b] : {std::pair{whole.pairs.i[p], whole.pairs.j[p]}, {whole.pairs.j[p], whole.pairs.i[p]}})
      if (owner[b] != owner[a] && !in(elements[owner[a]].halo, b)) far[owner[a]].push_back(b);
  std::vector<PartLists> out(processes);
  for (int r = 0; r < processes; ++r) {
    std::vector<int>& halo = elements[r].halo;
    halo.insert(halo.end(), far[r].begin(), far[r].end());
    std::sort(halo.begin(), halo.end());
    halo.erase(std::unique(halo.begin(), halo.end()), halo.end());
    out[r].element = elements[r].owned;
    out[r].element.insert(out[r].element.end(), halo.begin(), halo.end());
    out[r].owned = elements[r].owned.size();
    for (int e : halo) out[r].halo_from.emplace_back(owner[e], place[e]);
  }
  const auto taking_parts = [&](int p, auto&& add) {
    add(owner[whole.pairs.i[p]]);
    if (owner[whole.pairs.j[p]] != owner[whole.pairs.i[p]]) add(owner[whole.pairs.j[p]]);
  };
  for (std::size_t p = 0; p < np; ++p)
    taking_parts(static_cast<int>(p), [&](int r) { out[r].pair.push_back(static_cast<int>(p)); });
  for (int p : whole.schedule.eval_pair) taking_parts(p, [&](int r) { out[r].evaluated.push_back(p); });
  return out;
}

int index_in_part(const std::vector<int>& element, std::size_t owned, int e) {
  const auto own_end = element.begin() + static_cast<long>(owned);
  auto at = std::lower_bound(element.begin(), own_end, e);
  if (at == own_end || *at != e) at = std::lower_bound(own_end, element.end(), e);
  return static_cast<int>(at - element.begin());
}

Part part_of(const Simulation& whole, const PartLists& lists) {
  Part part;
  part.element = lists.element;
  part.pair = lists.pair;
  part.halo_from = lists.halo_from;
  // elements index of an element (own and halo each ascending), of a pair (ascending)
  const auto in_part = [&](int e) { return index_in_part(part.element, lists.owned, e); };
  const auto pair_in_part = [&](int p) {
    return static_cast<int>(std::lower_bound(part.pair.begin(), part.pair.end(), p) - part.pair.begin());
  };

  Simulation& s = part.sim;
  s.cfg = whole.cfg;
  s.el.resize(part.element.size());
  for (auto& wc : s.wall_contacts) wc.resize(part.element.size());
  s.schedule.u_at_search.resize(part.element.size());
  for (std::size_t k = 0; k < part.element.size(); ++k) {
    copy_elements(s.el, k, whole.el, part.element[k]);
    copy_wall_contacts(s.wall_contacts, k, whole.wall_contacts, part.element[k]);
    s.schedule.u_at_search[k] = whole.schedule.u_at_search[part.element[k]];
  }
  s.pairs.moments = whole.pairs.moments;
  s.pairs.resize(part.pair.size());
  s.pairs.bonds_initial = static_cast<std::size_t>(
      std::lower_bound(part.pair.begin(), part.pair.end(), static_cast<int>(whole.pairs.bonds_initial)) - part.pair.begin());
  for (std::size_t k = 0; k < part.pair.size(); ++k) {
    const int p = part.pair[k];
    s.pairs.i[k] = in_part(whole.pairs.i[p]);  // the whole's orientation kept: i the lower number
    s.pairs.j[k] = in_part(whole.pairs.j[p]);
    copy_pair(s.pairs, k, whole.pairs, p);
  }
  s.walls = whole.walls;
  s.step = whole.step;
  s.halo_begin = lists.owned;
  s.schedule.skin = whole.schedule.skin;
  s.schedule.searches = whole.schedule.searches;
  for (int p : lists.evaluated) s.schedule.eval_pair.push_back(pair_in_part(p));
  return part;
}

void refresh_halos(std::vector<Part>& parts) {
  for (Part& part : parts) {
    Elements& E = part.sim.el;
    for (std::size_t m = 0; m < part.halo_from.size(); ++m) {
      const auto [q, at] = part.halo_from[m];
      const Elements& O = parts[q].sim.el;
      const std::size_t k = part.sim.halo_begin + m;
      element_fields([&](auto f) {
        if (kHaloFields(f.role)) (E.*f.member)[k] = (O.*f.member)[at];
      });
    }
  }
}

void gather_into(Simulation& whole, const std::vector<Part>& parts, const Decomposition& d) {
  if (static_cast<int>(parts.size()) != d.processes())
    throw std::logic_error("gather_into: one part per process");
  for (const Part& part : parts) {
    const Simulation& s = part.sim;
    for (std::size_t k = 0; k < s.halo_begin; ++k) {
      copy_elements(whole.el, part.element[k], s.el, k);
      copy_wall_contacts(whole.wall_contacts, part.element[k], s.wall_contacts, k);
    }
    for (std::size_t k = 0; k < part.pair.size(); ++k)
      if (static_cast<std::size_t>(s.pairs.i[k]) < s.halo_begin)  // its element i is this part's
        copy_pair(whole.pairs, part.pair[k], s.pairs, k);
  }
  whole.walls = parts.front().sim.walls;
  whole.step = parts.front().sim.step;
}

}  // namespace rockdem
