// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/output_check.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace hullmap {
namespace {

// Creates and removes a file named `pattern` (ending in XXXXXX); the reason
// it cannot be created, or empty.
std::string tryCreating(std::string pattern) {
  const int fd = mkstemp(pattern.data());
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  ::unlink(pattern.c_str());
  return "";
}

}  // namespace

void checkNewFile(const std::string& path) {
  struct stat existing;
  if (lstat(path.c_str(), &existing) == 0) throw InputError(path + ": already exists");
  // The same temporary name writeFileAtomically uses beside the file.
  if (const std::string problem = tryCreating(path + ".tmp.XXXXXX"); !problem.empty()) {
    throw InputError(path + ": cannot be written: " + problem);
  }
}

void prepareOutputFolder(const std::string& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw InputError(folder + ": cannot be made: " + error.message());
  if (!std::filesystem::is_directory(folder, error)) throw InputError(folder + ": not a folder");
  if (const std::string problem = tryCreating(folder + "/.hullmap-write-test.XXXXXX"); !problem.empty()) {
    throw InputError(folder + ": cannot be written: " + problem);
  }
}

}  // namespace hullmap
