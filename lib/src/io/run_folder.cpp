#include "rockdem/io/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <vector>

namespace rockdem {

namespace fs = std::filesystem;

bool is_run_file(const std::string& name) {
  static const std::regex names(
      "(case\\.toml|summary\\.json|stress_strain\\.csv|breaks\\.csv|checkpoint\\.bin|centres\\.csv|"
      "snapshots\\.pvd|(elements|cracks)_[0-9]{4,}\\.vtu|pairs_[0-9]{4,}\\.csv)(\\.part)?");
  return std::regex_match(name, names);
}

namespace {
bool written_by_rockdem(const fs::path& case_toml) {
  std::ifstream in(case_toml);
  std::string first;
  return std::getline(in, first) && first.rfind("# as run by rockdem ", 0) == 0;
}
}  // namespace

std::string why_not_usable(const std::string& dir, bool force) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return "";
  if (!fs::is_directory(fs::status(dir, ec)))
    return dir + ": is a file, not a run folder; choose another --out";
  if (fs::is_empty(dir, ec)) return ec ? dir + ": cannot read the folder (" + ec.message() + ")" : "";
  if (!force) return dir + ": run folder exists and is not empty (use --force to replace it)";
  if (!written_by_rockdem(fs::path(dir) / "case.toml"))
    return dir + ": not a rockdem run folder (no case.toml written by rockdem); --force replaces "
                 "only run folders: remove it yourself or choose another --out";
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!is_run_file(name) || entry.is_symlink() || !entry.is_regular_file())
      return dir + ": holds " + name + ", which rockdem did not write; --force replaces only a " +
             "run's own files: move it, or choose another --out";
  }
  return ec ? dir + ": cannot read the folder (" + ec.message() + ")" : "";
}

void clear_run_folder(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (is_run_file(entry.path().filename().string())) files.push_back(entry.path());
  // case.toml last: a folder whose clearing fails half-way is still recognised as a run's
  std::stable_partition(files.begin(), files.end(), [](const fs::path& f) { return f.filename() != "case.toml"; });
  for (const fs::path& f : files) {
    std::error_code ec;
    fs::remove(f, ec);
    if (ec) throw std::runtime_error(f.string() + ": cannot remove (" + ec.message() + ")");
  }
}

FolderLock::FolderLock(const std::string& dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
  }
}
FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

std::string take_run_folder(const std::string& dir, bool force, bool resume,
                            std::optional<FolderLock>& lock) {
  if (!resume)
    if (const std::string why = why_not_usable(dir, force); !why.empty()) return why;
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  if (!existed) fs::create_directories(dir, ec);
  if (ec || ::access(dir.c_str(), W_OK) != 0) {
    if (!existed) fs::remove(dir, ec);  // the empty folder this command made, if any
    return dir + ": cannot create or write the run folder";
  }
  lock.emplace(dir);
  if (!lock->held()) return dir + ": in use by another rockdem command (a run still running?)";
  if (existed && !resume) clear_run_folder(dir);
  return "";
}

}  // namespace rockdem
