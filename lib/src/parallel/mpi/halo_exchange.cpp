#include "rockdem/parallel/mpi/halo_exchange.hpp"

#include <algorithm>

#include "rockdem/io/state_fields.hpp"
#include "rockdem/parallel/mpi/collectives.hpp"

namespace rockdem {

namespace {

constexpr std::size_t kHaloBytes = packed_bytes(kElementFields, kStepHaloFields);  // per element

// The step's leapfrog makes u_prev and phi_prev the u and phi it started from (leapfrog.hpp):
// for a halo element, those it received at the last exchange (or with the halo at a search)
void keep_as_previous(Elements& E, int e) {
  E.u_prev[e] = E.u[e];
  E.phi_prev[e] = E.phi[e];
}

}  // namespace

HaloExchange plan_halo_exchange(const Part& part, MPI_Comm comm) {
  int size = 0;
  MPI_Comm_size(comm, &size);
  // what this process asks of each owner: the indices in the owners' parts, in halo order
  std::vector<std::vector<int>> ask(size), fill(size);
  for (std::size_t m = 0; m < part.halo_from.size(); ++m) {
    const auto [owner, at] = part.halo_from[m];
    ask[owner].push_back(at);
    fill[owner].push_back(static_cast<int>(part.sim.halo_begin + m));
  }
  // what each owner is asked for, by asker (the bytes moved are the search's to count, not the plan's)
  std::uint64_t moved = 0;
  std::vector<int> asked_at;
  const std::vector<int> flat_asked = exchanged(ask, comm, moved, &asked_at);
  HaloExchange x;
  x.comm = comm;
  for (int q = 0; q < size; ++q) {
    if (ask[q].empty() && asked_at[q] == asked_at[q + 1]) continue;
    x.peers.push_back(q);
    x.send.emplace_back(flat_asked.begin() + asked_at[q], flat_asked.begin() + asked_at[q + 1]);
    x.fill.push_back(fill[q]);
    x.out.emplace_back(kHaloBytes * x.send.back().size());
    x.in.emplace_back(kHaloBytes * x.fill.back().size());
  }
  return x;
}

void exchange_halo(Part& part, HaloExchange& x) {
  Elements& E = part.sim.el;
  const std::size_t n = x.peers.size();
  std::vector<MPI_Request> req(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    MPI_Irecv(x.in[k].data(), static_cast<int>(x.in[k].size()), MPI_BYTE, x.peers[k], 0, x.comm, &req[2 * k]);
    char* b = x.out[k].data();
    for (int e : x.send[k]) {
      pack(kElementFields, kStepHaloFields, E, e, b);
      b += kHaloBytes;
    }
    MPI_Isend(x.out[k].data(), static_cast<int>(x.out[k].size()), MPI_BYTE, x.peers[k], 0, x.comm, &req[2 * k + 1]);
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  for (std::size_t k = 0; k < n; ++k) {
    const char* b = x.in[k].data();
    for (int e : x.fill[k]) {
      keep_as_previous(E, e);
      unpack(kElementFields, kStepHaloFields, E, e, b);
      b += kHaloBytes;
    }
  }
}

}  // namespace rockdem
