// Plain point files for `helix calib register|pivot`: one point "x y z" a line (whitespace or
// commas), '#' starts a comment, blank lines skipped.
#pragma once

#include <string>
#include <vector>

#include "helix/calibration/registration.hpp"

namespace helix::calibration {

// InputError(path, line) on a line without exactly 3 finite numbers, or an empty file.
Points read_point_file(const std::string& path);

// The points of a marker file split into frames of `per_frame` points each, in file order;
// InputError when the point count is not a multiple of per_frame.
std::vector<Points> read_marker_frames(const std::string& path, int per_frame);

}  // namespace helix::calibration
