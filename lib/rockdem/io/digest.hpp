// digest.hpp: 64-bit content digests (XXH3, Debian's libxxhash) that guard a checkpoint and
// the files it continues against corruption and mix-ups. Not cryptographic: they catch flipped
// bytes, truncation and files of another run, not a forger.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

namespace rockdem {

class Digest {
 public:
  Digest();
  void add(const void* data, std::size_t bytes);
  std::uint64_t value() const;
 private:
  std::shared_ptr<void> state_;  // XXH3_state_t, freed with XXH3_freeState
};

std::uint64_t digest_of(const std::string& bytes);

// The digest of the first `bytes` bytes of a file; false when it is shorter or unreadable.
bool file_prefix_digest(const std::string& path, std::uint64_t bytes, std::uint64_t& digest);

}  // namespace rockdem
