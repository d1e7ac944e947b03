// driver.hpp: the run driver (driver.cpp), the loop over the steps that records rows, break
// events, snapshots, checkpoints and progress into a run folder: what it keeps beyond the state
// (CurveRow, DriverState), what it asks of the state it runs (Stepper: in one process, run.hpp,
// or as one process's part of a run over several, distributed_run.hpp), its options and its
// result. Every process of a run calls the Stepper's members in the same order, and what they
// return is the same on every process unless a member says otherwise; only the process that
// writes() touches the run folder.
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rockdem/io/output.hpp"
#include "rockdem/model/case_config.hpp"
#include "rockdem/model/simulation.hpp"

namespace rockdem {

struct CurveRow {  // one row of stress_strain.csv, as the summary needs it
  long step;
  Observation o;
  Ledger l;
};

// What the run driver keeps beyond the simulation.
struct DriverState {
  std::vector<CurveRow> rows;
  std::vector<long> break_step;   // per initial bond, -1 while intact
  long first_break = -1, broken = 0;
  std::vector<SnapshotRecord> snaps;
  std::uint64_t next_snap = 0;        // next of the snapshot strains
  std::uint64_t next_broken_snap = 0; // next of the broken-bond fractions
  std::uint64_t next_drop_snap = 0;   // next of the fractions of the peak stress
  double peak_stress = 0;             // the largest top-wall stress so far (configured area)
  std::uint64_t curve_bytes = 0, breaks_bytes = 0;  // lengths of the two CSVs at the checkpoint
  std::uint64_t curve_digest = 0, breaks_digest = 0;  // and digests of those first bytes
};

// A break event as breaks.csv records it: the event numbered as in the whole, and its bond's
// midpoint at the start of the step
struct BreakRecord {
  BreakEvent event;
  Vec3 mid;
};

// What one step ended with, agreed over the processes
struct StepOutcome {
  enum Request { none = 0, stop_asked = 1, write_failed = 2 };  // the larger wins
  NonFinite non_finite;  // the first element (least number in the whole) with a non-finite value
  long breaks = 0;       // bonds broken in the step
  int request = none;    // the largest any process made (advance()'s argument)
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual bool writes() const = 0;  // whether this process writes the run folder
  virtual long step() const = 0;
  virtual double nominal_strain() const = 0;
  virtual const Reference& reference() const = 0;  // the initial geometry (on every process)
  // one step, then the contact search when due; `request`: this process's StepOutcome::Request
  virtual StepOutcome advance(int request) = 0;
  virtual CurveRow row() = 0;  // the row of stress_strain.csv for the current state
  // the last step's break events in pair order and the strains after it (on the writer; the
  // other processes get none)
  virtual std::vector<BreakRecord> breaks(Strains& strains) = 0;
  // the whole state (on the writer: gathered from every process; elsewhere unspecified)
  virtual const Simulation& whole() = 0;
  // the largest `value` of the processes'
  virtual int agree(int value) = 0;
};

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
// The status as summary.json and the command line name it: completed, interrupted or failed
const char* to_string(RunStatus status);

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

// The driver loop over any Stepper: rows, break events, snapshots, checkpoints and progress,
// from the state the stepper holds and `d` (new, or read with the checkpoint the stepper's
// state came from).
RunResult drive_run(const CaseConfig& cfg, const RunOptions& opt, Stepper& stepper, DriverState& d);

}  // namespace rockdem
