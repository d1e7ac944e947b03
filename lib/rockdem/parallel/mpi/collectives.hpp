// collectives.hpp: lists sent between the processes of a communicator as the bytes they hold:
// every process's piece gathered (on process 0 or on all), and each process's list for each
// other process delivered to it. Used by the distributed run and the halo exchange's plan.
#pragma once
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace rockdem {

// An MPI type of sizeof(T) bytes, for records sent as they lie in memory
template <class T>
struct RecordType {
  static_assert(std::is_trivially_copyable_v<T>, "sent as bytes");
  MPI_Datatype type;
  RecordType() {
    MPI_Type_contiguous(static_cast<int>(sizeof(T)), MPI_BYTE, &type);
    MPI_Type_commit(&type);
  }
  ~RecordType() { MPI_Type_free(&type); }
  RecordType(const RecordType&) = delete;
  RecordType& operator=(const RecordType&) = delete;
};

// The pieces `mine` of every process of `comm`, concatenated in process order, on process 0
// (elsewhere empty), or on every process
template <class T>
inline std::vector<T> gathered(const std::vector<T>& mine, MPI_Comm comm, bool on_every_process = false) {
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  const RecordType<T> t;
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(size), at(size + 1, 0);
  if (on_every_process) MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  else MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  for (int q = 0; q < size; ++q) at[q + 1] = at[q] + counts[q];
  std::vector<T> all(rank == 0 || on_every_process ? at[size] : 0);
  if (on_every_process)
    MPI_Allgatherv(mine.data(), n, t.type, all.data(), counts.data(), at.data(), t.type, comm);
  else
    MPI_Gatherv(mine.data(), n, t.type, all.data(), counts.data(), at.data(), t.type, 0, comm);
  return all;
}

// Each process's `to[q]` sent to process q: what every process sent this one, concatenated in
// process order; `from` (when given) gets where each sender's piece starts (size + 1 entries).
// Adds to `moved` the bytes to and from other processes.
template <class T>
inline std::vector<T> exchanged(const std::vector<std::vector<T>>& to, MPI_Comm comm, std::uint64_t& moved,
                                std::vector<int>* from = nullptr) {
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  const RecordType<T> t;
  std::vector<int> out_n(size), in_n(size), out_at(size + 1, 0), in_at(size + 1, 0);
  for (int q = 0; q < size; ++q) out_n[q] = static_cast<int>(to[q].size());
  MPI_Alltoall(out_n.data(), 1, MPI_INT, in_n.data(), 1, MPI_INT, comm);
  for (int q = 0; q < size; ++q) {
    out_at[q + 1] = out_at[q] + out_n[q];
    in_at[q + 1] = in_at[q] + in_n[q];
  }
  std::vector<T> out(out_at[size]), in(in_at[size]);
  for (int q = 0; q < size; ++q) std::copy(to[q].begin(), to[q].end(), out.begin() + out_at[q]);
  MPI_Alltoallv(out.data(), out_n.data(), out_at.data(), t.type, in.data(), in_n.data(), in_at.data(), t.type, comm);
  moved += sizeof(T) * static_cast<std::uint64_t>(out_at[size] - out_n[rank] + in_at[size] - in_n[rank]);
  if (from) *from = in_at;
  return in;
}

}  // namespace rockdem
