// run.hpp: a whole run of a case into a run folder (summary.json, stress_strain.csv,
// breaks.csv, case.toml, snapshots). Used by the command line and by tests.
#pragma once
#include <string>

#include "case_config.hpp"

namespace rockdem {

struct RunOptions {
  std::string out_dir;
  int threads = 1;
  bool progress = false;  // progress lines on stderr
};

enum class RunStatus { completed, failed_non_finite };

struct RunResult {
  RunStatus status = RunStatus::completed;
  std::string message;  // what went wrong, naming step, element and quantity
};

// The folder must exist and be empty or new. Throws std::runtime_error on I/O errors.
RunResult run_case(const CaseConfig& cfg, const RunOptions& opt);

}  // namespace rockdem
