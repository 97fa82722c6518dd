// KDL's view of a URDF chain (kdl_parser on the same file), behind an interface of plain
// doubles. kdl_urdf_reference.cpp is the only translation unit of its test that includes KDL,
// and it is compiled for generic x86-64 like Debian's libkdl (see tools/bench/kdl_ik_runner.hpp
// for why Eigen types must not cross between the two builds).
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace helix::testing {

class KdlUrdfChain {
 public:
  // Throws std::runtime_error when kdl_parser refuses the file or has no such chain.
  KdlUrdfChain(const std::string& file, const std::string& base_link, const std::string& tip_link);
  ~KdlUrdfChain();
  KdlUrdfChain(const KdlUrdfChain&) = delete;
  KdlUrdfChain& operator=(const KdlUrdfChain&) = delete;

  std::size_t joint_count() const;
  std::vector<std::string> joint_names() const;  // moving joints, base to tip
  // Pose of the tip link in the base link's frame, row-major 4x4.
  std::array<double, 16> fk(std::span<const double> q) const;
  // KDL's Jacobian: base-frame axes, reference point at the tip's origin, rows [v; omega],
  // row-major 6 x joint_count().
  std::vector<double> jacobian(std::span<const double> q) const;

 private:
  struct Solvers;
  std::unique_ptr<Solvers> solvers_;
};

}  // namespace helix::testing
