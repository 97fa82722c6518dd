// The PA1 pipeline of the seed's 2.1.3: distortion calibration (Algorithm 2) and EM / optical
// pivot calibration (Algorithm 3) on the PA1 files, and the seed's comparison metrics.
#pragma once

#include <string>
#include <vector>

#include "helix/calibration/pa1_files.hpp"
#include "helix/calibration/pivot.hpp"

namespace helix::calibration {

struct Pa1Inputs {
  std::string calbody_path, calreadings_path, empivot_path, optpivot_path;
  CalBody calbody;
  CalReadings calreadings;
  EmPivotReadings empivot;
  OptPivotReadings optpivot;
};

// Reads DIR/NAME-{calbody,calreadings,empivot,optpivot}.txt and checks that their marker
// counts agree with each other (calreadings and optpivot against calbody).
Pa1Inputs read_pa1_inputs(const std::string& dir, const std::string& name);

// Algorithm 2: C_expected_i = F_D^-1 F_A c_i per frame, F_D registered d -> D, F_A a -> A.
std::vector<Points> expected_c(const CalBody& body, const CalReadings& readings,
                               RegistrationMethod method = RegistrationMethod::kSvd,
                               const std::string& readings_path = "");

// Algorithm 3 on the EM markers G.
PivotResult em_pivot(const EmPivotReadings& readings, RegistrationMethod method = RegistrationMethod::kSvd,
                     const std::string& readings_path = "");

// Algorithm 3 on the optical markers H mapped into EM coordinates with F_D^-1 of the same
// frame (F_D registered calbody d -> optpivot D): b_post is in EM tracker coordinates.
PivotResult optical_pivot(const CalBody& body, const OptPivotReadings& readings,
                          RegistrationMethod method = RegistrationMethod::kSvd,
                          const std::string& readings_path = "");

struct Pa1Result {
  Output1 output;
  PivotResult em;
  PivotResult optical;
};

// The whole pipeline; output.name is output_name (the NAME-output1.txt file name).
Pa1Result run_pa1(const Pa1Inputs& inputs, const std::string& output_name,
                  RegistrationMethod method = RegistrationMethod::kSvd);

// The seed's metrics against a reference output1.
struct Pa1Comparison {
  double rms_c;             // sqrt(mean over frames and points of |C - C_ref|^2), mm
  double max_c;             // largest |C - C_ref|, mm
  double em_post_rms;       // |em_post - em_post_ref| / sqrt(3), mm
  double optical_post_rms;  // |optical_post - optical_post_ref| / sqrt(3), mm
};

// Throws InputError(reference_path) when the frame or point counts differ.
Pa1Comparison compare_output1(const Output1& computed, const Output1& reference,
                              const std::string& reference_path = "");

}  // namespace helix::calibration
