// Reading input files with every problem named: which file, and why in words ("no such file",
// "is a directory, not a file", "cannot open: Permission denied"), never a stream library's
// "basic_filebuf::underflow".
#pragma once

#include <cstddef>
#include <string>

namespace helix::io {

// Why `path` cannot be opened for reading as a file; "" when it can.
std::string unreadable_reason(const std::string& path);

// Throws InputError(path, 0, field, reason) unless `path` can be opened for reading as a file.
void require_readable_file(const std::string& path, const std::string& field = "");

// The whole file. Throws InputError(path) when it cannot be read, and when it holds more than
// max_bytes: checked before anything is parsed, so an oversized file costs no memory.
// `what` names the kind of file in that message ("a robot model").
std::string read_text_file(const std::string& path, size_t max_bytes, const std::string& what);

}  // namespace helix::io
