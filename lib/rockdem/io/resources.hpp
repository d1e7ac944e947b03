// resources.hpp: what a run needs of the machine, checked before anything is allocated or
// written, so that a case too large for it is refused with figures instead of aborting.
#pragma once
#include <cstdint>
#include <string>

#include "rockdem/model/case_config.hpp"

namespace rockdem {

// Peak memory of a run or of `check`, bytes: an upper estimate from the grid alone (measured
// peaks: 1.55 kB per element at 279,075 elements and 1.35 kB at 1M; 2 kB taken, plus 64 MiB).
std::uint64_t memory_needed(const CaseConfig& cfg);

// Memory the process may still use, bytes: MemAvailable, or the cgroup's limit less its use
// where that is lower; 0 when neither can be read.
std::uint64_t memory_available();

// "sample.grid: ..." when the run would not fit in memory_available(), else "".
std::string memory_refusal(const CaseConfig& cfg);

}  // namespace rockdem
