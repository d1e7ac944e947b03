#include "rockdem/kernel/local_state.hpp"

#include <algorithm>
#include <stdexcept>

namespace rockdem {

namespace {

void copy_elements(Elements& to, std::size_t k, const Elements& from, std::size_t e) {
  for (auto [t, f] : {std::pair{&to.u, &from.u}, {&to.u_prev, &from.u_prev}, {&to.v, &from.v},
                      {&to.phi, &from.phi}, {&to.phi_prev, &from.phi_prev}, {&to.omega, &from.omega},
                      {&to.force, &from.force}, {&to.moment, &from.moment}})
    (*t)[k] = (*f)[e];
  for (auto [t, f] : {std::pair{&to.wall_work, &from.wall_work}, {&to.viscous, &from.viscous},
                      {&to.friction, &from.friction}, {&to.released, &from.released}})
    (*t)[k] = (*f)[e];
}

void copy_wall_contacts(std::array<WallContacts, 2>& to, std::size_t k,
                        const std::array<WallContacts, 2>& from, std::size_t e) {
  for (int w = 0; w < 2; ++w) {
    to[w].fs[k] = from[w].fs[e];
    to[w].fn[k] = from[w].fn[e];
    to[w].f[k] = from[w].f[e];
  }
}

void copy_pair(Pairs& to, std::size_t k, const Pairs& from, std::size_t p) {
  to.state[k] = from.state[p];
  to.cohesion[k] = from.cohesion[p];
  to.fn[k] = from.fn[p];
  to.fs[k] = from.fs[p];
  to.force[k] = from.force[p];
}

}  // namespace

LocalState local_state(const Simulation& g, const Decomposition& d, int rank) {
  const std::size_t n = g.el.size(), np = g.pairs.size();
  std::vector<int> owner(n), place(n);  // each element's process and its index there
  std::vector<int> owned_by(d.processes(), 0);
  for (std::size_t e = 0; e < n; ++e) {
    owner[e] = d.owner(g.el.u[e]);
    place[e] = owned_by[owner[e]]++;
  }
  LocalElements held = local_elements(d, rank, g.el.u);
  std::vector<char> evaluated(np, 0);
  for (int p : g.schedule.eval_pair) evaluated[p] = 1;
  // The halo: the elements within its width of the brick, and the other element of any pair
  // of an own element that is evaluated although it reaches farther (a bond stretched that far
  // but intact, a contact whose force is stored: elements thrown by an unstable time step)
  std::vector<char> in_halo(n, 0);
  for (int e : held.halo) in_halo[e] = 1;
  for (std::size_t p = 0; p < np; ++p)
    if (evaluated[p])
      for (auto [a, b] : {std::pair{g.pairs.i[p], g.pairs.j[p]}, {g.pairs.j[p], g.pairs.i[p]}})
        if (owner[a] == rank && owner[b] != rank && !in_halo[b]) {
          in_halo[b] = 1;
          held.halo.push_back(b);
        }
  std::sort(held.halo.begin(), held.halo.end());  // ascending global number
  LocalState L;
  L.element = held.owned;
  L.element.insert(L.element.end(), held.halo.begin(), held.halo.end());
  std::vector<int> local(n, -1);
  for (std::size_t k = 0; k < L.element.size(); ++k) local[L.element[k]] = static_cast<int>(k);
  for (int e : held.halo) L.halo_from.emplace_back(owner[e], place[e]);

  std::vector<int> local_pair(np, -1);
  std::size_t bonds = 0;
  for (std::size_t p = 0; p < np; ++p) {
    const int i = g.pairs.i[p], j = g.pairs.j[p];
    if (owner[i] != rank && owner[j] != rank) continue;
    // an idle pair (apart by more than the reach, no force stored) beyond the halo: its law
    // gives zeros until the next search, and the global state keeps it
    if (local[i] < 0 || local[j] < 0) continue;
    local_pair[p] = static_cast<int>(L.pair.size());
    L.pair.push_back(static_cast<int>(p));
    bonds += p < g.pairs.bonds_initial;
  }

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
  s.pairs.bonds_initial = bonds;
  for (std::size_t k = 0; k < L.pair.size(); ++k) {
    const int p = L.pair[k];
    s.pairs.i[k] = local[g.pairs.i[p]];  // the global orientation kept: i the lower global number
    s.pairs.j[k] = local[g.pairs.j[p]];
    copy_pair(s.pairs, k, g.pairs, p);
  }
  s.walls = g.walls;
  s.step = g.step;
  s.halo_begin = held.owned.size();
  s.schedule.skin = g.schedule.skin;
  s.schedule.searches = g.schedule.searches;
  for (int p : g.schedule.eval_pair)
    if (local_pair[p] >= 0) s.schedule.eval_pair.push_back(local_pair[p]);
  rebuild_pair_lists(s);
  return L;
}

void refresh_halos(std::vector<LocalState>& parts) {
  for (LocalState& L : parts) {
    Elements& E = L.sim.el;
    for (std::size_t m = 0; m < L.halo_from.size(); ++m) {
      const auto [q, at] = L.halo_from[m];
      const Elements& O = parts[q].sim.el;
      const std::size_t k = L.sim.halo_begin + m;
      E.u[k] = O.u[at];
      E.u_prev[k] = O.u_prev[at];
      E.phi[k] = O.phi[at];
      E.phi_prev[k] = O.phi_prev[at];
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
