// libFuzzer target: any bytes given to the case-file parser and validator either parse to a
// valid case or raise CaseError with a message; nothing else (crash, hang, other exception,
// sanitizer report) is acceptable. A valid case must also survive a write/read round trip.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rockdem/io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rockdem::CaseConfig c = rockdem::parse_case(text, "fuzz.toml");
    const std::string written = rockdem::case_to_toml(c);
    if (rockdem::case_to_toml(rockdem::parse_case(written, "round-trip.toml")) != written) std::abort();
  } catch (const rockdem::CaseError& e) {
    if (std::string(e.what()).empty()) std::abort();  // an error must say something
  }
  return 0;
}
