// bench.hpp: `rockdem bench` (bench.cpp).
#pragma once
#include "rockdem/case_config.hpp"

// Prints the timings of `cfg` for 1 and 2 threads (with full_run, also the whole run's step
// loop, measured) and, unless scale_steps is 0, the scale series; each timing the fastest of
// `rounds` consecutive windows; returns the exit code.
int bench_main(const rockdem::CaseConfig& cfg, long steps, bool full_run, long scale_steps,
               int scale_threads, int rounds);
