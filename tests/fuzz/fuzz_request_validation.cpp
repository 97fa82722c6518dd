// libFuzzer target: raw bytes decoded field by field into a runtime::MotionRequest (any kind,
// IK method, count, NaN or infinity the wire can carry; execute_trajectory's waypoints and blend tolerance), then the controller's validation for the
// Panda with the chapter 3 tool. It must return, with a NUL-terminated reason when it refuses.
#include <cstdint>
#include <cstring>

#include "controller/request_validation.hpp"
#include "helix/kinematics/reach.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "types/trajectory_payload.hpp"

namespace {

// Reads the next bytes of the input (zeros once it runs out).
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  template <typename T>
  T next() {
    unsigned char raw[sizeof(T)] = {};
    for (size_t i = 0; i < sizeof(T) && used_ < size_; ++i) raw[i] = data_[used_++];
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t used_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace helix;
  using namespace helix::runtime;
  static const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(HELIX_SOURCE_DIR "/config/panda.yaml"), "cylinder");
  static const double reach = reach_radius_m(model);
  Bytes in(data, size);
  MotionRequest r;
  r.id = in.next<uint32_t>();
  r.kind = static_cast<RequestKind>(in.next<uint8_t>());
  r.joint_count = in.next<uint8_t>();
  for (double& q : r.q_target) q = in.next<double>();
  r.speed_scale = in.next<double>();
  for (double& v : r.T_target) v = in.next<double>();
  r.ik_method = static_cast<IkMethod>(in.next<uint8_t>());
  for (double& p : r.p_goal) p = in.next<double>();
  r.keep_axis = (in.next<uint8_t>() & 1) != 0;
  r.wall_count = in.next<uint8_t>();
  for (Wall& w : r.walls) {
    for (double& n : w.normal) n = in.next<double>();
    for (double& p : w.point) p = in.next<double>();
  }
  const Vec3 tip(in.next<double>(), in.next<double>(), in.next<double>());
  // execute_trajectory's waypoints: any count (the payload holds 256; beyond it must be
  // refused, never read), joint count, flags and numbers; the first 4 points from the input.
  static TrajectoryPayload points;
  if (r.kind == RequestKind::kExecuteTrajectory && (in.next<uint8_t>() & 1) != 0) {
    points.point_count = in.next<uint16_t>();
    points.joint_count = in.next<uint8_t>();
    const uint8_t flags = in.next<uint8_t>();
    points.has_times = (flags & 1) != 0;
    points.has_velocities = (flags & 2) != 0;
    points.has_accelerations = (flags & 4) != 0;
    for (size_t k = 0; k < 4; ++k) {
      points.time_from_start_s[k] = in.next<double>();
      for (double& q : points.q[k]) q = in.next<double>();
      for (double& v : points.dq[k]) v = in.next<double>();
      for (double& a : points.ddq[k]) a = in.next<double>();
    }
    points.blend_tolerance_rad = in.next<double>();
    r.trajectory = &points;
  }
  Reason reason;
  std::memset(reason.data(), 'x', reason.size());
  if (!validate_request<7>(r, model.q_min_rad, model.q_max_rad, tip, reach, reason)) {
    if (std::memchr(reason.data(), '\0', reason.size()) == nullptr) __builtin_trap();  // unterminated reason
  }
  (void)to_string(r.kind);
  return 0;
}
