// output.hpp: files of a run folder. Every file is written under a temporary name and
// renamed into place when complete, so no reader ever sees a half-written file.
#pragma once
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "rockdem/model/simulation.hpp"

namespace rockdem {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  // Continue a file a checkpoint left at `keep_bytes` (its temporary, or the committed file
  // when an interrupted run had closed it), dropping whatever was written after.
  AtomicFile(std::string path, std::uint64_t keep_bytes);
  ~AtomicFile();  // an uncommitted file is removed, unless leave_partial() was called
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ostream& stream() { return out_; }
  const std::string& temp_path() const { return tmp_; }
  void commit();  // flush, close, rename into place; throws on any I/O error
  // Close and keep the temporary as it is, for a later run to continue from a checkpoint.
  void leave_partial();
  // The file the second constructor would continue: the temporary when there is one.
  static std::string continued_from(const std::string& path);
 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool done_ = false;
};

std::string format_double(double x);  // shortest text that reads back to the same double

// The model options every output records (provenance lines, summary.json's options), in one
// order: f(key, value), the value a word (const char*) or a number (double)
template <class F>
void model_options(const CaseConfig& c, F&& f) {
  f("rotation_slip", to_string(c.model.rotation_slip));
  f("rotation_constraint", to_string(c.model.rotation_constraint));
  f("strain_definition", to_string(c.model.strain_definition));
  f("stress_area", to_string(c.model.stress_area));
  f("wall_stiffness_factor", c.walls.stiffness_factor);
  f("wall_friction", c.walls.mu);
  f("integrator", "leapfrog");
}

// One line "key=value; ..." naming the version, case, seed and every model option.
std::string provenance_line(const CaseConfig& cfg);

struct SnapshotRecord {
  double time, strain;
  std::string elements_file, cracks_file;
};

// elements_NNNN.vtu (points with per-element data), cracks_NNNN.vtu (broken bonds as lines),
// pairs_NNNN.csv (fn and |fs| of every interacting pair). The VTU files are written here as
// ASCII VTK XML: a format of a few tags, whose exact bytes the tests compare across threads
// and restarts, does not need Debian's VTK (a large dependency) in the library.
SnapshotRecord write_snapshot(const std::string& dir, int index, const Simulation& sim,
                              const std::vector<long>& break_step);
void write_pvd(const std::string& dir, const std::vector<SnapshotRecord>& snaps,
               const CaseConfig& cfg);

}  // namespace rockdem
