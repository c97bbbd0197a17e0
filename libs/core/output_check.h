// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

namespace hullmap {

// Checks made before any work, so that a run that cannot write its results
// fails at once (not after hours of computing) and leaves nothing behind.
// Each tries what the write will do: it creates a temporary file where the
// output will be written (core/atomic_file.h writes beside the target and
// renames) and removes it again, which also finds a read-only file system
// or a full inode table, where permission bits alone would not tell.

// `path` does not exist yet, and its folder exists and takes new files.
// InputError naming the path and the problem otherwise.
void checkNewFile(const std::string& path);

// `folder` exists (it is made if missing, with its parents) and takes new
// files. InputError naming the folder and the problem otherwise.
void prepareOutputFolder(const std::string& folder);

}  // namespace hullmap
