// run_folder.hpp: what a run folder is, so that rockdem replaces only what it wrote.
//
// A run folder holds case.toml whose first line begins "# as run by rockdem" (a run writes it
// before any other file) and nothing but the files a run writes: case.toml, summary.json,
// stress_strain.csv, breaks.csv, checkpoint.bin, centres.csv (a sample of given centres, made
// in Python), snapshots.pvd, elements_NNNN.vtu,
// cracks_NNNN.vtu, pairs_NNNN.csv, each possibly as its ".part" temporary. `run --force`
// replaces such a folder file by file; any other folder, or a file, is refused.
#pragma once
#include <optional>
#include <string>

namespace rockdem {

bool is_run_file(const std::string& name);

// Why `dir` cannot take a new run, "" when it can: it does not exist, is empty, or is a run
// folder (with `force`).
std::string why_not_usable(const std::string& dir, bool force);

// Removes a run's files from `dir`, a folder why_not_usable() accepted; throws on I/O errors.
void clear_run_folder(const std::string& dir);

// An advisory lock (flock) on a run folder for the life of a command that writes it, so that
// a second run, --force or --resume on a folder in use is refused instead of mixing files.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);  // try once; held() says whether it was taken
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  bool held() const { return fd_ >= 0; }
 private:
  int fd_ = -1;
};

// Takes `dir` for a command that writes a run into it, as the last check before the run:
// why_not_usable() unless resuming, created when new (and removed again if it cannot be
// written), `lock` taken, and for a new run an earlier run's files cleared. Returns "" with
// `lock` held, or why the folder was refused: then nothing was changed.
std::string take_run_folder(const std::string& dir, bool force, bool resume,
                            std::optional<FolderLock>& lock);

}  // namespace rockdem
