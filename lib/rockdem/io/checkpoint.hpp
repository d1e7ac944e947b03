// checkpoint.hpp: the complete state of a run, written so that a resumed run continues
// bit for bit. A format of its own (no HDF5 or similar: a flat dump of the state arrays is
// all a bitwise restart needs, and it stays readable by this code alone). Binary, native byte order (a checkpoint is resumed on the machine that wrote
// it). A magic word with the format version opens it; the fingerprint of the case it belongs
// to (the digest of the case as case_to_toml writes it) follows; a digest of every byte before
// it closes it, so that flipped bytes, truncation and another case's checkpoint are refused.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rockdem/io/output.hpp"
#include "rockdem/kernel/simulation.hpp"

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

// A checkpoint that cannot be used: missing, of another format or case, corrupt (bad input).
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::uint64_t case_fingerprint(const CaseConfig& cfg);

void write_checkpoint(const std::string& path, const Simulation& s, const DriverState& d);
// Restores into a simulation made from the same case; throws CheckpointError naming the file
// and the reason when it is missing, of another format, corrupt or of another case.
void read_checkpoint(const std::string& path, Simulation& s, DriverState& d);

}  // namespace rockdem
