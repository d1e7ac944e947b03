#include "decompose.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "rockdem/io/state_fields.hpp"
#include "rockdem/parallel/decomposition.hpp"
#include "rockdem/model/sample.hpp"

namespace {

// What a process receives of each halo element per step (halo_exchange.hpp): u and phi at t
// (its u and phi at t - dt are those received the step before).
constexpr long kHaloBytesPerElement = rockdem::packed_bytes(rockdem::kElementFields, rockdem::kStepHaloFields);

struct ProcessLoad {
  long owned = 0, halo = 0, pairs = 0, crossing = 0;
  std::set<int> from, to;  // processes it receives halo elements from, and sends its own to
};

}  // namespace

int decompose_main(const rockdem::CaseConfig& cfg, int processes, std::array<int, 3> grid, bool json) {
  using namespace rockdem;
  const FccBlock sample = case_sample(cfg);
  Array<Vec3> u(sample.positions.begin(), sample.positions.end());
  const Decomposition d = case_decomposition(cfg, processes, grid);

  std::vector<int> owner(u.size());
  std::vector<ProcessLoad> load(processes);
  for (std::size_t e = 0; e < u.size(); ++e) {
    owner[e] = d.owner(u[e]);
    ++load[owner[e]].owned;
    for (int r : d.needed_by(u[e])) {
      ++load[r].halo;
      load[r].from.insert(owner[e]);
      load[owner[e]].to.insert(r);
    }
  }
  for (const auto& [i, j] : sample.bonds) {  // at t = 0 the pairs are the bonds
    ++load[owner[i]].pairs;
    if (owner[j] != owner[i]) {
      ++load[owner[j]].pairs;
      ++load[owner[i]].crossing;
      ++load[owner[j]].crossing;
    }
  }
  long most = 0, pairs = 0;
  for (const ProcessLoad& l : load) {
    most = std::max(most, l.owned);
    pairs += l.pairs;
  }
  const double imbalance = static_cast<double>(most) * processes / static_cast<double>(u.size());
  const double repeated = static_cast<double>(pairs) / static_cast<double>(sample.bonds.size());

  if (json) {
    nlohmann::json out = {{"case", cfg.name}, {"processes", processes},
                          {"grid", d.dims}, {"halo_m", d.halo},
                          {"elements", u.size()}, {"bonds", sample.bonds.size()},
                          {"halo_bytes_per_element_step", kHaloBytesPerElement},
                          {"owned_imbalance", imbalance}, {"pairs_evaluated_per_pair", repeated}};
    for (int r = 0; r < processes; ++r) {
      const ProcessLoad& l = load[r];
      out["process"].push_back({{"rank", r}, {"coords", d.coords_of(r)}, {"owned", l.owned},
                                {"halo", l.halo}, {"pairs", l.pairs}, {"crossing_pairs", l.crossing},
                                {"receives_from", l.from.size()}, {"sends_to", l.to.size()},
                                {"halo_bytes_per_step", l.halo * kHaloBytesPerElement}});
    }
    std::cout << out.dump(1) << "\n";
  } else {
    std::printf("%s: %zu elements, %zu bonds, %d processes on a %dx%dx%d grid, halo %.4g m\n",
                cfg.name.c_str(), u.size(), sample.bonds.size(), processes, d.dims[0], d.dims[1],
                d.dims[2], d.halo);
    std::printf("%6s %9s %9s %9s %10s %9s %6s %6s %12s\n", "rank", "brick", "owned", "halo", "pairs",
                "crossing", "from", "to", "halo B/step");
    for (int r = 0; r < processes; ++r) {
      const ProcessLoad& l = load[r];
      const auto c = d.coords_of(r);
      const std::string brick = std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]);
      std::printf("%6d %9s %9ld %9ld %10ld %9ld %6zu %6zu %12ld\n", r, brick.c_str(), l.owned, l.halo, l.pairs,
                  l.crossing, l.from.size(), l.to.size(), l.halo * kHaloBytesPerElement);
    }
    std::printf("largest share of elements %.3f x the mean; pairs evaluated %.4f x (a crossing pair on both sides)\n",
                imbalance, repeated);
  }
  std::cout.flush();
  return std::cout ? 0 : 1;
}
