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

#include "rockdem/model/simulation.hpp"

namespace rockdem {

struct DriverState;  // driver.hpp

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
