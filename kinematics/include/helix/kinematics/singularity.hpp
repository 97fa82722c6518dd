// Singularity analysis (seed 1.2 f): the rank of the Jacobian and which joint columns depend
// linearly on earlier ones. At the Panda's q = 0 the rank is 5 and q3, q5 depend on q1.
// Real-time safe (fixed-size decompositions), though nothing in the loop needs it.
#pragma once

#include <Eigen/QR>
#include <Eigen/SVD>
#include <array>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/manipulability.hpp"

namespace helix {

template <int N>
struct SingularityReport {
  int rank = 0;
  double tolerance = 0.0;  // absolute singular-value threshold that was used
  Eigen::Matrix<double, (N < 6 ? N : 6), 1> singular_values;
  // dependent[j]: column j is a combination of earlier independent columns;
  // depends_on[j][k]: column k takes part in that combination (coefficient above tolerance).
  std::array<bool, N> dependent{};
  std::array<std::array<bool, N>, N> depends_on{};
  std::array<std::array<double, N>, N> coefficients{};
};

template <int N>
SingularityReport<N> analyze_singularity(const Jacobian<N>& J,
                                         double relative_tolerance = kRankTolerance) {
  SingularityReport<N> report;
  Eigen::JacobiSVD<Jacobian<N>> svd(J);
  report.singular_values = svd.singularValues();
  report.tolerance = relative_tolerance * std::max(report.singular_values(0), 1e-300);
  report.rank = static_cast<int>((report.singular_values.array() > report.tolerance).count());

  // Greedy basis: walk the columns in joint order; a column whose residual against the span of
  // the basis so far is within tolerance is dependent, with the least-squares coefficients.
  Eigen::Matrix<double, 6, N> basis;
  std::array<int, N> basis_joint{};
  int basis_size = 0;
  for (int j = 0; j < N; ++j) {
    const Twist c = J.col(j);
    if (basis_size > 0) {
      Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, N> B = basis.leftCols(basis_size);
      Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, N>> qr(B);
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1> x = qr.solve(c);
      if ((B * x - c).norm() <= report.tolerance) {
        report.dependent[j] = true;
        for (int k = 0; k < basis_size; ++k) {
          const int joint = basis_joint[k];
          report.coefficients[j][joint] = x(k);
          report.depends_on[j][joint] = std::abs(x(k)) > report.tolerance;
        }
        continue;
      }
    }
    basis.col(basis_size) = c;
    basis_joint[basis_size] = j;
    ++basis_size;
  }
  return report;
}

}  // namespace helix
