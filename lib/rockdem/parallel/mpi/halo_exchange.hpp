// halo_exchange.hpp: a process's halo brought up to date by messages, for processes in separate
// memories (MPI): the counterpart of refresh_halos() (part.hpp).
//
// Planned once per contact search: each process tells every owner of its halo which of the
// owner's elements are in its halo, in its halo's order; after each step every owner sends each of its
// neighbours the fields of those elements that the step changed (state.hpp's role `halo`: u and
// phi, 48 bytes), one message per neighbour, and each process writes what it receives into its
// halo, its u and phi of the step before becoming u_prev and phi_prev, as the owner's leapfrog
// made them. Values are copied, never summed: the halo is bitwise the owners' elements.
#pragma once
#include <mpi.h>

#include <vector>

#include "rockdem/parallel/part.hpp"

namespace rockdem {

struct HaloExchange {
  MPI_Comm comm = MPI_COMM_NULL;
  std::vector<int> peers;               // processes exchanged with, ascending
  std::vector<std::vector<int>> send;   // per peer: the own elements (index in the part) in its halo, in its order
  std::vector<std::vector<int>> fill;   // per peer: the halo elements (index in the part) it sends, in order
  std::vector<std::vector<char>> out, in;  // per peer: the messages' buffers
};

// The plan of `part` (collective over `comm`: every process of the decomposition calls it).
HaloExchange plan_halo_exchange(const Part& part, MPI_Comm comm);

// One exchange: the halo of `part` from its owners (collective over the plan's processes).
void exchange_halo(Part& part, HaloExchange& x);

}  // namespace rockdem
