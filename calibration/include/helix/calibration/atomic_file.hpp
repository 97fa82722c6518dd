// Whole-file writes that either complete or leave nothing behind.
#pragma once

#include <string>

namespace helix::calibration {

// Writes content to "path.tmp-XXXXXX" in the same directory, flushes it, and renames it over
// path. On any failure the temporary file is removed and InputError(path) is thrown.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace helix::calibration
