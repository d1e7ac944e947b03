#include "rockdem/io/checkpoint.hpp"

#include "rockdem/io/case_file.hpp"
#include "rockdem/io/digest.hpp"
#include "rockdem/driver/driver.hpp"
#include "rockdem/io/state_fields.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace rockdem {

namespace {

constexpr std::uint64_t kMagic = 0x726f636b64656d36ULL;  // "rockdem6"

// Every byte written goes into the digest that closes the file.
struct Writer {
  std::ostream& o;
  Digest digest;
  void bytes(const void* p, std::size_t n) {
    o.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    digest.add(p, n);
  }
  template <class T>
  void pod(const T& x) {
    static_assert(std::is_trivially_copyable<T>::value, "raw bytes only");
    bytes(&x, sizeof x);
  }
  template <class T, class A>
  void vec(const std::vector<T, A>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) bytes(v.data(), sizeof(T) * v.size());
  }
  // a set of indices, written ascending whatever its order in memory
  void set(const std::vector<int>& v) {
    std::vector<int> sorted(v);
    std::sort(sorted.begin(), sorted.end());
    vec(sorted);
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    bytes(s.data(), s.size());
  }
};

struct Reader {
  std::istream& in;
  const std::string& path;
  void need(bool ok) const {
    if (!ok || !in) throw CheckpointError(path + ": checkpoint is truncated or corrupt");
  }
  template <class T>
  void pod(T& x) {
    in.read(reinterpret_cast<char*>(&x), sizeof x);
    need(true);
  }
  template <class T, class A>
  void vec(std::vector<T, A>& v, std::uint64_t expect = UINT64_MAX) {
    std::uint64_t n = 0;
    pod(n);
    need(expect == UINT64_MAX || n == expect);
    need(n < (1ULL << 34));
    v.resize(n);
    if (n) in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(sizeof(T) * n));
    need(true);
  }
  void set(std::vector<int>& v) { vec(v); }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    need(n < 4096);
    s.resize(n);
    in.read(s.data(), static_cast<std::streamsize>(n));
    need(true);
  }
};

template <class IO, class Sim, class Drv>
void fields(IO& io, Sim& s, Drv& d) {
  state_fields(io, s);
  io.vec(d.rows);
  io.vec(d.break_step);
  io.pod(d.first_break);
  io.pod(d.broken);
  io.pod(d.next_snap);
  io.pod(d.next_broken_snap);
  io.pod(d.next_drop_snap);
  io.pod(d.peak_stress);
  io.pod(d.curve_bytes);
  io.pod(d.breaks_bytes);
  io.pod(d.curve_digest);
  io.pod(d.breaks_digest);
}

// The checkpoint's own digest, over every byte before its last 8, against those 8 bytes.
void check_digest(const std::string& path) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  std::uint64_t computed = 0, stored = 0;
  std::ifstream in(path, std::ios::binary);
  if (ec || size < 16 || !file_prefix_digest(path, size - 8, computed) ||
      !in.seekg(static_cast<std::streamoff>(size - 8)) ||
      !in.read(reinterpret_cast<char*>(&stored), sizeof stored))
    throw CheckpointError(path + ": checkpoint is truncated or unreadable");
  if (computed != stored)
    throw CheckpointError(path + ": checkpoint is corrupt (its content digest does not match: "
                          "changed or damaged bytes); run the case again, or resume from a copy");
}

}  // namespace

std::uint64_t case_fingerprint(const CaseConfig& cfg) { return digest_of(case_to_toml(cfg)); }

void write_checkpoint(const std::string& path, const Simulation& s, const DriverState& d) {
  AtomicFile f(path);
  Writer w{f.stream(), Digest()};
  w.pod(kMagic);
  w.pod(case_fingerprint(s.cfg));
  fields(w, s, d);
  w.pod(static_cast<std::uint64_t>(d.snaps.size()));
  for (const auto& r : d.snaps) {
    w.pod(r.time);
    w.pod(r.strain);
    w.str(r.elements_file);
    w.str(r.cracks_file);
  }
  const std::uint64_t digest = w.digest.value();
  f.stream().write(reinterpret_cast<const char*>(&digest), sizeof digest);
  f.commit();
}

void read_checkpoint(const std::string& path, Simulation& s, DriverState& d) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": no checkpoint to resume from");
  Reader r{in, path};
  std::uint64_t magic = 0, fingerprint = 0;
  r.pod(magic);
  if ((magic & ~0xffULL) == (kMagic & ~0xffULL) && magic != kMagic)  // "rockdem" + another digit
    throw CheckpointError(path + ": checkpoint of another rockdem version (format " +
                          std::string(1, static_cast<char>(magic & 0xff)) + ", this one reads " +
                          std::string(1, static_cast<char>(kMagic & 0xff)) +
                          "); run the case again from the start");
  if (magic != kMagic) throw CheckpointError(path + ": not a rockdem checkpoint");
  check_digest(path);
  r.pod(fingerprint);
  if (fingerprint != case_fingerprint(s.cfg))
    throw CheckpointError(path + ": checkpoint belongs to another case: its case fingerprint does "
                          "not match the case it is resumed with (" + s.cfg.name +
                          ", the folder's case.toml); it cannot continue this run");
  const std::size_t n = s.el.size();
  fields(r, s, d);
  std::uint64_t ns = 0;
  r.pod(ns);
  r.need(ns < 100000);
  d.snaps.resize(ns);
  for (auto& rec : d.snaps) {
    r.pod(rec.time);
    r.pod(rec.strain);
    r.str(rec.elements_file);
    r.str(rec.cracks_file);
  }
  r.need(s.el.size() == n && d.break_step.size() == s.pairs.bonds_initial);
  blank_fields_not_read(s, false);
  r.need(fields_sized(s));
  std::vector<char> seen(s.pairs.size(), 0);  // each slot a pair of the list, none twice
  for (int p : s.schedule.eval_pair) {
    r.need(p >= 0 && p < static_cast<int>(s.pairs.size()) && !seen[p]);
    seen[p] = 1;
  }
  reorder_pairs_to_evaluate(s);
  rebuild_pair_lists(s);
}

}  // namespace rockdem
