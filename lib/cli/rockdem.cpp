// rockdem: command line. `rockdem run CASE.toml [--out DIR] [--threads N] [--quiet]` (under
// `mpirun -np N`: over N processes, distributed_run.hpp, where built with MPI),
// `rockdem check CASE.toml`, `rockdem bench [CASE.toml]` (timings, bench.cpp),
// `rockdem decompose CASE.toml --processes N` (the process grid, decompose.cpp).
// Exit codes: 0 done, 1 internal or I/O error, 2 bad input, 3 the run produced NaN/inf,
// 4 interrupted (SIGINT/SIGTERM; checkpoint written, continue with --resume DIR).
#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>

#include "bench.hpp"
#include "decompose.hpp"
#include "rockdem/parallel/decomposition.hpp"
#include "rockdem/io/case_file.hpp"
#include "rockdem/io/checkpoint.hpp"
#include "rockdem/kernel/step_kernel.hpp"
#include "rockdem/io/resources.hpp"
#include "rockdem/driver/run.hpp"
#ifdef ROCKDEM_WITH_MPI
#include <mpi.h>

#include "rockdem/parallel/mpi/distributed_run.hpp"
#endif
#include "rockdem/io/run_folder.hpp"
#include "rockdem/model/stability.hpp"
#include "rockdem/io/version.hpp"

namespace fs = std::filesystem;

namespace {

// Whether this process prints: every process of a run over several meets the same errors, and
// process 0 alone says so.
bool g_speaks = true;

int bad_input(const std::string& msg) {
  if (g_speaks) std::cerr << "rockdem: error: " << msg << "\n";
  return 2;
}

// Checks of a case that need more than its own values: the time step against the bound.
int check_time_step(const rockdem::CaseConfig& cfg, const std::string& where, double bound,
                    bool allow_unstable) {
  const std::string refusal = rockdem::time_step_refusal(cfg, bound);
  if (refusal.empty() || allow_unstable) return 0;
  return bad_input(where + ": " + refusal + "; use --allow-unstable to run anyway");
}

// The key table of the case file (case_file.hpp), as --keys shows it.
void print_keys() {
  std::printf("%-27s %-48s %-16s %s\n", "key", "range", "default", "meaning");
  for (const rockdem::CaseKey& k : rockdem::case_keys())
    std::printf("%-27s %-48s %-16s %s\n", k.key, rockdem::describe(k).c_str(), rockdem::default_text(k).c_str(),
                k.meaning);
}

// How many processes a launcher (mpirun, srun through PMI) started this one as, from its
// environment; 1 when none did.
int launched_processes() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var)) {
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      if (end != v && *end == '\0' && n > 1 && n < 1L << 30) return static_cast<int>(n);
    }
  return 1;
}

// After a parse error: "did you mean" for each word of the command line that is not a
// subcommand or option but is close to one (`rockdem rn`, `run --thread 2`).
void print_suggestions(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    commands.push_back(sub->get_name());
  const CLI::App* in = nullptr;  // the subcommand the words belong to
  for (int a = 1; a < argc; ++a) {
    const std::string word = argv[a];
    if (word.rfind("--", 0) == 0 && word.size() > 2) {
      const std::string name = word.substr(0, word.find('='));
      std::vector<std::string> options;
      for (const CLI::Option* o : (in ? in : &app)->get_options())
        for (const std::string& n : o->get_lnames()) options.push_back("--" + n);
      if (std::find(options.begin(), options.end(), name) == options.end()) {
        const std::string hint = rockdem::suggestion(name, options);
        if (!hint.empty() && g_speaks) std::cerr << "rockdem: " << name << ": unknown option" << hint << "\n";
      }
      continue;
    }
    if (in || word.empty() || word[0] == '-') continue;
    if (std::find(commands.begin(), commands.end(), word) != commands.end()) {
      in = app.get_subcommand(word);
      continue;
    }
    const std::string hint = rockdem::suggestion(word, commands);
    if (!hint.empty() && g_speaks) std::cerr << "rockdem: " << word << ": unknown command" << hint << "\n";
    return;
  }
}

// Processes times threads beyond the machine's hardware threads (mpirun -np 3 ... --threads 2
// on 2 cores): a thread that spins while it waits, as OpenMP's threads and Open MPI's
// processes do by default, holds a core that another needs, and a run slows a hundredfold.
// Then the waits are made passive (OMP_WAIT_POLICY=passive, which libgomp reads when it loads,
// so the program runs itself again with it; Open MPI's mpi_yield_when_idle), unless the user
// has set OMP_WAIT_POLICY, and a warning names the setting. One process alone needs nothing:
// libgomp spins less by itself when its threads outnumber the cores.
void wait_passively_when_oversubscribed(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY")) return;  // the user's choice, or set below
  const long processes = launched_processes();
  if (processes < 2) return;
  long threads = 1;
  for (int a = 1; a < argc; ++a) {
    const std::string word = argv[a];
    if (word == "--threads" && a + 1 < argc) threads = std::strtol(argv[a + 1], nullptr, 10);
    else if (word.rfind("--threads=", 0) == 0) threads = std::strtol(word.c_str() + 10, nullptr, 10);
  }
  const long cores = omp_get_num_procs();
  if (threads < 1 || processes * threads <= cores) return;
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  ::setenv("OMPI_MCA_mpi_yield_when_idle", "1", 0);
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (!rank || std::string(rank) == "0")
    std::fprintf(stderr,
                 "rockdem: warning: %ld processes of %ld threads on %ld hardware threads: waiting threads "
                 "and processes yield their cores (OMP_WAIT_POLICY=passive, OMPI_MCA_mpi_yield_when_idle=1); "
                 "set OMP_WAIT_POLICY to choose otherwise\n",
                 processes, threads, cores);
  ::execv("/proc/self/exe", argv);  // on failure the run goes on as it is, only slower
}

}  // namespace

namespace {

// The end of a run in a few lines, whatever became of it: the headline numbers of summary.json.
void print_result(const rockdem::CaseConfig& cfg, const rockdem::RunResult& r, const std::string& dir) {
  const char* status = rockdem::to_string(r.status);
  auto strain = [](double e) { return e >= 0.0 && std::isfinite(e) ? std::to_string(e).substr(0, 7) : "none"; };
  std::fprintf(stderr, "rockdem: %s %s: %ld of %ld steps in %.1f s\n", cfg.name.c_str(), status, r.steps,
               cfg.total_steps(), r.wall_seconds);
  std::fprintf(stderr, "  Young's modulus %.4g MPa, peak stress %.4g kPa at strain %s, stress drop at strain %s\n",
               r.youngs_modulus / 1e6, r.peak_stress / 1e3, strain(r.strain_at_peak).c_str(),
               strain(r.strain_at_drop).c_str());
  std::fprintf(stderr, "  bonds broken %ld of %ld (%.1f%%); run folder %s (summary.json)\n", r.bonds_broken,
               r.bonds_initial, r.bonds_initial > 0 ? 100.0 * static_cast<double>(r.bonds_broken) / static_cast<double>(r.bonds_initial) : 0.0,
               dir.c_str());
}

#ifdef ROCKDEM_WITH_MPI
// MPI for the life of a run that mpirun started as several processes
struct MpiSession {
  MpiSession(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    g_speaks = rank == 0;
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};
#endif

// Each subcommand's arguments as parsed, its options added to the command line, and the
// subcommand run from them (an exit code).
struct RunArgs {
  std::string case_path, out_dir, resume_dir;
  long stop_at_step = -1;
  std::vector<std::string> overrides;
  int threads = 1;
  bool quiet = false, force = false, allow_unstable = false;
};
CLI::App* add_run_command(CLI::App& app, RunArgs& a) {
  auto* run = app.add_subcommand("run", "run a case and write its run folder");
  auto* case_opt = run->add_option("case", a.case_path, "case file (TOML)");
  auto* resume_opt = run->add_option("--resume", a.resume_dir, "continue the interrupted run in this folder");
  case_opt->excludes(resume_opt);
  // CLI11 clamps an integer beyond 64 bits to its limit: the ranges refuse the limit
  run->add_option("--stop-at-step", a.stop_at_step,
                  "stop as if interrupted after this step (to test restarts)")
      ->check(CLI::Range(1L, 10000000000000L));
  run->add_option("--out", a.out_dir, "run folder (default: runs/<case name>)");
  run->add_option("--threads", a.threads, "OpenMP threads (results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  const char* set_help =
      "override a case value, key=value (repeatable), the value in TOML syntax or, for a word "
      "key, a bare word: --set model.rotation_slip=unbonded_only --set walls.friction=0";
  run->add_option("--set", a.overrides, set_help)->excludes(resume_opt);
  run->add_flag("--quiet", a.quiet, "nothing on stderr but errors (no progress, no result lines)");
  run->add_flag("--force", a.force,
                "replace an existing run folder (only one that rockdem wrote and that holds nothing but a "
                "run's files)");
  run->add_flag("--allow-unstable", a.allow_unstable,
                "run a time step above the stability bound, and do not stop a run that creates energy "
                "(the energy watchdog)");
  return run;
}

struct CheckArgs {
  std::string case_path;
  std::vector<std::string> overrides;
  bool allow_unstable = false, keys = false;
};
CLI::App* add_check_command(CLI::App& app, CheckArgs& a) {
  auto* check = app.add_subcommand("check", "validate a case file and print its stability bound");
  auto* check_case_opt = check->add_option("case", a.case_path, "case file (TOML)");
  check->add_flag("--keys", a.keys, "print every key instead: its range, its default and its meaning")
      ->excludes(check_case_opt);
  check->add_option("--set", a.overrides, "override a case value, as for run (validated, nothing run)");
  check->add_flag("--allow-unstable", a.allow_unstable, "accept a time step above the stability bound");
  return check;
}

struct BenchArgs {
  long steps = 2000, scale_steps = 200;
  int scale_threads = 2, rounds = 1, process_threads = 1;
  std::string case_path = "cases/case_a.toml", from;
  bool no_scale = false, full = false, kernels = false;
};
CLI::App* add_bench_command(CLI::App& app, BenchArgs& a) {
  auto* bench = app.add_subcommand("bench", "time the step loop: a case with 1 and 2 threads, and 4k..1M elements");
  auto* bench_case_opt = bench->add_option("case", a.case_path, "case file (default cases/case_a.toml)");
  bench->add_option("--from", a.from,
                    "time the case of this run folder from its checkpoint.bin (e.g. after "
                    "fracture, written by run --stop-at-step)")
      ->excludes(bench_case_opt);
  bench->add_option("--steps", a.steps, "steps timed on the case")->check(CLI::Range(1L, 1000000000L));
  bench->add_option("--scale-steps", a.scale_steps, "steps timed per scale size")->check(CLI::Range(1L, 1000000000L));
  bench->add_option("--scale-threads", a.scale_threads, "threads of the scale series")->check(CLI::Range(1, 1024));
  bench->add_option("--rounds", a.rounds, "timed windows per figure, the fastest reported")->check(CLI::Range(1, 1000));
  bench->add_option("--threads", a.process_threads, "threads of each process, under mpirun (default 1)")
      ->check(CLI::Range(1, 1024));
  bench->add_flag("--no-scale", a.no_scale, "only the case, no scale series");
  bench->add_flag("--full-run", a.full, "also time the case's whole step loop (every step, no output)");
  bench->add_flag("--kernels", a.kernels,
                  "instead, time every step kernel of the build this CPU runs, alternated, against each other "
                  "(and check that they give the same bits)")
      ->excludes("--full-run");
  return bench;
}

struct DecomposeArgs {
  std::string case_path;
  std::vector<std::string> overrides;
  int processes = 1;
  std::vector<int> grid;
  bool json = false;
};
CLI::App* add_decompose_command(CLI::App& app, DecomposeArgs& a) {
  auto* decompose = app.add_subcommand(
      "decompose", "print how a grid of processes divides a case's sample: elements, halos, pairs per process");
  decompose->add_option("case", a.case_path, "case file (TOML)")->required();
  decompose->add_option("--set", a.overrides, "override a case value, as for run");
  decompose->add_option("--processes", a.processes, "number of processes")->required()->check(CLI::Range(1, 1 << 20));
  decompose->add_option("--grid", a.grid, "processes along x, y and z (default: the grid of least cut area)")
      ->expected(3)
      ->delimiter('x');
  decompose->add_flag("--json", a.json, "print JSON");
  return decompose;
}

int decompose_command(const DecomposeArgs& a) {
  try {
    const rockdem::CaseConfig c = rockdem::read_case_file(a.case_path, a.overrides);
    std::array<int, 3> dims{0, 0, 0};
    if (!a.grid.empty()) dims = {a.grid[0], a.grid[1], a.grid[2]};
    return decompose_main(c, a.processes, dims, a.json);
  } catch (const rockdem::CaseError& e) {
    return bad_input(e.what());
  } catch (const rockdem::DecompositionError& e) {
    return bad_input(a.case_path + ": " + e.what());
  }
}

// On one process, or over the processes mpirun started (`over_processes`, where built with MPI)
int bench_command(const BenchArgs& a, bool over_processes) {
#ifdef ROCKDEM_WITH_MPI
  if (over_processes) {
    try {
      return bench_processes_main(rockdem::read_case_file(a.case_path), a.steps, a.process_threads);
    } catch (const rockdem::CaseError& e) {
      return bad_input(e.what());
    } catch (const rockdem::DecompositionError& e) {
      return bad_input(a.case_path + ": " + e.what());
    }
  }
#else
  (void)over_processes;
#endif
  try {
    const std::string checkpoint = a.from.empty() ? "" : a.from + "/checkpoint.bin";
    if (!a.from.empty() && !fs::exists(checkpoint)) return bad_input(a.from + ": no checkpoint.bin to time from");
    return bench_main(rockdem::read_case_file(a.from.empty() ? a.case_path : a.from + "/case.toml"), checkpoint,
                      a.steps, a.full, a.kernels, a.no_scale ? 0 : a.scale_steps, a.scale_threads, a.rounds);
  } catch (const rockdem::CaseError& e) {
    return bad_input(e.what());
  } catch (const rockdem::CheckpointError& e) {
    return bad_input(e.what());
  }
}

// The case read, within this machine's memory, and its time step against the stability bound
// (`bound`): 0, or the exit code of the refusal
int read_checked_case(const std::string& path, const std::vector<std::string>& overrides, bool allow_unstable,
                      rockdem::CaseConfig& cfg, double& bound) {
  try {
    cfg = rockdem::read_case_file(path, overrides);
  } catch (const rockdem::CaseError& e) {
    return bad_input(e.what());
  }
  if (const std::string m = rockdem::memory_refusal(cfg); !m.empty())
    return bad_input(rockdem::where_key(path, overrides, "sample.grid") + ": " + m);
  bound = rockdem::stable_time_step(cfg);
  if (!std::isfinite(bound) || !(bound > 0.0)) {
    std::cerr << "rockdem: internal error: the stability bound of " << path << " is " << bound << " s\n";
    return 1;
  }
  return check_time_step(cfg, rockdem::where_key(path, overrides, "loading.time_step"), bound, allow_unstable);
}

int check_command(const CheckArgs& a) {
  if (a.keys) {
    print_keys();
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  if (a.case_path.empty()) return bad_input("check: give a case file, or --keys");
  rockdem::CaseConfig cfg;
  double bound = 0.0;
  if (const int rc = read_checked_case(a.case_path, a.overrides, a.allow_unstable, cfg, bound)) return rc;
  std::cout << a.case_path << ": valid; " << cfg.total_steps() << " steps; stable time step bound " << bound << " s"
            << std::endl;
  if (!std::cout) std::cerr << "rockdem: error: cannot write to standard output\n";
  return std::cout ? 0 : 1;
}

// The exit code of a run's end: 0 completed, 4 interrupted, 3 failed
int run_exit_code(const rockdem::CaseConfig& cfg, const rockdem::RunResult& r, const RunArgs& a) {
  if (!a.quiet && g_speaks) print_result(cfg, r, a.out_dir);
  if (r.status == rockdem::RunStatus::interrupted) {
    if (g_speaks) std::cerr << "rockdem: " << r.message << "\n";
    return 4;
  }
  if (r.status != rockdem::RunStatus::completed) {
    if (g_speaks) std::cerr << "rockdem: run failed: " << r.message << "; last state written to " << a.out_dir << "\n";
    return 3;
  }
  return 0;
}

// Every check before the folder is touched: a refused command changes nothing. `launched`:
// the processes mpirun started, a run over them where `over_processes`.
int run_command(RunArgs a, int launched, bool over_processes) {
  if (a.case_path.empty() && a.resume_dir.empty()) return bad_input("run: give a case file, or --resume DIR");
  if (!a.resume_dir.empty()) {
    if (!a.out_dir.empty() && a.out_dir != a.resume_dir) return bad_input("--out and --resume name different folders");
    a.out_dir = a.resume_dir;
    a.case_path = a.resume_dir + "/case.toml";
    if (fs::exists(a.resume_dir + "/centres.csv"))
      return bad_input(a.resume_dir + ": a run of a sample of given centres (centres.csv), which case.toml alone "
                       "does not make; its state is read in Python: rockdem.Simulation.from_checkpoint(DIR)");
    if (!fs::exists(a.resume_dir + "/checkpoint.bin")) return bad_input(a.resume_dir + ": no checkpoint.bin to resume from");
  }
  rockdem::CaseConfig cfg;
  double bound = 0.0;
  if (const int rc = read_checked_case(a.case_path, a.overrides, a.allow_unstable, cfg, bound)) return rc;
  if (a.out_dir.empty()) a.out_dir = "runs/" + cfg.name;  // a plain file name (validated)
  if (a.threads > omp_get_num_procs() && g_speaks)
    std::cerr << "rockdem: warning: --threads " << a.threads << " is more than the " << omp_get_num_procs()
              << " hardware threads: the results are the same, the run slower\n";
#ifdef ROCKDEM_WITH_MPI
  if (over_processes) try {  // a block the processes cannot share: refused by each
      rockdem::case_decomposition(cfg, launched);
    } catch (const rockdem::DecompositionError& e) {
      return bad_input(a.case_path + ": " + e.what() + " (rockdem decompose shows the grids)");
    }
#endif
  std::optional<rockdem::FolderLock> lock;  // held until the command ends, by the process that writes
  std::string why;
  if (g_speaks) why = rockdem::take_run_folder(a.out_dir, a.force, !a.resume_dir.empty(), lock);
#ifdef ROCKDEM_WITH_MPI
  if (over_processes) {  // the other processes learn whether process 0 took the folder
    int refused = !why.empty();
    MPI_Bcast(&refused, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (refused) return bad_input(why);
  }
#endif
  if (!why.empty()) return bad_input(why);

  try {
    rockdem::RunOptions opt;
    opt.out_dir = a.out_dir;
    opt.threads = a.threads;
    opt.progress = a.quiet                    ? rockdem::Progress::silent
                   : isatty(STDERR_FILENO) ? rockdem::Progress::terminal
                                           : rockdem::Progress::log;
    opt.resume = !a.resume_dir.empty();
    opt.stop_at_step = a.stop_at_step;
    opt.energy_watchdog = !a.allow_unstable;
    opt.stable_time_step_bound = bound;
    opt.processes = launched;
#ifdef ROCKDEM_WITH_MPI
    if (over_processes) return run_exit_code(cfg, rockdem::run_case_distributed(cfg, opt, MPI_COMM_WORLD), a);
#else
    (void)over_processes;
#endif
    return run_exit_code(cfg, rockdem::run_case(cfg, opt), a);
  } catch (const rockdem::CheckpointError& e) {
    return bad_input(e.what());
  } catch (const rockdem::RunRefused& e) {
    return bad_input(e.what());
  }
}

// The command line as parsed and run; main() turns what escapes it into messages.
int run_main(int argc, char** argv) {
  CLI::App app{"rockdem: the extended DEM of Matsuda & Iwase (2002) for rock fracture"};
  app.set_version_flag("--version", rockdem::version());
  app.require_subcommand(1);
  app.footer(
      "Examples:\n  rockdem run cases/case_a.toml --out runs/case_a --threads 2\n"
      "  rockdem run cases/case_a.toml --set walls.friction=0 --set model.rotation_slip=unbonded_only\n"
      "  rockdem check cases/case_a.toml --set loading.time_step=2e-4\n  rockdem check --keys\n"
      "Exit codes: 0 done, 1 I/O or internal error, 2 bad input, 3 the run failed (non-finite value or "
      "energy created), 4 interrupted (continue with run --resume DIR).");
  RunArgs run_args;
  CheckArgs check_args;
  BenchArgs bench_args;
  DecomposeArgs decompose_args;
  const CLI::App* run = add_run_command(app, run_args);
  const CLI::App* check = add_check_command(app, check_args);
  const CLI::App* bench = add_bench_command(app, bench_args);
  const CLI::App* decompose = add_decompose_command(app, decompose_args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    if (code != 0) print_suggestions(app, argc, argv);
    return code == 0 ? 0 : 2;
  }
  try {  // the step kernel first: a ROCKDEM_KERNEL this build or CPU lacks changes nothing
    rockdem::step_kernel();
  } catch (const rockdem::KernelError& e) {
    return bad_input(e.what());
  }

  // Processes started together by mpirun: a run over them where built with MPI; else each would
  // write the same folder, and each refuses
  const int launched = launched_processes();
#ifdef ROCKDEM_WITH_MPI
  const bool over_processes = launched > 1;
  if (over_processes && *bench && !bench_args.from.empty())
    return bad_input("started as one of " + std::to_string(launched) +
                     " processes (mpirun): --from times one process; start it without mpirun");
  if (over_processes && *bench && bench_args.kernels)
    return bad_input("started as one of " + std::to_string(launched) +
                     " processes (mpirun): --kernels times one process; start it without mpirun");
  std::optional<MpiSession> mpi;  // held to the end of the command: destroyed last
  if (over_processes && (*run || *bench)) mpi.emplace(argc, argv);
#else
  const bool over_processes = false;
  if (launched > 1 && (*run || *bench))
    return bad_input("started as one of " + std::to_string(launched) +
                     " processes (mpirun): this build has no MPI (ROCKDEM_MPI off) and runs a case in one "
                     "process; start it without mpirun");
#endif
  if (*decompose) return decompose_command(decompose_args);
  if (*bench) return bench_command(bench_args, over_processes);
  if (*check) return check_command(check_args);
  return run_command(run_args, launched, over_processes);
}

}  // namespace

// No exception leaves the program: each is a message and exit code 1.
int main(int argc, char** argv) {
  std::signal(SIGXFSZ, SIG_IGN);  // past a file size limit, a write fails and is reported
  wait_passively_when_oversubscribed(argc, argv);
  try {
    return run_main(argc, argv);
  } catch (const std::bad_alloc&) {
    if (g_speaks) std::cerr << "rockdem: error: out of memory\n";
  } catch (const std::exception& e) {
    if (g_speaks) std::cerr << "rockdem: error: " << e.what() << "\n";
  }
  return 1;
}
