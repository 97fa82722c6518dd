// `helix calib pa1|register|pivot|handeye`: the offline calibration of the seed's chapter 2.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "helix/calibration/hand_eye.hpp"
#include "helix/calibration/pa1.hpp"
#include "helix/calibration/point_file.hpp"
#include "helix/io/atomic_file.hpp"

namespace helix::cli {
namespace {

using namespace helix::calibration;
namespace fs = std::filesystem;

struct CalibOptions {
  std::string method = "svd";
  // pa1
  std::string data, name, out;
  // register
  std::string from, to;
  // pivot
  std::string frames, markers;
  int per_frame = 0;
  // handeye
  std::string robot, camera;
  std::vector<int> configs;
};

// Values that print as zero print as "0", never "-0".
double printable(double v, double resolution) { return std::abs(v) < 0.5 * resolution ? 0.0 : v; }

void print_matrix(const Mat4& T) {
  for (int r = 0; r < 4; ++r) {
    std::printf("%.9f %.9f %.9f %.9f\n", printable(T(r, 0), 1e-9), printable(T(r, 1), 1e-9),
                printable(T(r, 2), 1e-9), printable(T(r, 3), 1e-9));
  }
}

void print_vec(const char* label, const Vec3& v) {
  std::printf("%s %.6f %.6f %.6f\n", label, printable(v.x(), 1e-6), printable(v.y(), 1e-6),
              printable(v.z(), 1e-6));
}

RegistrationMethod method_of(const CalibOptions& o) {
  return parse_registration_method(o.method, {"<command line>", 0, "--method"});
}

void run_pa1(const CalibOptions& o) {
  const RegistrationMethod method = method_of(o);
  const std::string out_path = o.out.empty() ? o.name + "-output1.txt" : o.out;
  const std::string reference_path = (fs::path(o.data) / (o.name + "-output1.txt")).string();
  // Everything is read and computed before the output is written, so bad input leaves no file.
  const Pa1Inputs inputs = read_pa1_inputs(o.data, o.name);
  const Pa1Result r = calibration::run_pa1(inputs, fs::path(out_path).filename().string(), method);
  const bool has_reference = fs::exists(reference_path);
  io::refuse_to_replace_inputs(out_path,
                               {inputs.calbody_path, inputs.calreadings_path, inputs.empivot_path,
                                inputs.optpivot_path, reference_path},
                               "--out");
  Output1 reference;
  if (has_reference) reference = read_output1(reference_path);
  write_output1(out_path, r.output);

  std::printf("wrote %s (%zu frames of %ld C_expected points, registration %s)\n", out_path.c_str(),
              r.output.C_expected.size(), static_cast<long>(r.output.C_expected.front().cols()),
              to_string(method));
  print_vec("EM pivot post (EM tracker, mm):          ", r.em.b_post);
  print_vec("EM pivot tip (probe, mm):                ", r.em.b_tip);
  std::printf("EM pivot residual RMS (mm):               %.6f\n", r.em.rms_residual);
  print_vec("optical pivot post (EM tracker, mm):     ", r.optical.b_post);
  print_vec("optical pivot tip (probe, mm):           ", r.optical.b_tip);
  std::printf("optical pivot residual RMS (mm):          %.6f\n", r.optical.rms_residual);
  if (has_reference) {
    const Pa1Comparison c = compare_output1(r.output, reference, reference_path);
    std::printf("compared with %s:\n", reference_path.c_str());
    std::printf("  RMS of C (mm)          %.4f   (max %.4f)\n", c.rms_c, c.max_c);
    std::printf("  RMS of EM post (mm)    %.4f\n", c.em_post_rms);
    std::printf("  RMS of optical post    %.4f\n", c.optical_post_rms);
  }
}

void run_register(const CalibOptions& o) {
  const RegistrationMethod method = method_of(o);
  const Points from = read_point_file(o.from);
  const Points to = read_point_file(o.to);
  const Registration r = register_points(from, to, method, {o.to, 0, "points"});
  print_matrix(r.F);
  std::printf("rms residual %.9g (%ld points, %s)\n", r.rms_residual, static_cast<long>(from.cols()),
              to_string(method));
}

void run_pivot(const CalibOptions& o) {
  if (o.frames.empty() == o.markers.empty()) {
    throw InputError("<command line>", 0, "--frames/--markers", "give exactly one of --frames or --markers");
  }
  PivotResult r;
  if (!o.frames.empty()) {
    r = pivot_calibration(read_pose_file(o.frames), {o.frames, 0, "frames"});
  } else {
    if (o.per_frame <= 0)
      throw InputError("<command line>", 0, "--per-frame", "--markers needs --per-frame N");
    r = pivot_from_markers(read_marker_frames(o.markers, o.per_frame), method_of(o),
                           {o.markers, 0, "markers"});
  }
  print_vec("b_tip", r.b_tip);
  print_vec("b_post", r.b_post);
  std::printf("rms residual %.9g\n", r.rms_residual);
}

void run_handeye(const CalibOptions& o) {
  std::vector<Mat4> E = read_pose_file(o.robot);
  std::vector<Mat4> S = read_pose_file(o.camera);
  if (E.size() != S.size()) {
    throw InputError(
        o.camera, 0, "pose",
        "has " + std::to_string(S.size()) + " poses, " + o.robot + " has " + std::to_string(E.size()));
  }
  if (!o.configs.empty()) {
    E = select_poses(E, o.configs, {"<command line>", 0, "--configs"});
    S = select_poses(S, o.configs, {"<command line>", 0, "--configs"});
  }
  const HandEyeResult r = solve_hand_eye(robot_motions(E), camera_motions(S), {o.robot, 0, "motions"});
  print_matrix(r.X);
  std::printf("rotation residual RMS %.6g rad\n", r.rotation_rms_rad);
  std::printf("translation residual RMS %.6g (units of the pose files)\n", r.translation_rms);
  std::printf("motions %d\n", r.motions);
}

void add_method(CLI::App& sub, CalibOptions& o) {
  sub.add_option("--method", o.method,
                 "point registration: svd (Arun), quaternion (Horn, M_i), eigen (G matrix)")
      ->check(CLI::IsMember({"svd", "quaternion", "eigen"}))
      ->capture_default_str();
}

}  // namespace

void register_calib_command(CLI::App& app) {
  CLI::App* calib =
      app.add_subcommand("calib", "calibration: point registration, pivot, PA1 tracker data, hand-eye");
  calib->require_subcommand(1);
  auto o = std::make_shared<CalibOptions>();

  CLI::App* pa1 = calib->add_subcommand(
      "pa1",
      "PA1 distortion and pivot calibration: reads DIR/NAME-{calbody,calreadings,empivot,optpivot}.txt, "
      "writes\n"
      "NAME-output1.txt (N_C, N_frames, NAME; EM post; optical post in EM coordinates; C_expected), and\n"
      "compares with DIR/NAME-output1.txt when it exists (RMS of C, |post - post_ref|/sqrt(3))");
  pa1->add_option("--data", o->data, "directory holding the PA1 files")->required();
  pa1->add_option("--name", o->name, "data set name, e.g. pa1-debug-a")->required();
  pa1->add_option("--out", o->out, "output file (default: ./NAME-output1.txt); written atomically, never over a symbolic link or an input file, an existing file keeps its permissions");
  add_method(*pa1, *o);
  pa1->callback([o] { run_pa1(*o); });

  CLI::App* reg = calib->add_subcommand(
      "register",
      "rigid registration F with to ~= F from; files hold one point 'x y z' a line (spaces or commas,\n"
      "'#' comments), corresponding by line order. Prints F as 4 rows, then the RMS residual");
  reg->add_option("--from", o->from, "source points file")->required();
  reg->add_option("--to", o->to, "target points file")->required();
  add_method(*reg, *o);
  reg->callback([o] { run_register(*o); });

  CLI::App* pivot = calib->add_subcommand(
      "pivot",
      "pivot calibration: R_k b_tip + p_k = b_post in least squares. --frames F: one tool pose a line\n"
      "'qw qx qy qz tx ty tz'; or --markers F --per-frame N: marker points 'x y z', N consecutive lines a\n"
      "frame (the first frame about its centroid defines the tool). Prints b_tip, b_post, RMS residual");
  pivot->add_option("--frames", o->frames, "tool poses file");
  pivot->add_option("--markers", o->markers, "marker points file");
  pivot->add_option("--per-frame", o->per_frame, "markers per frame (with --markers)");
  add_method(*pivot, *o);
  pivot->callback([o] { run_pivot(*o); });

  CLI::App* handeye = calib->add_subcommand(
      "handeye",
      "hand-eye AX = XB: pose files 'qw qx qy qz tx ty tz' a line (quaternions normalised, '#' comments);\n"
      "A_k = E_k^-1 E_(k+1) (robot), B_k = S_k S_(k+1)^-1 (camera). Prints X as 4 rows, then residuals");
  handeye->add_option("--robot", o->robot, "robot end-effector poses E_i")->required();
  handeye->add_option("--camera", o->camera, "camera (target) poses S_i")->required();
  handeye
      ->add_option("--configs", o->configs,
                   "use only these configurations, one-based, in this order (e.g. 6,8,5,1,10)")
      ->delimiter(',');
  handeye->callback([o] { run_handeye(*o); });
}

}  // namespace helix::cli
