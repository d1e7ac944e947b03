// Parts of a fracturing block on separate processes (MPI): each part stepped by the step
// kernel, its halo exchanged by messages after every step (halo_exchange.hpp), and at every
// contact search the whole gathered on every process, searched, and the parts taken again from
// it. Expected: every element and every pair bitwise as in the one-process run that process 0
// steps alongside, at every search and at the end (exact: the parts sum the same terms in the
// same order). Exit 0 when so, 1 otherwise.
//
//   mpirun -np N parts_over_processes AxBxC      (N = A B C)
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "rockdem/io/case_file.hpp"
#include "rockdem/kernel/halo_exchange.hpp"
#include "rockdem/kernel/step_kernel.hpp"

using namespace rockdem;

namespace {

constexpr int kElementDoubles = 8 * 3 + 4 + 2 * 7;  // the element's eight vectors, four energies, two wall contacts
constexpr int kPairDoubles = 1 + 1 + 3 + 8;       // cohesion, fn, fs, the force record

// Every process's own elements and the pairs whose element i it owns, written into `whole` on
// every process: the test's stand-in for a contact search among processes.
void gather_whole(Simulation& whole, const LocalState& L, MPI_Comm comm) {
  std::vector<int> ids;
  std::vector<double> vals;
  for (std::size_t k = 0; k < L.sim.halo_begin; ++k) {
    ids.push_back(L.element[k]);
    const Elements& E = L.sim.el;
    for (const Vec3* v : {&E.u[k], &E.u_prev[k], &E.v[k], &E.phi[k], &E.phi_prev[k], &E.omega[k], &E.force[k], &E.moment[k]})
      vals.insert(vals.end(), v->data(), v->data() + 3);
    vals.insert(vals.end(), {E.wall_work[k], E.viscous[k], E.friction[k], E.released[k]});
    for (const WallContacts& C : L.sim.wall_contacts) {
      vals.insert(vals.end(), C.fs[k].data(), C.fs[k].data() + 3);
      vals.push_back(C.fn[k]);
      vals.insert(vals.end(), C.f[k].data(), C.f[k].data() + 3);
    }
  }
  const int own = static_cast<int>(ids.size());
  for (std::size_t k = 0; k < L.pair.size(); ++k) {
    if (static_cast<std::size_t>(L.sim.pairs.i[k]) >= L.sim.halo_begin) continue;
    const Pairs& P = L.sim.pairs;
    ids.push_back(L.pair[k]);
    ids.push_back(static_cast<int>(P.state[k]));
    vals.push_back(P.cohesion[k]);
    vals.push_back(P.fn[k]);
    vals.insert(vals.end(), P.fs[k].data(), P.fs[k].data() + 3);
    const double* rec = reinterpret_cast<const double*>(&P.force[k]);
    vals.insert(vals.end(), rec, rec + 8);
  }
  int size = 0;
  MPI_Comm_size(comm, &size);
  const int counts[3] = {own, static_cast<int>(ids.size()), static_cast<int>(vals.size())};
  std::vector<int> all(3 * size);
  MPI_Allgather(counts, 3, MPI_INT, all.data(), 3, MPI_INT, comm);
  std::vector<int> n_ids(size), n_vals(size), at_ids(size + 1, 0), at_vals(size + 1, 0);
  for (int q = 0; q < size; ++q) {
    n_ids[q] = all[3 * q + 1];
    n_vals[q] = all[3 * q + 2];
    at_ids[q + 1] = at_ids[q] + n_ids[q];
    at_vals[q + 1] = at_vals[q] + n_vals[q];
  }
  std::vector<int> g_ids(at_ids[size]);
  std::vector<double> g_vals(at_vals[size]);
  MPI_Allgatherv(ids.data(), counts[1], MPI_INT, g_ids.data(), n_ids.data(), at_ids.data(), MPI_INT, comm);
  MPI_Allgatherv(vals.data(), counts[2], MPI_DOUBLE, g_vals.data(), n_vals.data(), at_vals.data(), MPI_DOUBLE, comm);
  for (int q = 0; q < size; ++q) {
    const int* id = &g_ids[at_ids[q]];
    const double* v = &g_vals[at_vals[q]];
    for (int m = 0; m < all[3 * q]; ++m, v += kElementDoubles) {
      const int e = id[m];
      Elements& E = whole.el;
      int o = 0;
      for (Vec3* w : {&E.u[e], &E.u_prev[e], &E.v[e], &E.phi[e], &E.phi_prev[e], &E.omega[e], &E.force[e], &E.moment[e]}) {
        *w = Vec3(v[o], v[o + 1], v[o + 2]);
        o += 3;
      }
      for (auto* x : {&E.wall_work, &E.viscous, &E.friction, &E.released}) (*x)[e] = v[o++];
      for (WallContacts& C : whole.wall_contacts) {
        C.fs[e] = Vec3(v[o], v[o + 1], v[o + 2]);
        C.fn[e] = v[o + 3];
        C.f[e] = Vec3(v[o + 4], v[o + 5], v[o + 6]);
        o += 7;
      }
    }
    for (int m = all[3 * q]; m < n_ids[q]; m += 2, v += kPairDoubles) {
      const int p = id[m];
      Pairs& P = whole.pairs;
      P.state[p] = static_cast<PairState>(id[m + 1]);
      P.cohesion[p] = v[0];
      P.fn[p] = v[1];
      P.fs[p] = Vec3(v[2], v[3], v[4]);
      std::copy(v + 5, v + 13, reinterpret_cast<double*>(&P.force[p]));
    }
  }
  whole.walls = L.sim.walls;
  whole.step = L.sim.step;
}

// elements and pairs of `a` that differ from `b` in any bit of state
long differences(const Simulation& a, const Simulation& b) {
  long bad = 0;
  for (std::size_t e = 0; e < a.el.size(); ++e)
    bad += !(a.el.u[e] == b.el.u[e] && a.el.u_prev[e] == b.el.u_prev[e] && a.el.v[e] == b.el.v[e] &&
             a.el.phi[e] == b.el.phi[e] && a.el.phi_prev[e] == b.el.phi_prev[e] && a.el.omega[e] == b.el.omega[e] &&
             a.el.force[e] == b.el.force[e] &&
             a.el.moment[e] == b.el.moment[e]);
  if (a.pairs.size() != b.pairs.size()) return bad + 1;
  for (std::size_t p = 0; p < a.pairs.size(); ++p)
    bad += !(a.pairs.i[p] == b.pairs.i[p] && a.pairs.j[p] == b.pairs.j[p] && a.pairs.state[p] == b.pairs.state[p] &&
             a.pairs.fn[p] == b.pairs.fn[p] && a.pairs.fs[p] == b.pairs.fs[p]);
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::array<int, 3> grid{};
  if (argc != 2 || std::sscanf(argv[1], "%dx%dx%d", &grid[0], &grid[1], &grid[2]) != 3 ||
      grid[0] * grid[1] * grid[2] != size) {
    if (rank == 0) std::fprintf(stderr, "usage: mpirun -np N parts_over_processes AxBxC (A B C = N)\n");
    MPI_Finalize();
    return 2;
  }
  // the block of the unit test (test_local_state.cpp): it breaks apart, with contact searches
  // and elements that change process
  const CaseConfig cfg = read_case_file(ROCKDEM_CASES_DIR "/case_a.toml",
                                        {"sample.grid=[5, 5, 11]", "material.cohesion=5.0",
                                         "sample.weak_fraction=0.05", "sample.weak_seed=7",
                                         "loading.strain_rate=0.05"});
  const long steps = 6000;
  Simulation whole = make_simulation(cfg);
  Simulation serial = rank == 0 ? make_simulation(cfg) : Simulation{};
  Vec3 lo = whole.el.u[0], hi = lo;
  for (const Vec3& p : whole.el.u) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Decomposition d = decompose(size, lo, hi, halo_width(cfg.material.r0), grid);
  LocalState part = local_state(whole, d, rank);
  HaloExchange x = plan_halo_exchange(part, MPI_COMM_WORLD);
  long searches = 0, differing = 0;
  for (long step = 0; step < steps; ++step) {
    if (rank == 0) advance(serial);
    const double mine = step_kernel().step(part.sim, nullptr).moved2;
    double moved2 = 0.0;
    MPI_Allreduce(&mine, &moved2, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);  // a maximum: any order
    exchange_halo(part, x);
    const bool search = std::sqrt(moved2) > 0.5 * whole.schedule.skin;
    if (search || step == steps - 1) {
      gather_whole(whole, part, MPI_COMM_WORLD);
      if (rank == 0) differing += differences(whole, serial);
    }
    if (search) {
      search_contacts(whole);
      part = local_state(whole, d, rank);
      x = plan_halo_exchange(part, MPI_COMM_WORLD);
      ++searches;
    }
  }
  int code = 0;
  if (rank == 0) {
    const long serial_searches = serial.schedule.searches - 1;  // less the one at t = 0
    std::printf("parts_over_processes %s: %ld steps, %ld searches (one process: %ld), %ld differing states\n",
                argv[1], steps, searches, serial_searches, differing);
    code = differing == 0 && searches == serial_searches && searches > 3 ? 0 : 1;
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return code;
}
