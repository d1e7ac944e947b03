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
  // the bond moment on i from j (model.rotation_constraint = "bond_moment"; zero otherwise and
  // for every pair but an intact bond): bending, N m (history, in the tangent plane), and
  // twisting about n, N m; and this step's total moment on i (elastic + damper; j gets minus it)
  Array<Vec3> bend;
  Array<double> twist;
  Array<Vec3> bond_moment;
  std::vector<PairForce> force;   // this step's results of the pair law, gathered onto elements
  std::size_t bonds_initial = 0;

  std::size_t size() const { return i.size(); }
  void resize(std::size_t n);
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

}  // namespace rockdem
