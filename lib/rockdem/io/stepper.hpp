// stepper.hpp: what the run driver (run.cpp) asks of the state it runs, in one process
// (run_case) or as one process's part of a run over several (distributed_run.hpp). Every process
// of a run calls the same members in the same order, and what they return is the same on every
// process unless a member says otherwise; only the process that writes() touches the run folder.
#pragma once
#include <vector>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/kernel/simulation.hpp"

namespace rockdem {

// A break event as breaks.csv records it: the event in global numbering, and its bond's
// midpoint at the start of the step
struct BreakRecord {
  BreakEvent event;
  Vec3 mid;
};

// What one step ended with, agreed over the processes
struct StepOutcome {
  enum Request { none = 0, stop_asked = 1, write_failed = 2 };  // the larger wins
  NonFinite non_finite;  // the first element (in global number) with a non-finite value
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

// The driver loop over any Stepper: rows, break events, snapshots, checkpoints and progress
// (run.hpp, run_case), from the state the stepper holds and `d` (new, or read with the
// checkpoint the stepper's state came from).
struct RunOptions;
struct RunResult;
RunResult drive_run(const CaseConfig& cfg, const RunOptions& opt, Stepper& stepper, DriverState& d);

}  // namespace rockdem
