// libFuzzer target: the pose files of `calib handeye|pivot --frames` and the point files of
// `calib register|pivot --markers`, then what the tools compute from them (registration, pivot).
// The first byte picks the reader (and the markers per frame), the rest is the file.
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "helix/calibration/hand_eye.hpp"
#include "helix/calibration/pivot.hpp"
#include "helix/calibration/point_file.hpp"
#include "helix/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace helix::calibration;
  if (size == 0) return 0;
  const std::string path = helix::fuzz::write_input("points.txt", data + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0: (void)pivot_calibration(read_pose_file(path)); break;
      case 1: {
        const Points p = read_point_file(path);
        (void)register_points(p, p.rowwise().reverse(), static_cast<RegistrationMethod>(data[0] / 4 % 3));
        break;
      }
      case 2: (void)pivot_from_markers(read_marker_frames(path, 3 + data[0] / 4 % 4)); break;
      case 3: {
        const std::vector<helix::Mat4> E = read_pose_file(path);
        (void)solve_hand_eye(robot_motions(E), camera_motions(E));
        break;
      }
    }
  } catch (const helix::InputError&) {
  }
  return 0;
}
