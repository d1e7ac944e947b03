// bench.hpp: `rockdem bench` (bench.cpp).
#pragma once
#include <string>

#include "rockdem/model/case_config.hpp"

// Prints the timings of `cfg` for 1 and 2 threads, from its initial state or from
// `checkpoint` if not empty (with full_run, also the rest of the run's step loop, measured)
// and, unless scale_steps is 0, the scale series; each timing the fastest of `rounds`
// consecutive windows; returns the exit code. With `compare`, instead: every kernel this CPU
// runs, alternated, against each other, and whether they gave the same bits (exit code 1 if
// not). Throws std::runtime_error for a checkpoint that is missing, corrupt or of another
// sample.
int bench_main(const rockdem::CaseConfig& cfg, const std::string& checkpoint, long steps,
               bool full_run, bool compare, long scale_steps, int scale_threads, int rounds);

#ifdef ROCKDEM_WITH_MPI
// Under mpirun: per process, its elements, halo and pairs, its seconds computing, waiting for
// the slowest, exchanging the halo and searching over `steps` steps of `cfg` on `threads`
// threads each and its peak memory, and the whole's ns per bond-step (printed by process 0;
// collective).
int bench_processes_main(const rockdem::CaseConfig& cfg, long steps, int threads);
#endif
