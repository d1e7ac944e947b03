/// @file rockdem.hpp
/// @brief The public API of rockdem: read a case, make a simulation, step it, observe it, and
/// run a case into a run folder.
///
/// This header is the library's interface for programs built on it. It needs nothing but the
/// C++17 standard library (the simulation's state lives behind SimulationHandle). The other
/// headers under rockdem/ (kernel/, laws/, io/, analysis/) are the library's internals: the
/// state arrays, the SIMD lanes, the step phases, the halo exchange and the step kernels,
/// installed for the tests and for research on the method itself, and free to change.
///
/// @code
/// #include <rockdem/rockdem.hpp>
/// rockdem::CaseConfig c = rockdem::read_case("cases/case_a.toml", {"walls.friction=0"});
/// rockdem::SimulationHandle sim(c, 2);          // 2 OpenMP threads
/// sim.advance(1000);
/// rockdem::Reading r = sim.observe();           // r.stress_pa, r.force_top_n, ...
/// rockdem::RunSummary s = rockdem::run_into_folder(c, "runs/a_mu0", 2);
/// @endcode
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rockdem/io/case_file.hpp"

namespace rockdem {

struct Simulation;

/// @brief Reads and validates a case file (TOML).
/// @param path the case file
/// @param overrides "section.key=value" items applied before validation, as `rockdem run
///        --set` applies them (a word key may take a bare word: "model.rotation_slip=unbonded_only")
/// @return the validated case
/// @throws CaseError naming the file, line and key (or the override) of the first problem
CaseConfig read_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// @brief The case as TOML text that read_case() reads back to the same case.
/// @param c a case
/// @return the text of a case file
std::string case_text(const CaseConfig& c);

/// @brief The largest stable time step of the case's sample (the damped stability bound), s.
/// @param c a case
/// @return the bound, s
double time_step_bound(const CaseConfig& c);

/// @brief One observation of a simulation: the row of stress_strain.csv that matters most.
struct Reading {
  long step = 0;                  ///< steps done
  double time_s = 0.0;            ///< simulated time, s
  double strain = 0.0;            ///< strain of the case's strain definition (model.strain_definition)
  double stress_pa = 0.0;         ///< top wall's stress over the case's area (model.stress_area), Pa
  double force_top_n = 0.0;       ///< compressive force of the top wall, N
  double force_bottom_n = 0.0;    ///< compressive force of the bottom wall, N
  long intact_bonds = 0;          ///< bonds not yet broken
  long contacts = 0;              ///< unbonded pairs in contact now
  double kinetic_j = 0.0;         ///< kinetic energy, translation and rotation, J
  double elastic_j = 0.0;         ///< elastic energy stored in bonds and contacts, J
  double wall_work_j = 0.0;       ///< work the walls did on the sample since t = 0, J
};

/// @brief A live simulation of a case's sample, stepped by the caller.
///
/// The results do not depend on the number of threads. A handle is moved, not copied.
class SimulationHandle {
 public:
  /// @brief The case's sample at t = 0.
  /// @param c a validated case (read_case())
  /// @param threads OpenMP threads for advance(), 1 to 1024
  /// @param allow_unstable accept a time step above time_step_bound()
  /// @throws CaseError for a time step above the bound (unless allowed) or a sample too large
  ///         for this machine's memory
  explicit SimulationHandle(const CaseConfig& c, int threads = 1, bool allow_unstable = false);
  ~SimulationHandle();
  /// @brief Moves a simulation.
  SimulationHandle(SimulationHandle&&) noexcept;
  /// @brief Moves a simulation.
  /// @return this handle
  SimulationHandle& operator=(SimulationHandle&&) noexcept;

  /// @brief Advances the simulation.
  /// @param steps time steps to make
  /// @throws std::runtime_error naming step, element and quantity when a value becomes
  ///         non-finite (the state is then that of the failed step)
  void advance(long steps = 1);
  /// @brief The state now as a Reading.
  /// @return the observation
  Reading observe() const;
  /// @brief Steps done since t = 0.
  /// @return the step
  long step() const;
  /// @brief The number of elements.
  /// @return the count
  std::size_t elements() const;
  /// @brief The element centres now: elements() rows of x, y, z, m, contiguous.
  /// @return a pointer valid until the next advance() or the handle's end
  const double* positions() const;
  /// @brief Writes the state in the checkpoint format of run folders (the case's fingerprint
  ///        and a digest of the content), for load().
  /// @param path the file to write
  void save(const std::string& path) const;
  /// @brief A simulation save() wrote.
  /// @param path the file save() wrote
  /// @param c the case it was made of
  /// @param threads OpenMP threads for advance()
  /// @return the simulation as it was saved
  /// @throws std::runtime_error for a file damaged, cut short or of another case
  static SimulationHandle load(const std::string& path, const CaseConfig& c, int threads = 1);
  /// @brief The internal state, for research on the method itself (rockdem/model/simulation.hpp).
  /// @return the simulation behind the handle
  const Simulation& internals() const;

 private:
  std::unique_ptr<Simulation> s_;
  int threads_ = 1;
};

/// @brief The end of a run: its status and the headline numbers of summary.json.
struct RunSummary {
  std::string status;             ///< "completed", "interrupted" or "failed"
  std::string message;            ///< what went wrong, naming step, element and quantity; else ""
  long steps = 0;                 ///< steps done
  long bonds_initial = 0;         ///< bonds at t = 0
  long bonds_broken = 0;          ///< bonds broken at the end
  double youngs_modulus_pa = 0.0; ///< Young's modulus, Pa (summary.json, youngs_modulus_pa)
  double peak_stress_pa = 0.0;    ///< peak stress, Pa
  double strain_at_peak = 0.0;    ///< strain at the peak
  double strain_at_drop = -1.0;   ///< strain of the stress drop; negative when there was none
  double wall_seconds = 0.0;      ///< wall-clock duration, s
};

/// @brief A run folder that a run may not write (one holding files rockdem did not write, a
///        file, a folder in use); nothing was changed.
struct FolderRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// @brief Runs a case into a run folder as `rockdem run CASE --out DIR` does: the same files,
///        the same bytes, the same checks of the folder.
/// @param c a validated case
/// @param out_dir the run folder, made when absent
/// @param threads OpenMP threads, 1 to 1024 (the results do not depend on it)
/// @param force replace an earlier run folder (one rockdem wrote, holding only a run's files)
/// @return the run's status and headline numbers (summary.json has them all)
/// @throws CaseError for a time step above the bound; FolderRefused for a folder the run
///         may not write; std::runtime_error on an I/O error, naming the file
RunSummary run_into_folder(const CaseConfig& c, const std::string& out_dir, int threads = 1, bool force = false);

}  // namespace rockdem
