// distributed_run.hpp: a run over several processes (MPI). Each process owns a brick of space
// (decomposition.hpp) and steps its part, its own elements and a halo (part.hpp), with the
// halo exchanged by messages after every step (halo_exchange.hpp). The run folder is written by
// process 0 and is byte for byte the one-process run's (but summary.json's wall time, threads
// and processes): every own element sums the same terms in the same order, the energies are
// exact sums, and the forces and strains are summed in element order on process 0 (MODEL.md,
// "Processes").
//
// Process 0 makes the state (or restores it) and sends each process its part; from then on no
// process keeps the whole. At a contact search each process searches its own part: elements
// that left its brick go to their new owners with their pairs, the halo is made again, and the
// candidates with an own element are found among the part's elements (MODEL.md, "Processes").
// Rows of stress_strain.csv reduce sums over the processes; snapshots and checkpoints put the
// whole together on process 0. A checkpoint is the one-process run's, so a run checkpointed on N
// processes resumes on any number.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <memory>

#include "rockdem/driver/driver.hpp"

namespace rockdem {

// run_case() over the processes of `comm` (collective: every process calls it with the same
// case and options). The same RunResult on every process; the exceptions of run_case() on
// every process alike (but a write that fails: thrown on process 0, std::runtime_error
// elsewhere). Throws DecompositionError, on every process, for a block the processes cannot
// share (decomposition.hpp).
RunResult run_case_distributed(const CaseConfig& cfg, const RunOptions& opt, MPI_Comm comm);

// Where the time of the steps goes on one process, seconds added up step by step: `compute`
// the part's step, `wait` the step's reduction, where a process waits for the slowest,
// `exchange` the halo, `search` the contact searches (migration, halo, cell search).
struct StepTimes {
  double compute = 0.0, wait = 0.0, exchange = 0.0, search = 0.0;  // s
};

// The distributed run's stepper without the driver, as `rockdem bench` under mpirun times it
// (lib/cli/bench.cpp). step() and search() are collective.
class ProcessSteps {
 public:
  virtual ~ProcessSteps() = default;
  virtual const Simulation& part() const = 0;  // this process's part: own elements, then its halo
  virtual void step() = 0;                     // one step, a contact search when one is due
  virtual void time_into(StepTimes* t) = 0;    // from now on each step's parts added to *t (nullptr: none)
  virtual std::uint64_t search() = 0;          // one contact search: the bytes it brought here or sent
};
// The case's state made on process 0 and shared out into the processes' parts (collective), and
// the pairs evaluated over all processes (a pair across a cut once). Throws DecompositionError,
// on every process, as run_case_distributed() does.
std::unique_ptr<ProcessSteps> process_steps(const CaseConfig& cfg, MPI_Comm comm, long& pairs_evaluated);

}  // namespace rockdem
