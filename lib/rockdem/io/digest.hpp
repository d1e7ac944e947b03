// digest.hpp: 64-bit content digests (XXH3, Debian's libxxhash) that guard a checkpoint and
// the files it continues against corruption and mix-ups. Not cryptographic: they catch flipped
// bytes, truncation and files of another run, not a forger.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

namespace rockdem {

// A running digest: bytes added in turn; value() may be read at any point and adding go on.
class Digest {
 public:
  Digest();
  void add(const void* data, std::size_t bytes);
  std::uint64_t value() const;
 private:
  std::unique_ptr<void, void (*)(void*)> state_;  // XXH3_state_t
};

std::uint64_t digest_of(const std::string& bytes);

// Adds bytes [from, to) of a file to `d`; false when the file is shorter or unreadable.
bool add_file_bytes(const std::string& path, std::uint64_t from, std::uint64_t to, Digest& d);

// The digest of the first `bytes` bytes of a file; false when it is shorter or unreadable.
bool file_prefix_digest(const std::string& path, std::uint64_t bytes, std::uint64_t& digest);

}  // namespace rockdem
