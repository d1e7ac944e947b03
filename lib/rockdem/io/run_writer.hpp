// run_writer.hpp: the files of a run folder, as a run writes them: case.toml, the rows of
// stress_strain.csv, the events of breaks.csv, the snapshots and their .pvd series, the
// checkpoint with the CSVs' lengths and digests, and summary.json. The run driver (driver.cpp)
// decides when; this unit knows how, and keeps a half-written CSV resumable on an I/O error.
#pragma once
#include <memory>
#include <string>

#include "rockdem/io/digest.hpp"
#include "rockdem/driver/driver.hpp"
#include "rockdem/io/output.hpp"
#include "rockdem/model/case_config.hpp"
#include "rockdem/model/simulation.hpp"

namespace rockdem {

class RunWriter {
 public:
  // A new run: case.toml and the CSVs' headers. A resume: the folder checked against the
  // checkpoint's record of it (RunRefused before any byte changes), the CSVs continued.
  RunWriter(std::string dir, const CaseConfig& cfg, const DriverState& d, bool resume);
  void row(const Reference& ref, const CurveRow& r);  // one row of stress_strain.csv
  // a step's bond failures, in pair order, with the strains after it; booked in d
  void breaks(const std::vector<BreakRecord>& events, const Strains& at, DriverState& d);
  void snapshot(const Simulation& s, DriverState& d);  // VTU files, pairs CSV, the series
  void checkpoint(const Simulation& s, DriverState& d);
  void check_written();  // throws naming the file when a write failed (disk full, quota)
  void commit_csvs();
  void keep_partial();   // on an I/O error: the CSVs' temporaries stay for a resume
  void summary(const Simulation& s, const DriverState& d, RunResult& r, const RunOptions& opt,
               double wall_seconds);  // summary.json; fills r's headline numbers
  std::string checkpoint_path() const { return dir_ + "/checkpoint.bin"; }
  long checkpoint_step() const { return checkpoint_step_; }  // -1: none in the folder

 private:
  // A CSV's running digest and how many of its bytes it covers: a checkpoint reads back only
  // the bytes written since the last one.
  struct Hashed {
    Digest digest;
    std::uint64_t bytes = 0;
  };
  std::string dir_;
  const CaseConfig& cfg_;
  std::unique_ptr<AtomicFile> curve_, breaks_;
  Hashed curve_hashed_, breaks_hashed_;
  long checkpoint_step_ = -1;
};

}  // namespace rockdem
