#include "rockdem/checkpoint.hpp"

#include <fstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace rockdem {

namespace {

constexpr std::uint64_t kMagic = 0x726f636b64656d33ULL;  // "rockdem3"

struct Writer {
  std::ostream& o;
  template <class T>
  void pod(const T& x) {
    static_assert(std::is_trivially_copyable<T>::value, "raw bytes only");
    o.write(reinterpret_cast<const char*>(&x), sizeof x);
  }
  template <class T, class A>
  void vec(const std::vector<T, A>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    o.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
};

struct Reader {
  std::istream& in;
  const std::string& path;
  void need(bool ok) const {
    if (!ok || !in) throw std::runtime_error(path + ": checkpoint is truncated or corrupt");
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
  io.pod(s.step);
  io.pod(s.searches);
  io.pod(s.skin);
  io.pod(s.ledger);
  for (auto& w : s.walls) io.pod(w);
  io.vec(s.el.u);
  io.vec(s.el.u_prev);
  io.vec(s.el.v);
  io.vec(s.el.phi);
  io.vec(s.el.phi_prev);
  io.vec(s.el.omega);
  io.vec(s.u_at_search);
  for (auto& c : s.wall_contacts) {
    io.vec(c.fs);
    io.vec(c.fn);
    io.vec(c.f);
  }
  io.vec(s.pairs.i);
  io.vec(s.pairs.j);
  io.vec(s.pairs.state);
  io.vec(s.pairs.cohesion);
  io.vec(s.pairs.fn);
  io.vec(s.pairs.fs);
  io.vec(s.eval_pair);
  io.vec(d.rows);
  io.vec(d.break_step);
  io.pod(d.first_break);
  io.pod(d.broken);
  io.pod(d.next_snap);
  io.pod(d.next_broken_snap);
  io.pod(d.curve_bytes);
  io.pod(d.breaks_bytes);
}

}  // namespace

void write_checkpoint(const std::string& path, const Simulation& s, const DriverState& d) {
  AtomicFile f(path);
  Writer w{f.stream()};
  w.pod(kMagic);
  w.pod(static_cast<std::uint64_t>(s.el.size()));
  w.pod(static_cast<std::uint64_t>(s.pairs.bonds_initial));
  fields(w, s, d);
  w.pod(static_cast<std::uint64_t>(d.snaps.size()));
  for (const auto& r : d.snaps) {
    w.pod(r.time);
    w.pod(r.strain);
    w.str(r.elements_file);
    w.str(r.cracks_file);
  }
  w.pod(kMagic);
  f.commit();
}

void read_checkpoint(const std::string& path, Simulation& s, DriverState& d) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": no checkpoint to resume from");
  Reader r{in, path};
  std::uint64_t magic = 0, n = 0, nb = 0;
  r.pod(magic);
  if ((magic & ~0xffULL) == (kMagic & ~0xffULL) && magic != kMagic)  // "rockdem" + another digit
    throw std::runtime_error(path + ": checkpoint of another rockdem version (format " +
                             std::string(1, static_cast<char>(magic & 0xff)) + ", this one reads " +
                             std::string(1, static_cast<char>(kMagic & 0xff)) +
                             "); run the case again from the start");
  r.need(magic == kMagic);
  r.pod(n);
  r.pod(nb);
  if (n != s.el.size() || nb != s.pairs.bonds_initial)
    throw std::runtime_error(path + ": checkpoint is of another sample (" + std::to_string(n) +
                             " elements, " + std::to_string(nb) + " bonds)");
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
  r.pod(magic);
  r.need(magic == kMagic);
  std::vector<char> seen(s.pairs.size(), 0);  // each slot a pair of the list, none twice
  for (int p : s.eval_pair) {
    r.need(p >= 0 && p < static_cast<int>(s.pairs.size()) && !seen[p]);
    seen[p] = 1;
  }
  s.pairs.force.assign(s.pairs.size(), PairForce{});
  rebuild_pair_lists(s);
}

}  // namespace rockdem
