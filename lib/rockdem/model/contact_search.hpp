// contact_search.hpp: candidate pairs closer than a cutoff, for contacts that appear after
// fracture. The cell list is what runs; the brute-force search is kept for tests.
// Both return pairs (i, j), i < j, |u_j - u_i| < cutoff, sorted.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "rockdem/model/state.hpp"

namespace rockdem {

std::vector<std::pair<int, int>> pairs_within_cells(const Array<Vec3>& u, double cutoff);
std::vector<std::pair<int, int>> pairs_within_brute_force(const Array<Vec3>& u,
                                                          double cutoff);

// A contact a search leaves, (i, j), and the place among the contacts before the search of the
// same pair, whose history it keeps, or kNoHistory
struct SearchedContact {
  static constexpr std::size_t kNoHistory = SIZE_MAX;
  int i, j;
  std::size_t kept;
};
// The first n pairs of P as (i, j) pairs, read in place
struct PairsView {
  const Pairs& P;
  std::size_t n;
  std::size_t size() const { return n; }
  std::pair<int, int> operator[](std::size_t k) const { return {P.i[k], P.j[k]}; }
};
// The contacts after a search, in (i, j) order: the candidates but the bonds, each keeping the
// history of the same pair among the old contacts (candidates, bonds and old contacts each
// sorted; `bonds` a list of (i, j) pairs: a vector, or a PairsView). Three sorted lists: one walk.
template <class Bonds>
std::vector<SearchedContact> merge_contacts(const std::vector<std::pair<int, int>>& candidates,
                                            const Bonds& bonds, const std::vector<std::pair<int, int>>& old) {
  std::vector<SearchedContact> out;
  std::size_t bond = 0;
  auto before = old.begin();
  for (const auto& c : candidates) {
    while (bond < bonds.size() && bonds[bond] < c) ++bond;
    if (bond < bonds.size() && bonds[bond] == c) continue;
    while (before != old.end() && *before < c) ++before;
    const bool kept = before != old.end() && *before == c;
    out.push_back({c.first, c.second, kept ? static_cast<std::size_t>(before - old.begin()) : SearchedContact::kNoHistory});
  }
  return out;
}
// The pairs after a search: P's bonds (its first bonds_initial pairs) kept, then the contacts
// `merged`, each unbonded, with the history (fn, fs) of the old contact it keeps (P's pair
// bonds_initial + kept) and its elements numbered by `local`
template <class Local>
void put_searched_contacts(Pairs& P, const std::vector<SearchedContact>& merged, Local&& local) {
  const std::size_t nb = P.bonds_initial;
  std::vector<double> fn(merged.size(), 0.0);
  std::vector<Vec3> fs(merged.size(), Vec3::Zero());
  for (std::size_t k = 0; k < merged.size(); ++k)
    if (merged[k].kept != SearchedContact::kNoHistory) {
      fn[k] = P.fn[nb + merged[k].kept];
      fs[k] = P.fs[nb + merged[k].kept];
    }
  P.resize(nb);
  P.resize(nb + merged.size());  // blank: unbonded contacts
  for (std::size_t k = 0; k < merged.size(); ++k) {
    P.i[nb + k] = local(merged[k].i);
    P.j[nb + k] = local(merged[k].j);
    P.fn[nb + k] = fn[k];
    P.fs[nb + k] = fs[k];
  }
}

}  // namespace rockdem
