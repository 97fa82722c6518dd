// Manipulability measures of a Jacobian (seed 1.2 g, Table 1.1), for the full 6xN matrix and
// its angular (rows 0-2) and linear (rows 3-5) blocks:
//   isotropy          = sigma_max / sigma_min       (sqrt of the condition number)
//   condition number  = lambda_max / lambda_min of J J^T
//   volume            = sqrt(det(J J^T))
// At a singularity (sigma_min below the rank tolerance) isotropy and condition number are
// +infinity, never NaN. Real-time safe: fixed-size eigen-solvers only.
#pragma once

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "helix/kinematics/arm_model.hpp"

namespace helix {

// Relative tolerance: a singular value below kRankTolerance * sigma_max counts as zero. The
// Panda at q = 0 has sigma_min / sigma_max ~ 1e-17; near-singular poses of the seed (condition
// number 1.6e3) stay far above it.
inline constexpr double kRankTolerance = 1e-9;

template <int Rows>
struct Ellipsoid {
  double isotropy = 0.0;
  double condition_number = 0.0;
  double volume = 0.0;
  bool singular = false;
  Eigen::Matrix<double, Rows, 1> semi_axis_lengths;  // sqrt(eigenvalues of J J^T), ascending
  Eigen::Matrix<double, Rows, Rows> axes;            // columns: unit principal directions
};

struct Manipulability {
  Ellipsoid<6> full;
  Ellipsoid<3> angular;
  Ellipsoid<3> linear;
};

// From the SVD of J itself, not the eigenvalues of J J^T: squaring would bury a zero singular
// value under round-off (sqrt(eps) ~ 1e-8 instead of eps ~ 1e-16) and hide a singularity.
template <int Rows, typename Derived>
Ellipsoid<Rows> ellipsoid_of(const Eigen::MatrixBase<Derived>& J) {
  using Block = Eigen::Matrix<double, Rows, Derived::ColsAtCompileTime>;
  const Eigen::JacobiSVD<Block> svd(Block(J), Eigen::ComputeFullU);
  Ellipsoid<Rows> e;
  // JacobiSVD sorts descending; store ascending so index 0 is the shortest axis.
  for (int k = 0; k < Rows; ++k) {
    e.semi_axis_lengths(k) = svd.singularValues()(Rows - 1 - k);
    e.axes.col(k) = svd.matrixU().col(Rows - 1 - k);
  }
  const double sigma_max = e.semi_axis_lengths(Rows - 1);
  const double sigma_min = e.semi_axis_lengths(0);
  e.singular = !(sigma_min > kRankTolerance * sigma_max);
  e.volume = e.singular ? 0.0 : e.semi_axis_lengths.prod();
  if (e.singular) {
    e.isotropy = std::numeric_limits<double>::infinity();
    e.condition_number = std::numeric_limits<double>::infinity();
  } else {
    e.isotropy = sigma_max / sigma_min;
    e.condition_number = e.isotropy * e.isotropy;
  }
  return e;
}

template <int N>
Manipulability manipulability(const Jacobian<N>& J) {
  Manipulability m;
  m.full = ellipsoid_of<6>(J);
  m.angular = ellipsoid_of<3>(J.template topRows<3>());
  m.linear = ellipsoid_of<3>(J.template bottomRows<3>());
  return m;
}

// sqrt(det(J J^T)) alone, for solvers that only need the volume (DLS switch, redundancy).
template <int N>
double manipulability_volume(const Jacobian<N>& J) {
  const Mat6 A = J * J.transpose();
  return std::sqrt(std::max(A.determinant(), 0.0));
}

}  // namespace helix
