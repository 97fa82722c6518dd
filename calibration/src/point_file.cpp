#include "helix/calibration/point_file.hpp"

#include "helix/calibration/text_lines.hpp"

namespace helix::calibration {

Points read_point_file(const std::string& path) {
  const std::vector<NumberRow> rows = read_number_rows(path, 3, "point", "x y z");
  Points P(3, static_cast<Eigen::Index>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    P.col(static_cast<Eigen::Index>(i)) = Vec3(rows[i].values[0], rows[i].values[1], rows[i].values[2]);
  }
  return P;
}

std::vector<Points> read_marker_frames(const std::string& path, int per_frame) {
  if (per_frame < 3)
    throw InputError(path, 0, "per-frame",
                     "a frame needs at least 3 markers, got " + std::to_string(per_frame));
  const Points all = read_point_file(path);
  if (all.cols() % per_frame != 0) {
    throw InputError(
        path, 0, "per-frame",
        std::to_string(all.cols()) + " points do not split into frames of " + std::to_string(per_frame));
  }
  std::vector<Points> frames;
  for (Eigen::Index k = 0; k < all.cols() / per_frame; ++k)
    frames.push_back(all.middleCols(k * per_frame, per_frame));
  return frames;
}

}  // namespace helix::calibration
