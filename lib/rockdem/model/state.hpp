// state.hpp: structure-of-arrays state of elements, pairs and walls.
//
// Elements carry the leapfrog state: positions u at t and t - dt (eq. 4-5 need both),
// half-step velocities, the accumulated rotation vector phi (the paper's phi) at t and t - dt,
// half-step angular velocities, and the gathered force and moment.
// Pairs are i < j. The first `bonds_initial` pairs are the t = 0 bonds, in a fixed order that
// never changes (a broken bond stays, flagged, and acts as a contact); pairs after them are
// contacts found by the search between elements that were never bonded.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace rockdem {

using Vec3 = Eigen::Vector3d;

// Storage of the arrays the step loop moves a register's worth at a time: 64-byte aligned, so
// that a chunk of kLanes elements or pairs never straddles two cache lines (malloc's 16-byte
// alignment varies from run to run, and the loop's speed with it).
template <class T>
struct CacheAligned {
  using value_type = T;
  CacheAligned() = default;
  template <class U>
  CacheAligned(const CacheAligned<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const CacheAligned<U>&) const { return true; }
  template <class U>
  bool operator!=(const CacheAligned<U>&) const { return false; }
};
template <class T>
using Array = std::vector<T, CacheAligned<T>>;

struct Elements {
  Array<Vec3> u, u_prev;            // position at t and t - dt, m
  Array<Vec3> v;                    // velocity at t - dt/2, m/s
  Array<Vec3> phi, phi_prev;        // rotation vector at t and t - dt, rad
  Array<Vec3> omega;                // angular velocity at t - dt/2, rad/s
  Array<Vec3> force, moment;        // total force and moment at t, N and N m
  // energies booked on the element since t = 0, J, summed exactly into the ledger (Ledger):
  // its walls' work on it; what its walls and the pairs it is i of dissipated and released
  std::vector<double> wall_work, viscous, friction, released;

  std::size_t size() const { return u.size(); }
  void resize(std::size_t n);
};

// The per-step result of the pair law that its two elements gather: one 64-byte record, a
// cache line, per pair, so an element reads each of its pairs with one load.
struct alignas(64) PairForce {
  Vec3 f_on_i = Vec3::Zero();   // total force on i from j (elastic + viscous), N; j gets -f_on_i
  double viscous = 0.0;         // energy its dampers dissipated this step, J (booked on i)
  Vec3 m_on_ij = Vec3::Zero();  // moment on i and on j (equal, eq. 19), N m
  double friction = 0.0;        // energy its Coulomb slip dissipated this step, J (booked on i)
};
static_assert(sizeof(PairForce) == 64 && alignof(Vec3) == 8, "f_on_i, viscous, m_on_ij, friction");

enum class PairState : std::uint8_t { bonded, broken, contact };

struct Pairs {
  std::vector<int> i, j;
  std::vector<PairState> state;
  Array<double> cohesion;        // c of the bond, N (0 for contacts)
  Array<double> fn;              // normal force, compression positive, N
  Array<Vec3> fs;                // shear force on i from j, N (history, in the tangent plane)
  // the bond moment on i from j (zero for every pair but an intact bond): bending, N m
  // (history, in the tangent plane), and twisting about n, N m; and this step's total moment
  // on i (elastic + damper; j gets minus it). Held only where `moments`: empty otherwise.
  Array<Vec3> bend;
  Array<double> twist;
  Array<Vec3> bond_moment;
  std::vector<PairForce> force;   // this step's results of the pair law, gathered onto elements
  std::size_t bonds_initial = 0;
  bool moments = false;  // model.rotation_constraint = "bond_moment" (holds_bond_moments())

  std::size_t size() const { return i.size(); }
  void resize(std::size_t n);
  // whether a field's array is held: every field but a bond moment's without `moments`
  template <class Field>
  bool holds(const Field& f) const { return !f.moment_only || moments; }
  // how many values a field holds: one per pair where it is held, else none
  template <class Field>
  std::size_t rows(const Field& f) const { return holds(f) ? size() : 0; }
};

// One rigid wall per end: a plane normal to z at height z, moving at vz.
struct Wall {
  double z = 0.0;   // position, m
  double vz = 0.0;  // velocity, m/s
  double outward = 1.0;  // +1: top wall (spheres below it), -1: bottom wall
};

struct WallContacts {          // per element, one slot per wall
  std::vector<Vec3> fs;        // shear force on the element from the wall, N
  std::vector<double> fn;      // normal force, compression positive, N
  std::vector<Vec3> f;         // total force on the element from the wall this step, N
  void resize(std::size_t n);
};

// Each field of Elements, Pairs and WallContacts listed once, for whatever resizes, copies,
// sends or checkpoints them whole (state_fields.hpp): a new field is one line in its struct and
// one in its list (tests/unit/test_state_fields.cpp checks that every field is in its list).
// A field's role says what those copies do with it:
enum class FieldRole : std::uint8_t {
  history,      // carried from step to step: checkpointed, copied, sent
  halo,         // history that the step changes and also reads of a halo element
                // (part.hpp): sent to the halo after every step
  halo_prev,    // its value at t - dt, which the step also reads of a halo element: the halo
                // keeps the one it received the step before, so it is sent only with a new halo
  result,       // the step's: written by every step before it reads it; copied and sent, not checkpointed
  ends,         // a pair's elements: numbered anew where the pair moves
};
template <class Member>
struct Field {
  Member member;  // the array: a pointer to member of its struct
  FieldRole role;
  bool moment_only = false;  // a bond moment's: held, copied and checkpointed only under
                             // model.rotation_constraint = "bond_moment" (Pairs::moments)
};
template <class Member>
Field(Member, FieldRole) -> Field<Member>;
template <class Member>
Field(Member, FieldRole, bool) -> Field<Member>;
constexpr bool kMomentOnly = true;
// The array type of a Field's member, and its values' type
template <class Member>
struct FieldArray;
template <class A, class S>
struct FieldArray<A S::*> {
  using type = A;
  using value_type = typename A::value_type;
};

// f(field) for each field of an element, in the checkpoint's order
template <class F>
constexpr void element_fields(F&& f) {
  f(Field{&Elements::u, FieldRole::halo});
  f(Field{&Elements::u_prev, FieldRole::halo_prev});
  f(Field{&Elements::v, FieldRole::history});
  f(Field{&Elements::phi, FieldRole::halo});
  f(Field{&Elements::phi_prev, FieldRole::halo_prev});
  f(Field{&Elements::omega, FieldRole::history});
  f(Field{&Elements::force, FieldRole::result});
  f(Field{&Elements::moment, FieldRole::result});
  f(Field{&Elements::wall_work, FieldRole::history});
  f(Field{&Elements::viscous, FieldRole::history});
  f(Field{&Elements::friction, FieldRole::history});
  f(Field{&Elements::released, FieldRole::history});
}
// ... of a pair
template <class F>
constexpr void pair_fields(F&& f) {
  f(Field{&Pairs::i, FieldRole::ends});
  f(Field{&Pairs::j, FieldRole::ends});
  f(Field{&Pairs::state, FieldRole::history});
  f(Field{&Pairs::cohesion, FieldRole::history});
  f(Field{&Pairs::fn, FieldRole::history});
  f(Field{&Pairs::fs, FieldRole::history});
  f(Field{&Pairs::bend, FieldRole::history, kMomentOnly});
  f(Field{&Pairs::twist, FieldRole::history, kMomentOnly});
  f(Field{&Pairs::bond_moment, FieldRole::result, kMomentOnly});
  f(Field{&Pairs::force, FieldRole::result});
}
// ... of an element's contact with one wall
template <class F>
constexpr void wall_contact_fields(F&& f) {
  f(Field{&WallContacts::fs, FieldRole::history});
  f(Field{&WallContacts::fn, FieldRole::history});
  f(Field{&WallContacts::f, FieldRole::history});
}

// The value a field of a new element or pair starts at: zero; a new pair is an unbonded contact
template <class T>
T blank() {
  if constexpr (std::is_same_v<T, Vec3>) return Vec3::Zero();
  else if constexpr (std::is_same_v<T, PairState>) return PairState::contact;
  else return T{};
}
template <class Member>
auto blank_value(const Field<Member>&) {
  return blank<typename FieldArray<Member>::value_type>();
}

}  // namespace rockdem
