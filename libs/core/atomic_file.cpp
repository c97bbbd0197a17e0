// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace hullmap {
namespace {

// The user can fix these by choosing another path; the others are the device's.
bool isPathProblem(int error) {
  return error == EACCES || error == EPERM || error == ENOENT || error == ENOTDIR ||
         error == EROFS || error == EISDIR || error == EEXIST || error == ENAMETOOLONG ||
         error == ELOOP;
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  const std::string message = path + ": " + what + ": " + std::strerror(error);
  if (isPathProblem(error)) throw InputError(message);
  throw RuntimeFailure(message);
}

std::string folderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// New files get the permissions the user's umask allows; a replaced file keeps its own.
mode_t permissionsFor(const std::string& path) {
  struct stat existing;
  if (stat(path.c_str(), &existing) == 0) return existing.st_mode & 07777;
  const mode_t mask = umask(0);
  umask(mask);
  return 0666 & ~mask;
}

// Moves a finished temporary file to `path` (a link that fails if `path`
// exists, for kKeep), removing the temporary in every case, and flushes
// the folder's new entry.
void linkOrRename(const std::string& temporary, const std::string& path, ExistingFile existing) {
  if (existing == ExistingFile::kKeep) {
    const bool linked = ::link(temporary.c_str(), path.c_str()) == 0;
    const int error = errno;
    std::remove(temporary.c_str());
    if (!linked) {
      if (error == EEXIST) throw InputError(path + ": already exists");
      fail(path, "cannot create", error);
    }
  } else if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    fail(path, "cannot replace", error);
  }
  // Make the new directory entry itself survive a crash.
  const int folder = ::open(folderOf(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (folder >= 0) {
    ::fsync(folder);
    ::close(folder);
  }
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content,
                         ExistingFile existing) {
  std::string temporary = path + ".tmp.XXXXXX";
  const int fd = mkstemp(temporary.data());
  if (fd < 0) fail(path, "cannot write", errno);
  auto abandon = [&](const char* what) {
    const int error = errno;
    ::close(fd);
    std::remove(temporary.c_str());
    fail(path, what, error);
  };
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      abandon("cannot write");
    }
    data += written;
    left -= static_cast<size_t>(written);
  }
  if (::fchmod(fd, permissionsFor(path)) != 0) abandon("cannot set permissions");
  if (::fsync(fd) != 0) abandon("cannot flush");
  if (::close(fd) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    fail(path, "cannot write", error);
  }
  linkOrRename(temporary, path, existing);
}

void publishFileAtomically(const std::string& temporary, const std::string& path, ExistingFile existing) {
  const int fd = ::open(temporary.c_str(), O_RDONLY);
  if (fd < 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    fail(path, "cannot write", error);
  }
  const bool settled = ::fchmod(fd, permissionsFor(path)) == 0 && ::fsync(fd) == 0;
  const int error = errno;
  ::close(fd);
  if (!settled) {
    std::remove(temporary.c_str());
    fail(path, "cannot flush", error);
  }
  linkOrRename(temporary, path, existing);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read");
  return content.str();
}

}  // namespace hullmap
