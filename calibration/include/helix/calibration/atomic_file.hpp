// Whole-file writes that either complete or leave nothing behind.
#pragma once

#include <string>

namespace helix::calibration {

// Who may read the file once written: kShared gives the usual 0666 less the umask; kOwnerOnly
// gives 0600 (private keys), which the file also has while it is being written.
enum class FileAccess { kShared, kOwnerOnly };

// Writes content to "path.tmp-XXXXXX" in the same directory, flushes it, and renames it over
// path. On any failure the temporary file is removed and InputError(path) is thrown.
void write_file_atomically(const std::string& path, const std::string& content,
                           FileAccess access = FileAccess::kShared);

}  // namespace helix::calibration
