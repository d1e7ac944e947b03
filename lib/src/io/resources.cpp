#include "rockdem/io/resources.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

namespace rockdem {

std::uint64_t memory_needed(const CaseConfig& cfg) {
  const double sites = static_cast<double>(cfg.sample.grid[0]) * cfg.sample.grid[1] * cfg.sample.grid[2];
  const double elements = 0.5 * sites + 1.0;  // fcc: the sites with an even index sum
  return static_cast<std::uint64_t>(elements * 2048.0) + (64ULL << 20);
}

namespace {
std::uint64_t read_number(const char* path) {  // a file holding one number, or "max"
  std::ifstream in(path);
  std::uint64_t x = 0;
  return in >> x ? x : 0;
}
}  // namespace

std::uint64_t memory_available() {
  std::uint64_t avail = 0;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);)
    if (line.rfind("MemAvailable:", 0) == 0) avail = std::stoull(line.substr(13)) * 1024;
  const std::uint64_t limit = read_number("/sys/fs/cgroup/memory.max");
  if (limit > 0) {
    const std::uint64_t used = read_number("/sys/fs/cgroup/memory.current");
    const std::uint64_t left = limit > used ? limit - used : 0;
    avail = avail == 0 ? left : std::min(avail, left);
  }
  return avail;
}

std::string memory_refusal(const CaseConfig& cfg) {
  const std::uint64_t need = memory_needed(cfg), have = memory_available();
  if (have == 0 || need <= have) return "";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "sample.grid: [%d, %d, %d] needs about %.1f GB of memory (2 kB per element), "
                "more than the %.1f GB available on this machine",
                cfg.sample.grid[0], cfg.sample.grid[1], cfg.sample.grid[2], need / 1e9, have / 1e9);
  return buf;
}

}  // namespace rockdem
