#include "rockdem/parallel/local_state.hpp"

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
    if (f.role != FieldRole::ends) (to.*f.member)[k] = (from.*f.member)[p];
  });
}

}  // namespace

std::vector<PartLists> part_lists(const Simulation& g, const Decomposition& d) {
  const std::size_t n = g.el.size(), np = g.pairs.size();
  const int processes = d.processes();
  std::vector<LocalElements> held = local_elements(d, g.el.u);
  std::vector<int> owner(n), place(n);  // each element's process and its index there
  for (int r = 0; r < processes; ++r)
    for (std::size_t k = 0; k < held[r].owned.size(); ++k) {
      owner[held[r].owned[k]] = r;
      place[held[r].owned[k]] = static_cast<int>(k);
    }
  const auto in = [](const std::vector<int>& sorted, int e) { return std::binary_search(sorted.begin(), sorted.end(), e); };
  // The halo: the elements within its width of the brick, and the other element of any pair
  // of an own element that reaches farther: a broken bond whose ends have moved apart (it
  // counts in its elements' rotation constraint), a bond stretched that far but intact or a
  // contact whose force is stored (elements thrown by an unstable time step), a contact after a
  // restore (the parts taken from positions moved since the search). So every pair is held by
  // the owners of both its elements.
  std::vector<std::vector<int>> far(processes);
  for (std::size_t p = 0; p < np; ++p)
    for (auto [a, b] : {std::pair{g.pairs.i[p], g.pairs.j[p]}, {g.pairs.j[p], g.pairs.i[p]}})
      if (owner[b] != owner[a] && !in(held[owner[a]].halo, b)) far[owner[a]].push_back(b);
  std::vector<PartLists> out(processes);
  for (int r = 0; r < processes; ++r) {
    std::vector<int>& halo = held[r].halo;
    halo.insert(halo.end(), far[r].begin(), far[r].end());
    std::sort(halo.begin(), halo.end());
    halo.erase(std::unique(halo.begin(), halo.end()), halo.end());
    out[r].element = held[r].owned;
    out[r].element.insert(out[r].element.end(), halo.begin(), halo.end());
    out[r].owned = held[r].owned.size();
    for (int e : halo) out[r].halo_from.emplace_back(owner[e], place[e]);
  }
  const auto holders = [&](int p, auto&& add) {
    add(owner[g.pairs.i[p]]);
    if (owner[g.pairs.j[p]] != owner[g.pairs.i[p]]) add(owner[g.pairs.j[p]]);
  };
  for (std::size_t p = 0; p < np; ++p)
    holders(static_cast<int>(p), [&](int r) { out[r].pair.push_back(static_cast<int>(p)); });
  for (int p : g.schedule.eval_pair) holders(p, [&](int r) { out[r].evaluated.push_back(p); });
  return out;
}

int held_index(const std::vector<int>& element, std::size_t owned, int e) {
  const auto own_end = element.begin() + static_cast<long>(owned);
  auto at = std::lower_bound(element.begin(), own_end, e);
  if (at == own_end || *at != e) at = std::lower_bound(own_end, element.end(), e);
  return static_cast<int>(at - element.begin());
}

LocalState local_state(const Simulation& g, const PartLists& lists) {
  LocalState L;
  L.element = lists.element;
  L.pair = lists.pair;
  L.halo_from = lists.halo_from;
  // held index of an element (own and halo each ascending), of a pair (ascending)
  const auto local = [&](int e) { return held_index(L.element, lists.owned, e); };
  const auto local_pair = [&](int p) {
    return static_cast<int>(std::lower_bound(L.pair.begin(), L.pair.end(), p) - L.pair.begin());
  };

  Simulation& s = L.sim;
  s.cfg = g.cfg;
  s.el.resize(L.element.size());
  for (auto& wc : s.wall_contacts) wc.resize(L.element.size());
  s.schedule.u_at_search.resize(L.element.size());
  for (std::size_t k = 0; k < L.element.size(); ++k) {
    copy_elements(s.el, k, g.el, L.element[k]);
    copy_wall_contacts(s.wall_contacts, k, g.wall_contacts, L.element[k]);
    s.schedule.u_at_search[k] = g.schedule.u_at_search[L.element[k]];
  }
  s.pairs.resize(L.pair.size());
  s.pairs.bonds_initial = static_cast<std::size_t>(
      std::lower_bound(L.pair.begin(), L.pair.end(), static_cast<int>(g.pairs.bonds_initial)) - L.pair.begin());
  for (std::size_t k = 0; k < L.pair.size(); ++k) {
    const int p = L.pair[k];
    s.pairs.i[k] = local(g.pairs.i[p]);  // the global orientation kept: i the lower global number
    s.pairs.j[k] = local(g.pairs.j[p]);
    copy_pair(s.pairs, k, g.pairs, p);
  }
  s.walls = g.walls;
  s.step = g.step;
  s.halo_begin = lists.owned;
  s.schedule.skin = g.schedule.skin;
  s.schedule.searches = g.schedule.searches;
  for (int p : lists.evaluated) s.schedule.eval_pair.push_back(local_pair(p));
  return L;
}

void refresh_halos(std::vector<LocalState>& parts) {
  for (LocalState& L : parts) {
    Elements& E = L.sim.el;
    for (std::size_t m = 0; m < L.halo_from.size(); ++m) {
      const auto [q, at] = L.halo_from[m];
      const Elements& O = parts[q].sim.el;
      const std::size_t k = L.sim.halo_begin + m;
      element_fields([&](auto f) {
        if (kHaloFields(f.role)) (E.*f.member)[k] = (O.*f.member)[at];
      });
    }
  }
}

void gather_into(Simulation& g, const std::vector<LocalState>& parts, const Decomposition& d) {
  if (static_cast<int>(parts.size()) != d.processes())
    throw std::logic_error("gather_into: one part per process");
  for (const LocalState& L : parts) {
    const Simulation& s = L.sim;
    for (std::size_t k = 0; k < s.halo_begin; ++k) {
      copy_elements(g.el, L.element[k], s.el, k);
      copy_wall_contacts(g.wall_contacts, L.element[k], s.wall_contacts, k);
    }
    for (std::size_t k = 0; k < L.pair.size(); ++k)
      if (static_cast<std::size_t>(s.pairs.i[k]) < s.halo_begin)  // its element i is this part's
        copy_pair(g.pairs, L.pair[k], s.pairs, k);
  }
  g.walls = parts.front().sim.walls;
  g.step = parts.front().sim.step;
}

}  // namespace rockdem
