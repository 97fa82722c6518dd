// Any of the IK methods as one value (std::variant: no allocation, no virtual call), for a
// caller that picks the method at run time and drives it one iteration at a time (helixd's
// move_pose). Every alternative has the same stepwise API: init(T_sd, q_seed), step(),
// result().
#pragma once

#include <variant>

#include "helix/planners/ik_best.hpp"
#include "helix/planners/ik_dls.hpp"
#include "helix/planners/ik_newton.hpp"
#include "helix/planners/ik_redundancy.hpp"
#include "helix/planners/ik_transpose.hpp"

namespace helix {

template <int N>
using IkSolver = std::variant<IkNewton<N>, IkTranspose<N>, IkRedundancy<N>, IkDls<N>, IkBest<N>>;

template <int N>
IkStatus ik_init(IkSolver<N>& solver, const Mat4& T_sd, const JointVector<N>& q_seed) {
  return std::visit([&](auto& s) { return s.init(T_sd, q_seed); }, solver);
}

template <int N>
IkStatus ik_step(IkSolver<N>& solver) {
  return std::visit([](auto& s) { return s.step(); }, solver);
}

template <int N>
const IkResult<N>& ik_result(const IkSolver<N>& solver) {
  return std::visit([](const auto& s) -> const IkResult<N>& { return s.result(); }, solver);
}

}  // namespace helix
