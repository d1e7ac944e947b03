// distributed_run.hpp: a run over several processes (MPI). Each process owns a brick of space
// (decomposition.hpp) and steps its part, its own elements and a halo (local_state.hpp), with the
// halo exchanged by messages after every step (halo_exchange.hpp). The run folder is written by
// process 0 and is byte for byte the one-process run's (but summary.json's wall time, threads
// and processes): every own element sums the same terms in the same order, the energies are
// exact sums, and the forces and strains are summed in element order on process 0 (MODEL.md,
// "Processes").
//
// Process 0 makes the state (or restores it) and sends each process its part; from then on no
// process holds the whole. At a contact search each process searches its own part: elements
// that left its brick go to their new owners with their pairs, the halo is made again, and the
// candidates with an own element are found among the held elements (MODEL.md, "Processes").
// Rows of stress_strain.csv reduce sums over the processes; snapshots and checkpoints put the
// whole together on process 0. A checkpoint is the one-process run's, so a run checkpointed on N
// processes resumes on any number.
#pragma once
#include <mpi.h>

#include "rockdem/driver/driver.hpp"

namespace rockdem {

// run_case() over the processes of `comm` (collective: every process calls it with the same
// case and options). The same RunResult on every process; the exceptions of run_case() on
// every process alike (but a write that fails: thrown on process 0, std::runtime_error
// elsewhere). Throws DecompositionError, on every process, for a block the processes cannot
// share (decomposition.hpp).
RunResult run_case_distributed(const CaseConfig& cfg, const RunOptions& opt, MPI_Comm comm);

// Where the time of a run's steps goes on one process (rockdem bench under mpirun): its part at
// t = 0, and its seconds in each part of the steps. `wait` is the step's reduction, where a
// process waits for the slowest; `search` the contact searches (migration, halo, cell search).
struct ProcessTiming {
  long elements = 0, halo = 0, pairs = 0;  // own elements, halo elements, pairs evaluated
  double compute = 0.0, wait = 0.0, exchange = 0.0, search = 0.0, wall = 0.0;  // s
  double peak_rss_mb = 0.0;  // the process's peak resident memory at the end (getrusage; on
                             // process 0 the whole made at the start)
  double rss_mb = 0.0;       // its resident memory at the end (/proc/self/statm): its part
  double one_search = 0.0;   // s, one contact search after the steps, timed from its start
  double search_bytes = 0.0; // what it brought to the process or sent from it, bytes
  long held_after = 0;       // elements it holds after that search (own and halo)
};
// The case's first `steps` steps after one untimed step, on `threads` threads per process,
// then one contact search (collective): every process's timing, in rank order, on process 0 (elsewhere empty), and the
// pairs evaluated over all processes (a pair across a cut once). Throws DecompositionError, on
// every process, as run_case_distributed() does.
std::vector<ProcessTiming> time_processes(const CaseConfig& cfg, long steps, int threads, MPI_Comm comm,
                                          long& pairs_evaluated);

}  // namespace rockdem
