// The paper's sample (4163 elements, 22,372 bonds), weak bonds, contact search.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "rockdem/analysis/clusters.hpp"
#include "rockdem/model/contact_search.hpp"
#include "rockdem/model/sample.hpp"
#include "rockdem/model/simulation.hpp"

using namespace rockdem;

TEST_CASE("the paper's block: 4163 elements - 22372 bonds - all at 2 r0", "[sample]") {
  const double r0 = 0.05;
  const FccBlock b = fcc_block({15, 15, 37}, r0);
  CHECK(b.positions.size() == 4163);  // paper, Table 2
  CHECK(b.bonds.size() == 22372);     // the paper: every touching pair bonded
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

// rockdem bench times a step's phases (StepPhases): the timing changes no bit of the state, and
// the parts of each thread fit within the step they were timed in (one clock, omp_get_wtime:
// a part can only overlap the step's wall, never exceed it; zero-width parts are allowed).
TEST_CASE("a step timed by parts: the same state, and parts within the step", "[step][phases]") {
  CaseConfig cfg;
  cfg.sample.grid = {9, 9, 21};
  cfg.loading.strain_rate = 0.01 / (300 * cfg.loading.dt);  // 1% in 300 steps: bonds break
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  Simulation plain = make_simulation(cfg), timed = plain;
  StepPhases ph;
  for (int k = 0; k < 300; ++k) {
    advance(plain);
    advance(timed, &ph);
  }
  omp_set_num_threads(threads);
  REQUIRE(plain.pairs.size() == timed.pairs.size());
  CHECK(std::count(plain.pairs.state.begin(), plain.pairs.state.end(), PairState::broken) > 0);
  for (std::size_t e = 0; e < plain.el.size(); ++e) {
    REQUIRE(std::memcmp(&plain.el.u[e], &timed.el.u[e], sizeof(Vec3)) == 0);
    REQUIRE(std::memcmp(&plain.el.phi[e], &timed.el.phi[e], sizeof(Vec3)) == 0);
  }
  CHECK(std::memcmp(plain.pairs.fs.data(), timed.pairs.fs.data(),
                    plain.pairs.size() * sizeof(Vec3)) == 0);
  CHECK(ph.steps == 300);
  REQUIRE(ph.thread.size() >= 2u);
  for (int t = 0; t < 2; ++t) {
    double sum = 0.0;
    for (double x : ph.thread[t]) {
      CHECK(x >= 0.0);
      sum += x;
    }
    CHECK(sum <= ph.step);
    CHECK(ph.thread[t][StepPhases::pairs] > 0.0);  // each of 2 threads had pairs to compute
  }
}
