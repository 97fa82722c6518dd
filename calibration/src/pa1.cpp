#include "helix/calibration/pa1.hpp"

#include <cmath>

namespace helix::calibration {
namespace {

ErrorContext frame_context(const std::string& path, const std::vector<int>& frame_lines, size_t k,
                           const std::string& what) {
  const int line = k < frame_lines.size() ? frame_lines[k] : 0;
  return {path, line, "frame " + std::to_string(k + 1) + " " + what};
}

void expect_count(const std::string& path, const char* field, Eigen::Index got, Eigen::Index want,
                  const std::string& body_path) {
  if (got != want) {
    throw InputError(path, 1, field,
                     "expected " + std::to_string(want) + " markers to match " + body_path + ", got " +
                         std::to_string(got));
  }
}

}  // namespace

Pa1Inputs read_pa1_inputs(const std::string& dir, const std::string& name) {
  Pa1Inputs in;
  const std::string base = (dir.empty() ? std::string(".") : dir) + "/" + name;
  in.calbody_path = base + "-calbody.txt";
  in.calreadings_path = base + "-calreadings.txt";
  in.empivot_path = base + "-empivot.txt";
  in.optpivot_path = base + "-optpivot.txt";
  in.calbody = read_calbody(in.calbody_path);
  in.calreadings = read_calreadings(in.calreadings_path);
  in.empivot = read_empivot(in.empivot_path);
  in.optpivot = read_optpivot(in.optpivot_path);
  const CalBody& b = in.calbody;
  expect_count(in.calreadings_path, "N_D", in.calreadings.D.front().cols(), b.d.cols(), in.calbody_path);
  expect_count(in.calreadings_path, "N_A", in.calreadings.A.front().cols(), b.a.cols(), in.calbody_path);
  expect_count(in.calreadings_path, "N_C", in.calreadings.C.front().cols(), b.c.cols(), in.calbody_path);
  expect_count(in.optpivot_path, "N_D", in.optpivot.D.front().cols(), b.d.cols(), in.calbody_path);
  return in;
}

std::vector<Points> expected_c(const CalBody& body, const CalReadings& readings, RegistrationMethod method,
                               const std::string& readings_path) {
  std::vector<Points> out;
  out.reserve(readings.D.size());
  for (size_t k = 0; k < readings.D.size(); ++k) {
    const Mat4 F_D = register_points(body.d, readings.D[k], method,
                                     frame_context(readings_path, readings.frame_lines, k, "D"))
                         .F;
    const Mat4 F_A = register_points(body.a, readings.A[k], method,
                                     frame_context(readings_path, readings.frame_lines, k, "A"))
                         .F;
    const Mat4 F = compose(inverse_transform(F_D), F_A);
    out.push_back((F.topLeftCorner<3, 3>() * body.c).colwise() + F.topRightCorner<3, 1>());
  }
  return out;
}

PivotResult em_pivot(const EmPivotReadings& readings, RegistrationMethod method,
                     const std::string& readings_path) {
  return pivot_from_markers(readings.G, method,
                            {readings_path, readings.frame_lines.empty() ? 0 : readings.frame_lines[0], "G"});
}

PivotResult optical_pivot(const CalBody& body, const OptPivotReadings& readings, RegistrationMethod method,
                          const std::string& readings_path) {
  std::vector<Points> H_em;
  H_em.reserve(readings.H.size());
  for (size_t k = 0; k < readings.H.size(); ++k) {
    const Mat4 F_D = register_points(body.d, readings.D[k], method,
                                     frame_context(readings_path, readings.frame_lines, k, "D"))
                         .F;
    const Mat4 F_D_inv = inverse_transform(F_D);
    H_em.push_back((F_D_inv.topLeftCorner<3, 3>() * readings.H[k]).colwise() +
                   F_D_inv.topRightCorner<3, 1>());
  }
  return pivot_from_markers(H_em, method,
                            {readings_path, readings.frame_lines.empty() ? 0 : readings.frame_lines[0], "H"});
}

Pa1Result run_pa1(const Pa1Inputs& inputs, const std::string& output_name, RegistrationMethod method) {
  Pa1Result r;
  r.em = em_pivot(inputs.empivot, method, inputs.empivot_path);
  r.optical = optical_pivot(inputs.calbody, inputs.optpivot, method, inputs.optpivot_path);
  r.output.name = output_name;
  r.output.em_post = r.em.b_post;
  r.output.optical_post = r.optical.b_post;
  r.output.C_expected = expected_c(inputs.calbody, inputs.calreadings, method, inputs.calreadings_path);
  return r;
}

Pa1Comparison compare_output1(const Output1& computed, const Output1& reference,
                              const std::string& reference_path) {
  if (computed.C_expected.size() != reference.C_expected.size()) {
    throw InputError(reference_path, 1, "N_frames",
                     "reference has " + std::to_string(reference.C_expected.size()) + " frames, computed " +
                         std::to_string(computed.C_expected.size()));
  }
  Pa1Comparison c{};
  double sum_sq = 0.0;
  Eigen::Index count = 0;
  for (size_t k = 0; k < computed.C_expected.size(); ++k) {
    const Points& got = computed.C_expected[k];
    const Points& ref = reference.C_expected[k];
    if (got.cols() != ref.cols()) {
      throw InputError(reference_path, 1, "N_C",
                       "reference has " + std::to_string(ref.cols()) + " points a frame, computed " +
                           std::to_string(got.cols()));
    }
    const Eigen::RowVectorXd sq = (got - ref).colwise().squaredNorm();
    sum_sq += sq.sum();
    count += sq.size();
    c.max_c = std::max(c.max_c, std::sqrt(sq.maxCoeff()));
  }
  c.rms_c = std::sqrt(sum_sq / static_cast<double>(count));
  c.em_post_rms = (computed.em_post - reference.em_post).norm() / std::sqrt(3.0);
  c.optical_post_rms = (computed.optical_post - reference.optical_post).norm() / std::sqrt(3.0);
  return c;
}

}  // namespace helix::calibration
