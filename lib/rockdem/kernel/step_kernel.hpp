// step_kernel.hpp: the step loop, compiled for several CPU targets in one binary, and the one
// this process uses.
//
// On x86-64 the kernels are x86-64-v4 (AVX-512: 8 pairs per operation), x86-64-v3 (AVX2: 4)
// and x86-64 (SSE2: 2); a build with ROCKDEM_NATIVE has one, for the CPU it was built on.
// Every kernel gives the same bits (step_kernel.cpp). The widest one the CPU runs is used,
// unless the environment variable ROCKDEM_KERNEL names another (to compare them).
#pragma once
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "rockdem/model/exact_sum.hpp"
#include "rockdem/model/simulation.hpp"

namespace rockdem {

// What the kernel leaves to the caller of a step: whether a value went non-finite, and the
// largest squared displacement since the last contact search (advance()).
struct StepEnd {
  bool non_finite;
  double moved2;
};

// What one core reaches with a kernel's lane arithmetic (lane_rates.cpp): operations on
// doubles per second (lanes x instructions), by kind; fma is 0 where the target has none.
struct LaneRates {
  double add, mul, fma, div, sqrt;
  double sink;  // a value the timed chains left (it keeps them from being optimised away)
};

struct StepKernel {
  const char* target;  // "x86-64-v4", "x86-64-v3", "x86-64", "native"
  int lanes;           // pairs per SIMD operation
  bool (*runs_here)();  // whether this CPU has the target's instructions
  // one step up to the break events (unsorted) and the moved walls (advance() does the rest)
  StepEnd (*step)(Simulation&, StepPhases*);
  // adds to `sum` the elastic energy of each pair of first .. end whose element i is below
  // `integrated` (observe()), with its bond moment's where `moments`
  void (*add_pair_energies)(const Pairs&, const PairConstants&, bool moments, std::size_t integrated,
                            std::size_t first, std::size_t end, ExactSum& sum);
  // the rates of its lane arithmetic on one core, each timed for at least `seconds` (bench)
  LaneRates (*lane_rates)(double seconds);
  // bytes per second of a = b + s c over n doubles, timed for at least `seconds` (bench)
  double (*triad_rate)(double* a, const double* b, const double* c, long n, double seconds);
};

struct KernelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What a kernel calls in the rest of the library, compiled once for every CPU: the growth of
// vectors, which the standard library's templates would otherwise instantiate in each kernel
// (step_kernel.cpp). Sizes the step's scratch (dphi, the phases' records per thread), lays out
// the schedule's lists by chunks of `lanes` slots (eval_consecutive, last_d) unless they are
// laid out for `lanes` already (PairSchedule::lanes), and clears the break events; returns
// whether last_d holds the last step's d (the lists were laid out before).
bool prepare_step_scratch(Simulation& s, StepPhases* phases, int lanes);
// The tiles of a step whose elements may move, counted up as their pairs are done: a thread
// with nothing else to do sleeps until the count passes its tile.
struct ReadyTiles {
  std::atomic<long> tiles{0};
  std::mutex mutex;
  std::condition_variable changed;
};
void publish_ready(ReadyTiles& r, long tiles);  // sets the count and wakes the sleepers
void wait_for_tile(ReadyTiles& r, long tile);   // returns once the count exceeds `tile`
void append_break(std::vector<BreakEvent>& to, const BreakEvent& b);
void append_breaks(std::vector<BreakEvent>& to, const std::vector<BreakEvent>& from);

// The kernels built in, widest first.
const std::vector<const StepKernel*>& step_kernels();
// The kernel of this process, chosen at the first call: ROCKDEM_KERNEL's, else the widest this
// CPU runs. Throws KernelError when ROCKDEM_KERNEL names one not built in or not runnable here.
const StepKernel& step_kernel();
// The kernel that steps `sim`: the one use_kernel() chose (simulation.hpp), else the process's.
const StepKernel& kernel_of(const Simulation& sim);

}  // namespace rockdem
