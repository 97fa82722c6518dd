// KDL's position IK solvers (ChainIkSolverPos_NR_JL, ChainIkSolverPos_LMA) behind an interface
// of plain doubles, for bench_ik. kdl_ik_runner.cpp is the only bench_ik translation unit that
// sees KDL, and it is compiled for generic x86-64 like Debian's libkdl; the rest of bench_ik
// (helix's solvers and the timing loop) is compiled native. Eigen and KDL types never cross
// this header: their inline code (heap alignment among it) differs between the two builds.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace helix::bench {

// A homogeneous transform, row-major: T(r, c) = pose[4 * r + c].
using RowMajorPose = std::array<double, 16>;

struct KdlIkSettings {
  // The z chain (see z_chain_frames.hpp): frames[0] is the fixed base segment, frames[i] the
  // tip of the RotZ joint i (i = 1..n).
  std::vector<RowMajorPose> z_chain_frames;
  std::vector<double> q_min_rad;
  std::vector<double> q_max_rad;
  // Every solve starts here.
  std::vector<double> q_init_rad;
  unsigned nr_jl_max_iterations = 300;
  double nr_jl_eps = 1e-5;
  int lma_max_iterations = 500;
  double lma_eps = 1e-5;
};

class KdlIkRunner {
 public:
  explicit KdlIkRunner(const KdlIkSettings& settings);
  ~KdlIkRunner();
  KdlIkRunner(const KdlIkRunner&) = delete;
  KdlIkRunner& operator=(const KdlIkRunner&) = delete;

  std::size_t joint_count() const;
  // KDL's forward kinematics of the chain (to check it reproduces helix's).
  RowMajorPose fk(std::span<const double> q_rad) const;
  // One solve from q_init_rad; q_out_rad receives KDL's answer (joint_count() values) whatever
  // its status. Returns KDL's status code. Allocation-free.
  int solve_nr_jl(const RowMajorPose& T_sd, std::span<double> q_out_rad);
  int solve_lma(const RowMajorPose& T_sd, std::span<double> q_out_rad);

 private:
  struct Solvers;
  std::unique_ptr<Solvers> solvers_;
};

}  // namespace helix::bench
