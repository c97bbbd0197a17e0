// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

namespace hullmap {

// What to do when the file to write exists already.
enum class ExistingFile { kReplace, kKeep };

// Writes `content` to `path` so that a reader never sees half a file: the
// bytes go to a temporary file beside it, which is flushed and then renamed
// over `path` (or, with kKeep, linked to it, which fails if `path` exists:
// no check-then-write race). On any failure the temporary file is removed
// and whatever was at `path` stays as it was. A problem with the path
// (missing folder, no permission, exists with kKeep) is an InputError naming
// it; a failing device (disk full, I/O error) a RuntimeFailure.
void writeFileAtomically(const std::string& path, const std::string& content,
                         ExistingFile existing = ExistingFile::kReplace);

// The end of writeFileAtomically for a file written whole elsewhere (too
// large to hold, or streamed): `temporary`, beside `path` on the same file
// system, gets the permissions writeFileAtomically would give, is flushed,
// and is linked (kKeep) or renamed to `path`. `temporary` is gone afterwards
// in every case; errors as writeFileAtomically's.
void publishFileAtomically(const std::string& temporary, const std::string& path, ExistingFile existing);

// The whole content of a file; InputError naming the file if it cannot be read.
std::string readFile(const std::string& path);

}  // namespace hullmap
