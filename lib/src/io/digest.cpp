#include "rockdem/io/digest.hpp"

#include <xxhash.h>

#include <algorithm>
#include <fstream>
#include <new>
#include <vector>

namespace rockdem {

Digest::Digest() : state_(XXH3_createState(), [](void* p) { XXH3_freeState(static_cast<XXH3_state_t*>(p)); }) {
  if (!state_ || XXH3_64bits_reset(static_cast<XXH3_state_t*>(state_.get())) != XXH_OK)
    throw std::bad_alloc();
}
void Digest::add(const void* data, std::size_t bytes) {
  XXH3_64bits_update(static_cast<XXH3_state_t*>(state_.get()), data, bytes);
}
std::uint64_t Digest::value() const {
  return XXH3_64bits_digest(static_cast<const XXH3_state_t*>(state_.get()));
}

std::uint64_t digest_of(const std::string& bytes) { return XXH3_64bits(bytes.data(), bytes.size()); }

bool add_file_bytes(const std::string& path, std::uint64_t from, std::uint64_t to, Digest& d) {
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.seekg(static_cast<std::streamoff>(from))) return false;
  std::vector<char> buf(1 << 20);
  for (std::uint64_t left = to - from; left > 0;) {
    const auto n = static_cast<std::streamsize>(std::min<std::uint64_t>(left, buf.size()));
    in.read(buf.data(), n);
    if (in.gcount() != n) return false;
    d.add(buf.data(), static_cast<std::size_t>(n));
    left -= static_cast<std::uint64_t>(n);
  }
  return true;
}

bool file_prefix_digest(const std::string& path, std::uint64_t bytes, std::uint64_t& digest) {
  Digest d;
  if (!add_file_bytes(path, 0, bytes, d)) return false;
  digest = d.value();
  return true;
}

}  // namespace rockdem
