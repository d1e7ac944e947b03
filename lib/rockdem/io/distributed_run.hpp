// distributed_run.hpp: a run over several processes (MPI). Each process owns a brick of space
// (decomposition.hpp) and steps its part, its own elements and a halo (local_state.hpp), with the
// halo exchanged by messages after every step (halo_exchange.hpp). The run folder is written by
// process 0 and is byte for byte the one-process run's (but summary.json's wall time, threads
// and processes): every own element sums the same terms in the same order, the energies are
// exact sums, and the forces and strains are summed in element order on process 0 (MODEL.md,
// "Processes").
//
// At a contact search every process gathers the whole state, searches it as one process does,
// and takes its part again: elements change process as they move, and the pairs keep their
// history. Rows of stress_strain.csv reduce sums over the processes; snapshots and checkpoints
// gather the whole onto process 0. A checkpoint is the one-process run's, so a run checkpointed
// on N processes resumes on any number.
#pragma once
#include <mpi.h>

#include "rockdem/io/run.hpp"

namespace rockdem {

// run_case() over the processes of `comm` (collective: every process calls it with the same
// case and options). The same RunResult on every process; the exceptions of run_case() on
// every process alike (but a write that fails: thrown on process 0, std::runtime_error
// elsewhere). Throws DecompositionError, on every process, for a block the processes cannot
// share (decomposition.hpp).
RunResult run_case_distributed(const CaseConfig& cfg, const RunOptions& opt, MPI_Comm comm);

}  // namespace rockdem
