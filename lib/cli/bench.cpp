// bench.cpp: `rockdem bench`, timings of the step loop (not a test: numbers depend on the
// machine and its load; each figure is the fastest of `rounds` consecutive timed windows).
//
//   1. the case (default cases/case_a.toml) for `steps` steps with 1 and 2 threads: wall time,
//      ns per bond-step (wall, and wall x threads = per core), element-steps per second, and
//      the full run's wall time EXTRAPOLATED from these steps (steps before fracture: after
//      it, chunks holding broken bonds take the pair law's general path and contact searches
//      start, so a whole run takes longer); with --full-run, the whole step loop MEASURED
//      (every step of the case, advance() only, no output);
//      With a checkpoint (--from RUN_FOLDER, e.g. written by `rockdem run --stop-at-step N`),
//      the same from the checkpoint's state, e.g. after fracture: microseconds per step, the
//      pairs the loop evaluates (idle pairs are left out, MODEL.md), and the rest of the run
//      extrapolated or (--full-run) measured;
//      where a step's time goes, per thread (one more window of `steps` steps, timed by phases:
//      StepPhases, simulation.hpp): the pair loop, the element loop, the waits and the rest;
//      from the case's start, the roofline: the operations and bytes a bond-step needs before
//      fracture, the rates one core reaches (lane_rates.cpp), the floors they set and the share
//      of them the 1-thread figure reaches;
//      then one thread pinned to each of the first two CPUs the process may use: their rates
//      added are the most two threads can reach on them (a check of the 2-thread figure on a
//      machine whose CPUs differ in speed, as virtual ones do);
//   2. the scale series, fcc blocks of ~4k, 36k, 280k and 1M elements, `scale_steps` steps
//      each with the given threads, with the peak resident memory (getrusage) after each:
//      sizes grow, so the peak after a size is that size's (set-up included).
// With --kernels, instead of 1 and 2: every step kernel of the build that the CPU runs
// (step_kernel.hpp), on the case's state, 1 and 2 threads, the kernels' windows alternated;
// each kernel's time against the widest's and the baseline's, and whether all gave the same
// bits.
#include "bench.hpp"

#include <omp.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/driver/driver.hpp"
#ifdef ROCKDEM_WITH_MPI
#include <mpi.h>

#include "rockdem/parallel/mpi/distributed_run.hpp"
#endif
#include "rockdem/model/simulation.hpp"
#include "rockdem/io/state_fields.hpp"
#include "rockdem/kernel/counted_lanes.hpp"
#include "rockdem/kernel/step_kernel.hpp"
#include "rockdem/laws/leapfrog.hpp"
#include "rockdem/laws/pair_law.hpp"

namespace {
// The CPU's model name and its SIMD flags, as lscpu shows them (every timing names its CPU).
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown", flags;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, line.find_last_not_of(" \t", colon - 1) + 1);
    if (key == "model name" && model == "unknown") model = line.substr(colon + 2);
    if (key == "flags" && flags.empty()) {
      std::istringstream words(line.substr(colon + 1));
      for (std::string w; words >> w;)
        if (w.rfind("avx", 0) == 0 || w == "fma" || w == "sse4_2") flags += " " + w;
      break;
    }
  }
  return model + ";" + flags;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

struct Timing {
  double wall_s;
  std::size_t pairs, elements;
};

// the wall time of `steps` steps
double time_window(rockdem::Simulation& s, long steps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) rockdem::advance(s);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// the fastest of `rounds` consecutive windows of `steps` steps, after one warm-up step
Timing time_steps(rockdem::Simulation& s, long steps, int rounds) {
  rockdem::advance(s);  // warm the caches and the thread pool
  double best = 0.0;
  for (int r = 0; r < rounds; ++r) {
    const double wall = time_window(s, steps);
    best = r == 0 ? wall : std::min(best, wall);
  }
  return {best, s.pairs.size(), s.el.size()};
}

// whether two states hold the same bits: elements' motion, pairs' states and forces, walls
template <class T>
bool same_bytes(const T& a, const T& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0;
}
bool same_state(const rockdem::Simulation& a, const rockdem::Simulation& b) {
  const rockdem::Elements &x = a.el, &y = b.el;
  return a.step == b.step && same_bytes(x.u, y.u) && same_bytes(x.v, y.v) &&
         same_bytes(x.phi, y.phi) && same_bytes(x.omega, y.omega) &&
         same_bytes(x.viscous, y.viscous) && same_bytes(x.friction, y.friction) &&
         same_bytes(a.pairs.state, b.pairs.state) && same_bytes(a.pairs.fn, b.pairs.fn) &&
         same_bytes(a.pairs.fs, b.pairs.fs) && a.walls[1].z == b.walls[1].z &&
         same_bytes(a.wall_contacts[0].fs, b.wall_contacts[0].fs) &&
         same_bytes(a.wall_contacts[1].fs, b.wall_contacts[1].fs);
}

// --kernels: every kernel of the build that this CPU runs, on the same state, with 1 and 2
// threads. The windows alternate kernel by kernel (a VM's speed drifts from one minute to the
// next: each figure is a kernel's fastest window among windows of the same minutes). Then each
// kernel's time against the widest kernel's and the baseline's, and whether all of them, on
// either thread count, reached the same bits.
bool compare_kernels(const std::function<rockdem::Simulation()>& start, long steps, int rounds) {
  std::vector<const rockdem::StepKernel*> here;
  for (const rockdem::StepKernel* k : rockdem::step_kernels())
    if (k->runs_here()) here.push_back(k);
  const std::size_t n = here.size();
  std::vector<rockdem::Simulation> runs;  // [2 kernel + (threads - 1)]
  long from = 0;  // the step they start from
  for (const rockdem::StepKernel* k : here)
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      runs.push_back(start());
      from = runs.back().step;
      rockdem::use_kernel(runs.back(), *k);
      rockdem::advance(runs.back());  // warm the caches and the thread pool
    }
  std::vector<double> best(2 * n, 0.0);
  for (int r = 0; r < rounds; ++r)
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t at = 2 * k + (threads - 1);
        const double wall = time_window(runs[at], steps);
        best[at] = r == 0 ? wall : std::min(best[at], wall);
      }
    }
  const double per = 1e9 / (static_cast<double>(steps) * static_cast<double>(runs[0].pairs.size()));
  const std::size_t base = n - 1;  // the narrowest: the baseline where the CPU runs it
  std::printf("\nkernels alternated window by window, %ld steps each, fastest of %d window(s): ns per "
              "bond-step, and the 1-thread time over the %s kernel's and the %s kernel's\n",
              steps, rounds, here[0]->target, here[base]->target);
  std::printf("%-12s %6s %10s %10s %12s %12s\n", "kernel", "lanes", "1 thread", "2 threads",
              (std::string("/ ") + here[0]->target).c_str(), (std::string("/ ") + here[base]->target).c_str());
  for (std::size_t k = 0; k < n; ++k)
    std::printf("%-12s %6d %10.2f %10.2f %12.2f %12.2f\n", here[k]->target, here[k]->lanes,
                per * best[2 * k], per * best[2 * k + 1], best[2 * k] / best[0], best[2 * k] / best[2 * base]);
  bool same = true;
  for (const rockdem::Simulation& s : runs) same = same && same_state(s, runs[0]);
  std::printf("after %ld steps from the same state: %s\n", runs[0].step - from,
              same ? "the same bits from every kernel and thread count"
                   : "the states DIFFER between kernels or thread counts (a defect: please report it)");
  std::fflush(stdout);
  return same;
}

// One more window of `steps` steps timed by phases (StepPhases), printed as microseconds per
// step: each thread's phases, and what the step spends outside them (the region's end, the
// serial tail: ledger, break events, contact search).
void print_phases(rockdem::Simulation& s, long steps) {
  rockdem::StepPhases ph;
  for (long k = 0; k < steps; ++k) rockdem::advance(s, &ph);
  const double us = 1e6 / static_cast<double>(ph.steps);
  const int threads = omp_get_max_threads();
  std::printf("         us per step by part (one more window):");
  double slowest = 0.0;  // the largest sum of a thread's phases
  for (int t = 0; t < threads; ++t) {
    const auto& p = ph.thread[t];
    std::printf("%s thread %d: start %.1f, first loops %.1f, pairs %.1f, wait %.1f, elements %.1f",
                t ? ";" : "", t, us * p[0], us * p[1], us * p[2], us * p[3], us * p[4]);
    double sum = 0.0;
    for (double x : p) sum += x;
    slowest = std::max(slowest, sum);
  }
  std::printf("; the rest %.1f; step %.1f\n", us * (ph.step - slowest), us * ph.step);
}

// ns per bond-step of one thread pinned to each of the first two CPUs the process may use
// (none when it may use only one); the affinity is restored after.
std::vector<std::pair<int, double>> pinned_rates(const rockdem::Simulation& start, long steps,
                                                 int rounds) {
  cpu_set_t all;
  if (sched_getaffinity(0, sizeof all, &all) != 0) return {};
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE && cpus.size() < 2; ++c)
    if (CPU_ISSET(c, &all)) cpus.push_back(c);
  std::vector<std::pair<int, double>> out;
  if (cpus.size() < 2) return out;
  omp_set_num_threads(1);
  for (int c : cpus) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(c, &one);
    if (sched_setaffinity(0, sizeof one, &one) != 0) break;
    rockdem::Simulation s = start;
    const Timing t = time_steps(s, steps, rounds);
    out.emplace_back(c, 1e9 * t.wall_s / (static_cast<double>(steps) * t.pairs));
  }
  sched_setaffinity(0, sizeof all, &all);
  return out;
}

}  // namespace

// What the step must do per bond-step before fracture (every pair an intact bond): its
// operations by kind and the bytes it moves.
struct BondStepNeeds {
  double add, mul, div, sqrt;  // operations on doubles
  double state_bytes;          // the state: each array of the elements and pairs read and written once
  double schedule_bytes;       // what today's layout moves besides (index lists, records read again, ...)
};

// The operations: the laws run on counted scalars (counted_lanes.hpp), for one bond of the
// state and for one element; the rest as step_kernel.cpp writes it: d = u_j - u_i (3 adds) per
// pair, dphi = phi - phi_prev (3 adds) per element, and the element loop's sums: a pair's
// record of 8 values added on both elements, multiplied by the signs of side j on j's (16 adds,
// 8 multiplies). The bytes: each field of state.hpp's lists read and written where it is
// history, written where it is a step's result, read where it names a pair's elements; today's
// layout also reads the slots' element and pair indices, reads and writes d of the last step,
// writes and reads dphi, reads the gather lists (an entry per side of each pair) and each
// pair's record a second time (by its other element), and reads the positions at the search.
BondStepNeeds bond_step_needs(const rockdem::Simulation& s) {
  using namespace rockdem;
  const Elements& E = s.el;
  const int i = s.pairs.i[0], j = s.pairs.j[0];
  OperationCount before = operation_count();
  const PairKinematics<CountedV> k =
      pair_kinematics(counted(E.u[j] - E.u[i]), counted(E.u_prev[j] - E.u_prev[i]));
  pair_law<CountedV>(k, {counted(E.phi[i] - E.phi_prev[i]), counted(E.phi[j] - E.phi_prev[j])},
                     {true, s.pairs.cohesion[0], s.pairs.fn[0], counted(s.pairs.fs[0])},
                     s.cfg.material, s.cfg.model.rotation_slip, s.cfg.loading.dt);
  const OperationCount pair = operation_count() - before;
  Elements one;
  one.resize(1);
  const Array<Vec3> at_search(1, Vec3::Zero());
  LeapfrogCheck check;
  before = operation_count();
  leapfrog<CountedV>(one, at_search, 0, 1.0, 1.0, s.cfg.loading.dt, check);
  const OperationCount element = operation_count() - before;
  const double per = static_cast<double>(E.size()) / static_cast<double>(s.pairs.size());  // elements per pair
  BondStepNeeds n{};
  n.add = pair.add + 3 + 16 + per * (element.add + 3);
  n.mul = pair.mul + 8 + per * element.mul;
  n.div = pair.div + per * element.div;
  n.sqrt = pair.sqrt + per * element.sqrt;
  const auto moved = [&](FieldRole role, bool stored, std::size_t bytes) {
    if (!stored) return 0.0;
    return static_cast<double>(bytes) * (role == FieldRole::result || role == FieldRole::ends ? 1 : 2);
  };
  double element_bytes = 0.0, pair_bytes = 0.0;
  element_fields([&](auto f) {
    element_bytes += moved(f.role, true, sizeof(typename FieldArray<decltype(f.member)>::value_type));
  });
  wall_contact_fields([&](auto f) {
    element_bytes += 2 * moved(f.role, true, sizeof(typename FieldArray<decltype(f.member)>::value_type));
  });
  pair_fields([&](auto f) {
    pair_bytes += moved(f.role, s.pairs.holds(f) && (checkpointed(f, s.cfg) || f.role == FieldRole::result),
                        sizeof(typename FieldArray<decltype(f.member)>::value_type));
  });
  n.state_bytes = pair_bytes + per * element_bytes;
  n.schedule_bytes = 3 * sizeof(int) + 2 * sizeof(Vec3) + 2 * sizeof(int) + sizeof(PairForce) +
                     per * (3 * sizeof(Vec3) + 3 * sizeof(int));
  return n;
}

// The roofline line: what the step needs per bond-step (bond_step_needs) against the rates one
// core of this machine reaches with the kernel's arithmetic and memory (lane_rates.cpp), and the
// share of them the measured 1-thread figure `ns` reaches. The compute floor is the busiest
// unit's time (adds and multiplies run on their own pipes, divisions and square roots share the
// divider); the memory floor is the state's bytes at the triad's bandwidth over a working set of
// the state's size (in the caches for small cases) and over 768 MB (the memory), where two
// threads' bandwidth is given too (cores share the memory).
void print_roofline(const rockdem::Simulation& s, double ns) {
  const rockdem::StepKernel& kernel = rockdem::kernel_of(s);
  const BondStepNeeds n = bond_step_needs(s);
  const rockdem::LaneRates r = kernel.lane_rates(0.05);
  const double working_set = (n.state_bytes + n.schedule_bytes) * static_cast<double>(s.pairs.size());
  // the triad's bandwidth over arrays of `bytes` in all, shared by `threads` threads, each its
  // own share (their rates added)
  const auto triad = [&](double bytes, int threads) {
    const long share = std::max(1024L, static_cast<long>(bytes / 24.0 / threads));
    std::vector<double> a(threads * share, 0.0), b(threads * share, 1.0), c(threads * share, 2.0);
    double rate = 0.0;
#pragma omp parallel num_threads(threads) reduction(+ : rate)
    {
      const long at = omp_get_thread_num() * share;
      rate += kernel.triad_rate(a.data() + at, b.data() + at, c.data() + at, share, 0.1);
    }
    return rate;
  };
  const double bw_set = triad(working_set, 1), bw_memory = triad(768e6, 1), bw_two = triad(768e6, 2);
  const double t_add = n.add / r.add, t_mul = n.mul / r.mul, t_div = n.div / r.div + n.sqrt / r.sqrt;
  const double compute = 1e9 * std::max({t_add, t_mul, t_div});
  const double memory = 1e9 * n.state_bytes / bw_set, memory_today = 1e9 * (n.state_bytes + n.schedule_bytes) / bw_set;
  const double flops = n.add + n.mul + n.div + n.sqrt;
  std::printf("roofline, 1 thread, kernel %s\n", kernel.target);
  std::printf("  needs per bond-step: %.0f adds, %.0f multiplies, %.1f divisions, %.1f square roots (%.0f "
              "flops, counted on the laws); %.0f bytes of state moved, %.0f with today's index lists and "
              "records read twice; working set %.1f MB\n",
              n.add, n.mul, n.div, n.sqrt, flops, n.state_bytes, n.state_bytes + n.schedule_bytes, working_set / 1e6);
  std::printf("  this core reaches: %.1f G adds/s, %.1f G multiplies/s, %.1f G FMA/s (%.1f GFLOP/s peak), "
              "%.2f G divisions/s, %.2f G square roots/s; triad %.1f GB/s over the working set, %.1f GB/s "
              "over 768 MB (two threads: %.1f GB/s)\n",
              r.add / 1e9, r.mul / 1e9, r.fma / 1e9, 2 * r.fma / 1e9, r.div / 1e9, r.sqrt / 1e9, bw_set / 1e9,
              bw_memory / 1e9, bw_two / 1e9);
  std::printf("  floors: compute %.2f ns (adds %.2f, multiplies %.2f, divider %.2f), memory %.2f ns (%.2f "
              "with today's lists)\n",
              compute, 1e9 * t_add, 1e9 * t_mul, 1e9 * t_div, memory, memory_today);
  std::printf("  measured %.2f ns: %.1f x the compute floor, %.1f x today's memory floor; %.1f GFLOP/s = %.0f%% "
              "of the FMA peak, %.1f GB/s = %.0f%% of the triad's\n",
              ns, ns / compute, ns / memory_today, flops / ns,
              r.fma > 0 ? 100.0 * (flops / ns) / (2 * r.fma / 1e9) : 0.0,
              (n.state_bytes + n.schedule_bytes) / ns, 100.0 * memory_today / ns);
  std::fflush(stdout);
}

int bench_main(const rockdem::CaseConfig& cfg, const std::string& checkpoint, long steps,
               bool full_run, bool compare, long scale_steps, int scale_threads, int rounds) {
  // the case's initial state, or the checkpoint's
  const auto start = [&] {
    rockdem::Simulation s = rockdem::make_simulation(cfg);
    rockdem::DriverState driver;
    if (!checkpoint.empty()) rockdem::read_checkpoint(checkpoint, s, driver);
    return s;
  };
  const rockdem::Simulation first = start();  // reads the checkpoint before anything is timed
  const long rest = cfg.total_steps() - first.step;
  std::printf("rockdem bench: %s, %ld steps (timed after one warm-up step), fastest of %d "
              "round(s); on a loaded machine take more rounds or the minimum of repeated runs\n",
              cfg.name.c_str(), steps, rounds);
  std::string kernels;
  for (const rockdem::StepKernel* k : rockdem::step_kernels())
    kernels += std::string(kernels.empty() ? "" : ", ") + k->target + (k->runs_here() ? "" : " (not on this CPU)");
  std::printf("step kernel %s, %d pairs per operation (built: %s; ROCKDEM_KERNEL picks one)\n",
              rockdem::step_kernel().target, rockdem::step_kernel().lanes, kernels.c_str());
  std::printf("cpu: %s\n", cpu_model().c_str());
  if (!checkpoint.empty())
    std::printf("from step %ld (%s): %zu of %zu pairs evaluated\n", first.step,
                checkpoint.c_str(), first.schedule.eval_pair.size(), first.pairs.size());
  if (compare) return compare_kernels(start, steps, rounds) ? 0 : 1;
  std::printf("%-8s %10s %10s %12s %12s %14s %18s\n", "threads", "elements", "pairs", "wall_s",
              "ns/bond-step", "ns/bond-step*c", "elem-steps/s");
  double ns_one = 0.0, ns_two = 0.0;  // the 1- and 2-thread figures
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    rockdem::Simulation s = start();
    const Timing t = time_steps(s, steps, rounds);
    const double ns = 1e9 * t.wall_s / (static_cast<double>(steps) * t.pairs);
    (threads == 1 ? ns_one : ns_two) = ns;
    std::printf("%-8d %10zu %10zu %12.3f %12.2f %14.2f %18.3e\n", threads, t.elements, t.pairs,
                t.wall_s, ns, ns * threads, static_cast<double>(steps) * t.elements / t.wall_s);
    print_phases(s, steps);
    const char* what = checkpoint.empty() ? "full run" : "rest of the run";
    if (!checkpoint.empty())
      std::printf("         %.1f us per step\n", 1e6 * t.wall_s / steps);
    std::printf("         %s (%ld steps), EXTRAPOLATED from %ld steps: %.1f s wall\n", what,
                rest, steps, t.wall_s / steps * rest);
    if (full_run && rest > 1) {
      rockdem::Simulation whole = start();
      const Timing f = time_steps(whole, rest - 1, 1);  // + the warm-up step
      std::printf("         %s (%ld steps), MEASURED (step loop, no output): %.1f s wall\n",
                  what, rest, f.wall_s);
    }
    std::fflush(stdout);
  }
  if (checkpoint.empty()) print_roofline(first, ns_one);
  const auto pinned = pinned_rates(first, steps, rounds);
  if (pinned.size() == 2) {
    const double limit = 1.0 / (1.0 / pinned[0].second + 1.0 / pinned[1].second);
    std::printf("1 thread pinned to cpu %d: %.2f ns/bond-step, to cpu %d: %.2f; two threads on "
                "them at best %.2f (their rates added): the 2-thread figure is %.0f%% of it\n",
                pinned[0].first, pinned[0].second, pinned[1].first, pinned[1].second, limit,
                100.0 * limit / ns_two);
    std::fflush(stdout);
  }

  if (scale_steps <= 0) return 0;
  std::printf("\nscale series: %ld steps each, %d thread(s), fastest of %d round(s)\n",
              scale_steps, scale_threads, rounds);
  std::printf("%-14s %10s %10s %12s %12s %18s %12s\n", "grid", "elements", "pairs", "wall_s",
              "ns/bond-step", "elem-steps/s", "peak_rss_mb");
  omp_set_num_threads(scale_threads);
  const std::array<std::array<int, 3>, 4> grids{{{15, 15, 37}, {31, 31, 75}, {61, 61, 150}, {99, 99, 200}}};
  for (const auto& g : grids) {
    rockdem::CaseConfig c = cfg;
    c.sample.grid = g;
    rockdem::Simulation s = rockdem::make_simulation(c);
    const Timing t = time_steps(s, scale_steps, rounds);
    std::printf("%4d,%4d,%4d %10zu %10zu %12.3f %12.2f %18.3e %12.0f\n", g[0], g[1], g[2],
                t.elements, t.pairs, t.wall_s,
                1e9 * t.wall_s / (static_cast<double>(scale_steps) * t.pairs),
                static_cast<double>(scale_steps) * t.elements / t.wall_s, peak_rss_mb());
    std::fflush(stdout);
  }
  return 0;
}

#ifdef ROCKDEM_WITH_MPI
namespace {
// Where the time of a run's steps goes on one process: its part at t = 0, its seconds in each
// part of the steps, and one contact search after them.
struct ProcessTiming {
  long elements = 0, halo = 0, pairs = 0;  // own elements, halo elements, pairs evaluated
  rockdem::StepTimes steps;                // compute, wait, exchange, search
  double wall = 0.0;                       // s, the timed steps
  double peak_rss_mb = 0.0;  // the process's peak resident memory at the end (getrusage; on
                             // process 0 the whole made at the start)
  double rss_mb = 0.0;       // its resident memory at the end (/proc/self/statm): its part
  double one_search = 0.0;   // s, one contact search after the steps, timed from its start
  double search_bytes = 0.0; // what it brought to the process or sent from it, bytes
  long part_after = 0;       // elements of its part after that search (own and halo)
};

double rss_mb() {
  long pages_total = 0, pages_resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// The case's first `steps` steps after one untimed step, on `threads` threads per process,
// then one contact search (collective): every process's timing, in rank order, on process 0
// (elsewhere empty), and the pairs evaluated over all processes (a pair across a cut once).
// Throws DecompositionError, on every process, for a block the processes cannot share.
std::vector<ProcessTiming> time_processes(const rockdem::CaseConfig& cfg, long steps, int threads, MPI_Comm comm,
                                          long& pairs_evaluated) {
  omp_set_num_threads(std::max(1, threads));
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const std::unique_ptr<rockdem::ProcessSteps> run = rockdem::process_steps(cfg, comm, pairs_evaluated);
  ProcessTiming t;
  const rockdem::Simulation& part = run->part();
  t.elements = static_cast<long>(part.halo_begin);
  t.halo = static_cast<long>(part.el.size() - part.halo_begin);
  t.pairs = static_cast<long>(part.schedule.eval_pair.size());
  run->step();  // untimed: the first step sizes the scratch
  MPI_Barrier(comm);
  const double start = MPI_Wtime();
  run->time_into(&t.steps);
  for (long k = 0; k < steps; ++k) run->step();
  run->time_into(nullptr);
  MPI_Barrier(comm);
  t.wall = MPI_Wtime() - start;
  const double search_start = MPI_Wtime();
  t.search_bytes = static_cast<double>(run->search());
  t.one_search = MPI_Wtime() - search_start;
  t.peak_rss_mb = peak_rss_mb();
  t.part_after = static_cast<long>(run->part().el.size());
  t.rss_mb = rss_mb();
  std::vector<ProcessTiming> all(rank == 0 ? size : 0);  // the same layout on every process
  const int bytes = static_cast<int>(sizeof t);
  MPI_Gather(&t, bytes, MPI_BYTE, all.data(), bytes, MPI_BYTE, 0, comm);
  return all;
}
}  // namespace

int bench_processes_main(const rockdem::CaseConfig& cfg, long steps, int threads) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  long pairs = 0;
  const std::vector<ProcessTiming> t = time_processes(cfg, steps, threads, MPI_COMM_WORLD, pairs);
  if (rank != 0) return 0;
  std::printf("rockdem bench: %s, %ld steps (timed after one step) on %d processes of %d thread(s)\n",
              cfg.name.c_str(), steps, size, threads);
  std::printf("step kernel %s; cpu: %s\n", rockdem::step_kernel().target, cpu_model().c_str());
  std::printf("%-8s %9s %7s %9s %10s %10s %10s %10s %14s %12s %8s\n", "process", "elements", "halo", "pairs",
              "compute_s", "wait_s", "exchange_s", "search_s", "ns/bond-step", "peak_rss_mb", "rss_mb");
  double wall = 0.0;
  for (int q = 0; q < size; ++q) {
    const ProcessTiming& p = t[q];
    wall = std::max(wall, p.wall);
    // its own pairs' rate: the compute time per step over the pairs it evaluates
    std::printf("%-8d %9ld %7ld %9ld %10.3f %10.3f %10.3f %10.3f %14.2f %12.1f %8.1f\n", q, p.elements, p.halo,
                p.pairs, p.steps.compute, p.steps.wait, p.steps.exchange, p.steps.search,
                1e9 * p.steps.compute / (static_cast<double>(steps) * static_cast<double>(p.pairs)), p.peak_rss_mb,
                p.rss_mb);
  }
  std::printf("all: %.3f s wall, %.2f ns per bond-step (wall over steps x the %ld pairs evaluated, "
              "a pair across a cut once), %.1f us per step\n",
              wall, 1e9 * wall / (static_cast<double>(steps) * static_cast<double>(pairs)), pairs,
              1e6 * wall / static_cast<double>(steps));
  // the slowest process's search, and the most bytes one process moved, per element of its part then
  double slowest = 0.0, fastest = t[0].one_search, bytes = 0.0, in_part = 1.0;
  for (const ProcessTiming& p : t) {
    slowest = std::max(slowest, p.one_search);
    fastest = std::min(fastest, p.one_search);
    if (p.search_bytes >= bytes) bytes = p.search_bytes, in_part = static_cast<double>(std::max(1L, p.part_after));
  }
  std::printf("one contact search: %.3f s at most, %.3f s at least over the processes (each its part: "
              "migrants, halo, cell search, lists); %.2f MB at most to or from one process, %.0f bytes per "
              "element of its part\n",
              slowest, fastest, bytes / 1e6, bytes / in_part);
  return std::fflush(stdout) == 0 ? 0 : 1;
}
#endif
