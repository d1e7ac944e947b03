// run.hpp: a whole run of a case into a run folder (summary.json, stress_strain.csv,
// breaks.csv, case.toml, snapshots). Used by the command line and by tests.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rockdem/kernel/case_config.hpp"
#include "rockdem/io/checkpoint.hpp"
#include "rockdem/kernel/simulation.hpp"

namespace rockdem {

// What a run tells its user on stderr while it runs.
enum class Progress {
  silent,    // nothing
  terminal,  // one line rewritten in place, about every second
  log,       // a line at every 5% of the steps and at each snapshot (a batch job's log)
};

struct RunOptions {
  std::string out_dir;
  int threads = 1;  // per process
  Progress progress = Progress::silent;
  bool resume = false;        // continue from out_dir/checkpoint.bin
  long stop_at_step = -1;     // stop as if interrupted after this step (tests of restart)
  bool energy_watchdog = true;  // stop a run that creates energy (creates_energy below)
  // the case's stable time step bound (stability.hpp), s, where the caller has computed it
  // (the command line, to check the case); 0: run_case computes it for summary.json
  double stable_time_step_bound = 0.0;
  int processes = 1;  // of the run (distributed_run.hpp), for summary.json
  // called with each row of stress_strain.csv as it is written (the Python module's progress);
  // returning false ends the run as interrupted, as SIGINT does
  std::function<bool(const Simulation&, const CurveRow&)> on_row = nullptr;
  // the state at the start of the run, for the snapshot of the last good state when a run
  // fails with no checkpoint yet; nullptr: the case's own sample at t = 0
  std::function<Simulation()> initial_state = nullptr;
};

enum class RunStatus { completed, failed_non_finite, failed_energy, interrupted };

// The energy watchdog (MODEL.md, "energy ledger"): the sample is passive, so the energy it
// holds (kinetic, elastic) and has lost (viscous, friction, breaks) cannot exceed the work
// the walls did on it by more than the integrator's error (a few percent of it). A run whose
// excess exceeds the wall work itself is creating energy (a reading of eqs. 6, 9, 11 that
// pumps energy, or a time step past the damped stability limit) and stops as failed.
bool creates_energy(const CurveRow& row);

struct RunResult {
  RunStatus status = RunStatus::completed;
  std::string message;  // what went wrong, naming step, element and quantity
  // the headline numbers, as in summary.json (NaN where the curve has none, e.g. no peak yet)
  long steps = 0, bonds_broken = 0, bonds_initial = 0;
  double youngs_modulus = 0, peak_stress = 0, strain_at_peak = 0, strain_at_drop = 0;
  double wall_seconds = 0;
};

// A resume that cannot continue the folder as its checkpoint left it (a CSV missing, shorter
// or changed, a snapshot missing): bad input, refused before any file is touched.
struct RunRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The folder must exist and be empty or new (or hold the checkpoint when resuming). SIGINT and
// SIGTERM, while it runs, end the run cleanly at the end of the step: checkpoint, complete
// CSVs, summary marked "interrupted" (RunStatus::interrupted). Throws
// CheckpointError or RunRefused (nothing changed), or std::runtime_error on an I/O error
// during the run, naming the file (the CSVs' temporaries and the last checkpoint are kept,
// and the message says how to resume).
RunResult run_case(const CaseConfig& cfg, const RunOptions& opt);

// A run of a simulation the caller made (a sample of its own centres, say), from its current
// state to the case's final strain, into a new run folder as run_case writes it (made when
// absent): the curve from the current step on, the snapshots of the strains not yet passed.
// `break_step` is the step each initial bond broke at, -1 while intact. `s` ends in the run's
// last state. Throws as run_case does.
RunResult run_simulation(Simulation& s, const std::vector<long>& break_step, const RunOptions& opt);

}  // namespace rockdem
