// The field lists of state.hpp: every field of Elements, Pairs and WallContacts is in its list,
// once, so that resize, copies, messages and checkpoints, all made from the lists, take every one.
#include <catch2/catch.hpp>

#include <cstring>
#include <set>
#include <vector>

#include "rockdem/io/state_fields.hpp"
#include "rockdem/model/simulation.hpp"

using namespace rockdem;

namespace {

// The bytes of the arrays a list names, and the distinct arrays it names in `object`
template <class Fields, class S>
std::size_t listed_bytes(Fields fields, S& object, std::set<const void*>& arrays) {
  std::size_t bytes = 0;
  fields([&](auto f) {
    bytes += sizeof(object.*f.member);
    arrays.insert(&(object.*f.member));
  });
  return bytes;
}

template <class Fields>
int listed(Fields fields) {
  int n = 0;
  fields([&](auto) { ++n; });
  return n;
}

// Counts the arrays state_fields and result_fields pass, as a checkpoint writes them
struct CountingIO {
  int arrays = 0;
  template <class T>
  void pod(const T&) {}
  template <class V>
  void vec(const V&) {
    ++arrays;
  }
  void set(const std::vector<int>&) { ++arrays; }
};

}  // namespace

TEST_CASE("every field of Elements, Pairs and WallContacts is in its list, once", "[state]") {
  Elements el;
  Pairs pairs;
  WallContacts walls;
  std::set<const void*> e, p, w;
  // the structs hold nothing but their lists' arrays (Pairs: and its count of t = 0 bonds and
  // its flag `moments`, padded to the count's alignment)
  CHECK(listed_bytes(kElementFields, el, e) == sizeof(Elements));
  CHECK(listed_bytes(kPairFields, pairs, p) + sizeof(pairs.bonds_initial) + alignof(std::size_t) == sizeof(Pairs));
  CHECK(listed_bytes(kWallContactFields, walls, w) == sizeof(WallContacts));
  // ... each named once
  CHECK(static_cast<int>(e.size()) == listed(kElementFields));
  CHECK(static_cast<int>(p.size()) == listed(kPairFields));
  CHECK(static_cast<int>(w.size()) == listed(kWallContactFields));
}

TEST_CASE("resize gives every listed field one blank value per element or pair", "[state]") {
  Simulation s;
  s.el.resize(5);
  s.pairs.resize(3);
  for (auto& c : s.wall_contacts) c.resize(5);
  s.schedule.u_at_search.resize(5);
  CHECK(fields_sized(s));
  CHECK(s.pairs.state[2] == PairState::contact);
  CHECK(s.el.u[4] == Vec3::Zero());
  s.pairs.fn.push_back(0.0);  // one array of another length
  CHECK_FALSE(fields_sized(s));
}

TEST_CASE("the bond moment's fields are held under its reading only", "[state]") {
  Pairs without, with;
  with.moments = true;
  for (Pairs* p : {&without, &with}) p->resize(4);
  CHECK((without.bend.empty() && without.twist.empty() && without.bond_moment.empty()));
  CHECK((with.bend.size() == 4 && with.twist.size() == 4 && with.bond_moment.size() == 4));
  CHECK((without.fs.size() == 4 && without.force.size() == 4));
  // a pair's bytes from pairs without them carry blank moments into pairs with them, and back
  with.bend[1] = Vec3(1, 2, 3);
  without.fn[2] = 5.0;
  std::vector<char> bytes(packed_bytes(kPairFields, kEveryField));
  pack(kPairFields, kEveryField, without, 2, bytes.data());
  unpack(kPairFields, kEveryField, with, 1, bytes.data());
  CHECK((with.fn[1] == 5.0 && with.bend[1] == Vec3::Zero()));
  with.fn[3] = 7.0;
  pack(kPairFields, kEveryField, with, 3, bytes.data());
  unpack(kPairFields, kEveryField, without, 0, bytes.data());
  CHECK(without.fn[0] == 7.0);
  // a simulation's pairs hold them as its case's reading says
  CaseConfig cfg;
  cfg.model.rotation_constraint = RotationConstraint::bond_moment;
  const Simulation s = make_simulation(cfg, {Vec3::Zero(), Vec3(2 * cfg.material.r0, 0, 0)}, {{0, 1}}, {1.0}, false);
  CHECK((s.pairs.moments && s.pairs.bend.size() == 1 && fields_sized(s)));
}

TEST_CASE("a checkpoint takes every field but the step's results, the bond moments under their reading only",
          "[state]") {
  Simulation s;
  CountingIO io;
  s.cfg.model.rotation_constraint = RotationConstraint::bond_moment;
  state_fields(io, s);
  const int stored = io.arrays;
  result_fields(io, s);
  // every element, wall contact (two walls) and pair field, u_at_search and eval_pair
  CHECK(io.arrays == listed(kElementFields) + 2 * listed(kWallContactFields) + listed(kPairFields) + 2);
  CountingIO other;
  s.cfg.model.rotation_constraint = RotationConstraint::held_while_bonded;
  state_fields(other, s);
  CHECK(other.arrays == stored - 2);  // bend and twist
}

TEST_CASE("an element's and a pair's packed bytes carry every value back", "[state]") {
  Elements a, b;
  a.resize(2);
  b.resize(2);
  int x = 1;
  element_fields([&](auto f) {
    auto& v = (a.*f.member)[1];
    std::vector<unsigned char> bytes(sizeof v);
    for (auto& c : bytes) c = static_cast<unsigned char>(x++);
    std::memcpy(static_cast<void*>(&v), bytes.data(), sizeof v);
  });
  std::vector<char> packed(packed_bytes(kElementFields, kEveryField));
  pack(kElementFields, kEveryField, a, 1, packed.data());
  unpack(kElementFields, kEveryField, b, 0, packed.data());
  element_fields([&](auto f) {
    const void* was = &(a.*f.member)[1];
    const void* now = &(b.*f.member)[0];
    CHECK(std::memcmp(was, now, sizeof((a.*f.member)[1])) == 0);
  });
  CHECK(packed_value(kElementFields, kEveryField, packed.data(), &Elements::u) == a.u[1]);
  std::vector<char> halo(packed_bytes(kElementFields, kHaloFields));
  pack_subset(kElementFields, kEveryField, kHaloFields, packed.data(), halo.data());
  CHECK(packed_value(kElementFields, kHaloFields, halo.data(), &Elements::phi_prev) == a.phi_prev[1]);
}
