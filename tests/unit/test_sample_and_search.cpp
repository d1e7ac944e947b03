// The paper's sample (4163 elements, 22,372 bonds), weak bonds, contact search.
#include <catch2/catch.hpp>

#include <omp.h>

#include <random>

#include "rockdem/clusters.hpp"
#include "rockdem/contact_search.hpp"
#include "rockdem/sample.hpp"

using namespace rockdem;

TEST_CASE("the paper's block: 4163 elements - 22372 bonds - all at 2 r0", "[sample]") {
  const double r0 = 0.05;
  const FccBlock b = fcc_block({15, 15, 37}, r0);
  CHECK(b.positions.size() == 4163);  // paper, Table 2
  CHECK(b.bonds.size() == 22372);     // issue 2: all touching pairs
  for (const auto& [i, j] : b.bonds) {
    REQUIRE(i < j);
    REQUIRE(std::abs((b.positions[j] - b.positions[i]).norm() - 2 * r0) < 1e-14);
  }
  // every pair within 2 r0 (1 + 1e-9) is a bond: the brute-force search finds exactly them
  const Array<Vec3> at(b.positions.begin(), b.positions.end());
  const auto near = pairs_within_brute_force(at, 2 * r0 * (1 + 1e-9));
  CHECK(near == b.bonds);
  // the next shell of fcc is at 2 r0 sqrt(2)
  CHECK(pairs_within_brute_force(at, 2 * r0 * std::sqrt(2.0) * (1 - 1e-9)).size() == b.bonds.size());
}

TEST_CASE("weak bonds: exactly round(f n) of them - cohesion below c - reproducible", "[sample]") {
  const auto a = bond_cohesions(22372, 127.0, 0.01, 7);
  const auto b = bond_cohesions(22372, 127.0, 0.01, 7);
  const auto c = bond_cohesions(22372, 127.0, 0.01, 8);
  CHECK(a == b);
  CHECK(a != c);
  const auto weak = std::count_if(a.begin(), a.end(), [](double x) { return x < 127.0; });
  CHECK(weak == 224);  // round(0.01 * 22372)
  CHECK(*std::min_element(a.begin(), a.end()) >= 0.0);
}

// The cell list splits the elements between threads and joins their lists in order: the same
// sorted list as the brute force for any number of threads (3 leaves uneven shares).
TEST_CASE("cell list and brute force find the same pairs", "[search]") {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int threads = omp_get_max_threads();
  for (double cutoff : {0.05, 0.11, 0.3}) {
    Array<Vec3> p(500);
    for (auto& x : p) x = Vec3(u(gen), u(gen), 2.5 * u(gen));
    const auto want = pairs_within_brute_force(p, cutoff);
    for (int t : {1, 2, 3}) {
      omp_set_num_threads(t);
      CHECK(pairs_within_cells(p, cutoff) == want);
    }
  }
  omp_set_num_threads(threads);
}

TEST_CASE("clusters of intact bonds", "[clusters]") {
  Pairs P;
  P.resize(3);
  P.bonds_initial = 3;
  P.i = {0, 1, 3};
  P.j = {1, 2, 4};
  P.state = {PairState::bonded, PairState::bonded, PairState::broken};
  const auto id = bonded_clusters(5, P);
  CHECK(id[0] == 0);  // {0,1,2} is the largest
  CHECK(id[1] == 0);
  CHECK(id[2] == 0);
  CHECK(id[3] != id[4]);  // the broken bond does not join 3 and 4
}
