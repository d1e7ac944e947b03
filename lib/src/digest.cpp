#include "rockdem/io/digest.hpp"

#include <xxhash.h>

#include <fstream>
#include <new>
#include <vector>

namespace rockdem {

Digest::Digest() {
  XXH3_state_t* s = XXH3_createState();
  if (!s || XXH3_64bits_reset(s) != XXH_OK) throw std::bad_alloc();
  state_ = std::shared_ptr<void>(s, [](void* p) { XXH3_freeState(static_cast<XXH3_state_t*>(p)); });
}
void Digest::add(const void* data, std::size_t bytes) {
  XXH3_64bits_update(static_cast<XXH3_state_t*>(state_.get()), data, bytes);
}
std::uint64_t Digest::value() const {
  return XXH3_64bits_digest(static_cast<const XXH3_state_t*>(state_.get()));
}

std::uint64_t digest_of(const std::string& bytes) { return XXH3_64bits(bytes.data(), bytes.size()); }

bool file_prefix_digest(const std::string& path, std::uint64_t bytes, std::uint64_t& digest) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  Digest d;
  std::vector<char> buf(1 << 20);
  while (bytes > 0) {
    const auto n = static_cast<std::streamsize>(std::min<std::uint64_t>(bytes, buf.size()));
    in.read(buf.data(), n);
    if (in.gcount() != n) return false;
    d.add(buf.data(), static_cast<std::size_t>(n));
    bytes -= static_cast<std::uint64_t>(n);
  }
  digest = d.value();
  return true;
}

}  // namespace rockdem
