// run.hpp: a whole run of a case into a run folder (summary.json, stress_strain.csv,
// breaks.csv, case.toml, snapshots) on one process, by the run driver (driver.hpp) over the
// whole state. Used by the command line and by tests.
#pragma once
#include <vector>

#include "rockdem/driver/driver.hpp"
#include "rockdem/model/case_config.hpp"
#include "rockdem/model/simulation.hpp"

namespace rockdem {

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
