// The closed-form IK an arm's geometry allows (arm_family.hpp), behind one interface: the
// panda-like solver for seven joints (q7 free), the ur-like one for six, none otherwise.
// Real-time safe, construction included (helixd builds one per move_pose request): no
// allocation, no throw. family().detail is empty here; detect_arm_family has the text.
#pragma once

#include <optional>
#include <type_traits>

#include "helix/planners/arm_family.hpp"
#include "helix/planners/ik_analytic_panda.hpp"
#include "helix/planners/ik_analytic_ur.hpp"

namespace helix {

template <int N>
class IkAnalytic {
  struct None {};
  using Panda = std::conditional_t<N == 7, IkAnalyticPanda<N>, None>;
  using Ur = std::conditional_t<N == 6, IkAnalyticUr<N>, None>;

 public:
  explicit IkAnalytic(const ArmModel<N>& model) : report_(classify_arm_family(model)) {
    if constexpr (N == 7) {
      if (report_.family == ArmFamily::kPandaLike) panda_.emplace(model, report_.panda);
    } else if constexpr (N == 6) {
      if (report_.family == ArmFamily::kUrLike) ur_.emplace(model, report_.ur);
    }
  }

  const ArmFamilyReport& family() const { return report_; }
  bool available() const { return panda_.has_value() || ur_.has_value(); }
  // The joint the search runs over (q7 of a panda-like arm), -1 when there is none.
  int free_joint() const { return panda_.has_value() ? 6 : -1; }

  AnalyticSolution<N> nearest(const Mat4& T_sd, const JointVector<N>& q_seed,
                              const AnalyticSearchOptions& options = {}) const {
    if constexpr (N == 7) {
      if (panda_) return panda_->nearest(T_sd, q_seed, options);
    } else if constexpr (N == 6) {
      if (ur_) return ur_->nearest(T_sd, q_seed, options);
    }
    return AnalyticSolution<N>{};
  }

  // Every branch at the free joint's value (ignored without a free joint).
  void solve(const Mat4& T_sd, double free_value, const JointVector<N>& hint, AnalyticBranchSet<N>& out) const {
    out = AnalyticBranchSet<N>{};
    if constexpr (N == 7) {
      if (panda_) panda_->solve(T_sd, free_value, hint, out);
    } else if constexpr (N == 6) {
      (void)free_value;
      if (ur_) ur_->solve(T_sd, hint, out);
    }
  }

  int branch_of(const JointVector<N>& q) const {
    if constexpr (N == 7) {
      if (panda_) return panda_->branch_of(q);
    } else if constexpr (N == 6) {
      if (ur_) return ur_->branch_of(q);
    }
    return -1;
  }

 private:
  ArmFamilyReport report_;
  std::optional<Panda> panda_;
  std::optional<Ur> ur_;
};

}  // namespace helix
