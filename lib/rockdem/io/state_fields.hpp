// state_fields.hpp: the arrays and values of a run's state in one order, for what writes or
// reads them whole: the checkpoint (checkpoint.cpp) and a process's part sent to it
// (distributed_run.cpp). `io.pod(x)` takes a value, `io.vec(v)` an array, `io.set(v)` an array
// of indices whose order the writer may choose (a checkpoint writes it ascending, so that it
// does not depend on how the pairs were scheduled): the same calls write and read. The fields
// come from the lists of state.hpp; so do the bytes of one element or pair that the processes
// send each other (pack(), unpack()).
#pragma once
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "rockdem/model/case_config.hpp"
#include "rockdem/model/state.hpp"

namespace rockdem {

// Whether the checkpoint stores a field under the case's reading
template <class Member>
bool checkpointed(const Field<Member>& f, const CaseConfig& cfg) {
  return f.role != FieldRole::result && (!f.moment_only || holds_bond_moments(cfg.model));
}

template <class IO, class Sim>
void state_fields(IO& io, Sim& s) {
  io.pod(s.step);
  io.pod(s.schedule.searches);
  io.pod(s.schedule.skin);
  for (auto& w : s.walls) io.pod(w);
  const auto stored = [&](auto f) { return checkpointed(f, s.cfg); };
  element_fields([&](auto f) {
    if (stored(f)) io.vec(s.el.*f.member);
  });
  io.vec(s.schedule.u_at_search);
  for (auto& c : s.wall_contacts)
    wall_contact_fields([&](auto f) {
      if (stored(f)) io.vec(c.*f.member);
    });
  pair_fields([&](auto f) {
    if (stored(f)) io.vec(s.pairs.*f.member);
  });
  io.set(s.schedule.eval_pair);
}

// The step's results of the elements and pairs, which state_fields leaves out
template <class IO, class Sim>
void result_fields(IO& io, Sim& s) {
  element_fields([&](auto f) {
    if (f.role == FieldRole::result) io.vec(s.el.*f.member);
  });
  pair_fields([&](auto f) {
    if (f.role == FieldRole::result) io.vec(s.pairs.*f.member);
  });
}

// After reading state_fields (and result_fields where `results_read`): every field not read
// blank, one value per element or pair (none for the bond moment's without them); this step's
// results are written by the step before it reads them.
template <class Sim>
void blank_fields_not_read(Sim& s, bool results_read) {
  const auto not_read = [&](auto f) {
    return f.role == FieldRole::result ? !results_read : !checkpointed(f, s.cfg);
  };
  element_fields([&](auto f) {
    if (not_read(f)) (s.el.*f.member).assign(s.el.size(), blank_value(f));
  });
  s.pairs.moments = holds_bond_moments(s.cfg.model);  // a part read from bytes learns it here
  pair_fields([&](auto f) {
    if (not_read(f)) (s.pairs.*f.member).assign(s.pairs.rows(f), blank_value(f));
  });
}

// Whether every field read has one value per element or per pair (Pairs::rows)
template <class Sim>
bool fields_sized(const Sim& s) {
  bool ok = s.schedule.u_at_search.size() == s.el.size();
  element_fields([&](auto f) { ok = ok && (s.el.*f.member).size() == s.el.size(); });
  for (const auto& c : s.wall_contacts) wall_contact_fields([&](auto f) { ok = ok && (c.*f.member).size() == s.el.size(); });
  pair_fields([&](auto f) { ok = ok && (s.pairs.*f.member).size() == s.pairs.rows(f); });
  return ok;
}

// One element's or pair's values as bytes: `fields` is one of the lists of state.hpp (as a
// callable, e.g. [](auto&& f) { element_fields(f); }) and `pick` chooses by role.
template <class Fields, class Pick>
constexpr std::size_t packed_bytes(Fields fields, Pick pick) {
  std::size_t n = 0;
  fields([&](auto f) {
    if (pick(f.role)) n += sizeof(typename FieldArray<decltype(f.member)>::value_type);
  });
  return n;
}
// value k of each picked field of `from`, in list order, into `to` (a field not held, a
// bond moment's without them, as its blank value)
template <class Fields, class Pick, class S>
void pack(Fields fields, Pick pick, const S& from, std::size_t k, char* to) {
  fields([&](auto f) {
    if (!pick(f.role)) return;
    const auto& a = from.*f.member;
    const auto v = a.empty() && f.moment_only ? blank_value(f) : a[k];
    std::memcpy(to, static_cast<const void*>(&v), sizeof v);
    to += sizeof v;
  });
}
template <class Fields, class Pick, class S>
void unpack(Fields fields, Pick pick, S& to, std::size_t k, const char* from) {
  fields([&](auto f) {
    if (!pick(f.role)) return;
    auto& a = to.*f.member;
    if (!(a.empty() && f.moment_only)) std::memcpy(static_cast<void*>(&a[k]), from, sizeof a[k]);
    from += sizeof a[k];
  });
}
// Of bytes packed with `pick`, those of the fields `subset` also picks
template <class Fields, class Pick, class Subset>
void pack_subset(Fields fields, Pick pick, Subset subset, const char* from, char* to) {
  fields([&](auto f) {
    if (!pick(f.role)) return;
    constexpr std::size_t n = sizeof(typename FieldArray<decltype(f.member)>::value_type);
    if (subset(f.role)) {
      std::memcpy(to, from, n);
      to += n;
    }
    from += n;
  });
}

// The value of field `member` in bytes packed with `pick` (which picks it)
template <class Fields, class Pick, class Member>
typename FieldArray<Member>::value_type packed_value(Fields fields, Pick pick, const char* from, Member member) {
  typename FieldArray<Member>::value_type out{};
  fields([&](auto f) {
    if (!pick(f.role)) return;
    constexpr std::size_t n = sizeof(typename FieldArray<decltype(f.member)>::value_type);
    if constexpr (std::is_same_v<decltype(f.member), Member>)
      if (f.member == member) std::memcpy(static_cast<void*>(&out), from, n);
    from += n;
  });
  return out;
}

constexpr auto kElementFields = [](auto&& f) { element_fields(f); };
constexpr auto kPairFields = [](auto&& f) { pair_fields(f); };
constexpr auto kWallContactFields = [](auto&& f) { wall_contact_fields(f); };
constexpr auto kEveryField = [](FieldRole) { return true; };
// what a new halo element needs of its owner's, and what the owner sends it after each step
constexpr auto kHaloFields = [](FieldRole role) { return role == FieldRole::halo || role == FieldRole::halo_prev; };
constexpr auto kStepHaloFields = [](FieldRole role) { return role == FieldRole::halo; };
constexpr auto kButEnds = [](FieldRole role) { return role != FieldRole::ends; };

}  // namespace rockdem
