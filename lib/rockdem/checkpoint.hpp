// checkpoint.hpp: the complete state of a run, written so that a resumed run continues
// bit for bit. Binary, native byte order (a checkpoint is resumed on the machine that wrote
// it); a header with a magic word, the format version and the array sizes guards it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "output.hpp"
#include "simulation.hpp"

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
  std::uint64_t curve_bytes = 0, breaks_bytes = 0;  // lengths of the two CSVs at the checkpoint
};

void write_checkpoint(const std::string& path, const Simulation& s, const DriverState& d);
// Restores into a simulation made from the same case; throws std::runtime_error naming the
// file when it is missing, truncated or from another case.
void read_checkpoint(const std::string& path, Simulation& s, DriverState& d);

}  // namespace rockdem
