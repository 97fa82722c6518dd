// The seed's chapter 3 tool-tip controllers: one iteration is one QP step on dq.
//
//   (a) position goal with joint limits (3.6, Algorithm 4):
//         min |A1 dq - b1|^2,  A1 = J_v - [t] J_w,  b1 = p_goal - t,  q_L - q <= dq <= q_U - q
//   (b) + keep the tool axis (3.7, Algorithm 5): + |A2 dq - b2|^2 with
//         A2 = sqrt(eta) [R z] J_w,  b2 = -sqrt(eta) (R_init z - R z),  eta = 0.1,
//       and a backtracking line search on the tip distance (alpha *= beta while the candidate
//       tip is farther from the goal than the current one)
//   (c), (d) = (a), (b) with virtual walls n . (p - p_wall) >= 0 as linear inequalities on the
//       linearised tip motion t + A1 dq (3.8, 3.9): -n^T A1 dq <= n . (t - p_wall).
//
// J is the space Jacobian, rows [omega; v] (J_w, J_v); t the tip, R z the tool axis (z = the
// tool frame's z, (0, 0, -1) in space at q0 for the cylinder). Stop when |t - p_goal| <= 3 mm
// (and |R z - R_init z| <= 0.01 with keep_axis).
//
// Choices beyond the seed, and why:
//  - A1^T A1 (+ A2^T A2) has rank <= 6 < N, so each step adds damping |dq|^2 * 1e-6: the QP is
//    then strictly convex, one solve, and the minimum-norm-like step lsqlin returns.
//  - With walls, a candidate whose REAL tip (forward kinematics, not the linearisation) is on
//    the wrong side of a wall is also backtracked, in every variant: the linearised constraint
//    alone can be crossed by the curvature of the motion, and "every iterate on the allowed
//    side" is the requirement.
//  - The allowed side of a wall is n . (p - p_wall) >= 0 (or, as an option, the start tip's
//    side). For the seed's walls the start tip's side is the goal's side too, so the seed cases
//    use normals pointing there: +z; (1, 0, -1)/sqrt 2; (1/2, sqrt 3/2, 0). A start already on
//    the wrong side gets kStartViolatesWall; walls whose allowed half-spaces have no common
//    point get kInfeasible (checked first, with the same QP solver).
//
// Real-time use: set-up (constructor) copies the model; start(), step() and run() allocate
// nothing, throw nothing, do no I/O. The trace goes to a caller-owned fixed-capacity buffer.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/lie_group.hpp"
#include "helix/planners/qp_solver.hpp"

namespace helix {

enum class ReachStatus {
  kRunning,             // step(): not there yet
  kConverged,           // tip within tolerance (and axis, with keep_axis)
  kMaxIterations,       // iteration budget spent
  kStalled,             // the step vanished before the goal was reached
  kJointLimit,          // stalled with joints at their limits
  kInfeasible,          // contradictory walls, or a step QP (with the caller's bounds) infeasible
  kInvalidInput,        // NaN/Inf in q, goal, walls or bounds, zero wall normal, q outside limits
  kStartViolatesWall,   // the start tip is on the wrong side of a wall given with its side
  kNonFiniteStep,       // finite input overflowed in the QP or the step (e.g. a goal 1e300 m away)
};

inline const char* to_string(ReachStatus status) {
  switch (status) {
    case ReachStatus::kRunning: return "running";
    case ReachStatus::kConverged: return "converged";
    case ReachStatus::kMaxIterations: return "max_iterations";
    case ReachStatus::kStalled: return "stalled";
    case ReachStatus::kJointLimit: return "joint_limit";
    case ReachStatus::kInfeasible: return "infeasible";
    case ReachStatus::kInvalidInput: return "invalid_input";
    case ReachStatus::kStartViolatesWall: return "start_violates_wall";
    case ReachStatus::kNonFiniteStep: return "non_finite_step";
  }
  return "unknown";
}

// A virtual wall through point_m: the allowed side is normal . (p - point_m) >= 0 (|normal| is
// free). With ToolTipSettings::allowed_side_from_start the sign of the normal is ignored and
// the allowed side is the side the start tip is on.
struct VirtualWall {
  Vec3 normal = Vec3::UnitZ();
  Vec3 point_m = Vec3::Zero();
};

struct ToolTipSettings {
  bool keep_axis = false;                   // variants (b), (d)
  double position_tolerance_m = 0.003;
  double axis_tolerance = 0.01;             // |R z - R_init z|
  double eta = 0.1;                         // axis weight
  double damping = 1e-6;                    // |dq|^2 weight, makes each QP strictly convex
  double line_search_beta = 0.5;
  int line_search_steps = 20;
  int max_iterations = 100;
  double stall_step_rad = 1e-10;            // |alpha dq|_inf below this: stalled
  bool allowed_side_from_start = false;
  Vec3 tool_axis_tool = Vec3::UnitZ();      // z in the tool frame
  // With keep_axis, backtrack on the QP's own objective |t - p_goal|^2 + eta |R z - R_init z|^2
  // instead of the tip distance alone (the seed's Algorithm 5). For a caller whose per-step box
  // is far smaller than the seed's steps (helixd: per-tick velocity and acceleration bounds, a
  // joint cannot reverse within one tick), the box-optimal step may correct the axis at the
  // cost of the tip; no alpha then brings the tip closer and the seed's rule stalls.
  bool line_search_on_objective = false;
  // Each step may close at most this fraction of a wall's distance: 1 is the seed's constraint
  // (a step may reach the wall); below 1 it is a velocity damper (Faverjon & Tournassoud, "A
  // local based approach for path planning of manipulators with a high number of degrees of
  // freedom", ICRA 1987): the approach per step is at most fraction x distance, so the tip
  // slows down as it nears a wall instead of arriving at a speed it cannot stop from. A caller
  // that brakes gradually sets it each step from how long its brake takes. Where the step
  // bounds cannot keep the damper, the row is the seed's (the wall itself) for that step.
  double wall_approach_fraction = 1.0;
  // The QP keeps its linearised tip this far on the allowed side of every wall (the line search
  // still accepts any real tip on the allowed side): room for a caller whose tip, once it
  // brakes, leaves the line the steps were planned along. Softened to the wall itself, like the
  // damper, where the step bounds cannot keep it.
  double wall_clearance_m = 0.0;
};

template <int MaxWalls>
struct ReachTraceRow {
  int iteration = 0;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1> q;  // joint values (N <= 16)
  Vec3 tip = Vec3::Zero();
  Vec3 axis = Vec3::Zero();
  double distance_to_goal = 0.0;
  double axis_change = 0.0;
  std::array<double, static_cast<size_t>(MaxWalls > 0 ? MaxWalls : 1)> wall_distance{};
};

template <int N>
struct ReachState {
  JointVector<N> q = JointVector<N>::Zero();
  Vec3 tip = Vec3::Zero();
  Vec3 axis = Vec3::Zero();
  double distance_to_goal = 0.0;
  double axis_change = 0.0;
  double min_wall_distance = 0.0;  // +inf without walls
};

template <int N>
struct ReachResult {
  ReachStatus status = ReachStatus::kInvalidInput;
  int iterations = 0;
  ReachState<N> state;  // final
  QpStatus last_qp_status = QpStatus::kOptimal;
};

template <int N, int MaxWalls = 8>
class ToolTipController {
  static_assert(N <= 16, "trace rows hold up to 16 joints");

 public:
  using TraceRow = ReachTraceRow<MaxWalls>;

  ToolTipController(const ArmModel<N>& model, const ToolTipSettings& settings)
      : model_(model), settings_(settings) {}

  const ToolTipSettings& settings() const { return settings_; }
  ToolTipSettings& settings() { return settings_; }

  // Records one row per iterate (row 0 = the start) into `rows` while it has room; an empty
  // span turns tracing off. The buffer belongs to the caller and must outlive the reach.
  void set_trace(std::span<TraceRow> rows) {
    trace_ = rows;
    trace_size_ = 0;
  }
  int trace_size() const { return trace_size_; }

  // Sets the goal and walls and checks the start. kRunning when a step can follow.
  ReachStatus start(const JointVector<N>& q0, const Vec3& p_goal, std::span<const VirtualWall> walls) {
    iterations_ = 0;
    trace_size_ = 0;
    wall_count_ = 0;
    qp_result_.active_count = 0;
    started_ = false;
    if (!q0.allFinite() || !p_goal.allFinite() || static_cast<int>(walls.size()) > MaxWalls ||
        !within_limits(model_, q0)) {
      return ReachStatus::kInvalidInput;
    }
    for (const VirtualWall& w : walls) {
      if (!w.normal.allFinite() || !w.point_m.allFinite() || !(w.normal.norm() > 1e-12)) {
        return ReachStatus::kInvalidInput;
      }
    }
    p_goal_ = p_goal;
    evaluate(q0, state_);
    axis_init_ = state_.axis;
    state_.axis_change = 0.0;
    // Walls: unit normals, offsets n . p >= offset.
    for (const VirtualWall& w : walls) {
      Vec3 n = w.normal.normalized();
      double offset = n.dot(w.point_m);
      if (settings_.allowed_side_from_start && n.dot(state_.tip) < offset) {
        n = -n;
        offset = -offset;
      }
      normals_[static_cast<size_t>(wall_count_)] = n;
      offsets_[static_cast<size_t>(wall_count_)] = offset;
      ++wall_count_;
    }
    if (walls_contradict()) return ReachStatus::kInfeasible;
    update_wall_distance(state_);
    record(state_);
    if (state_.min_wall_distance < 0.0) return ReachStatus::kStartViolatesWall;
    started_ = true;
    return converged(state_) ? ReachStatus::kConverged : ReachStatus::kRunning;
  }

  // One iteration with the joint-limit bounds only.
  ReachStatus step() {
    const JointVector<N> inf = JointVector<N>::Constant(std::numeric_limits<double>::infinity());
    return step(-inf, inf);
  }

  // One iteration with extra per-step bounds dq_lower <= dq <= dq_upper (e.g. the daemon's
  // velocity limits times the period), intersected with the joint-limit bounds.
  ReachStatus step(const JointVector<N>& dq_lower, const JointVector<N>& dq_upper) {
    return step(dq_lower, dq_upper, JointVector<N>::Zero());
  }

  // The same, with the line search backtracking from the QP step toward dq_fallback instead of
  // toward 0 (candidates dq_fallback + alpha (dq - dq_fallback)). For a caller whose box does
  // not contain 0 (helixd: a joint moving at v can only slow down by a_max dt in one tick),
  // a fallback inside the box keeps every candidate inside it (the box is convex).
  ReachStatus step(const JointVector<N>& dq_lower, const JointVector<N>& dq_upper, const JointVector<N>& dq_fallback) {
    if (!started_) return ReachStatus::kInvalidInput;
    if (dq_lower.hasNaN() || dq_upper.hasNaN() || !dq_fallback.allFinite() ||
        (dq_lower.array() > dq_upper.array()).any()) {
      return ReachStatus::kInvalidInput;
    }
    if (converged(state_)) return ReachStatus::kConverged;
    if (iterations_ >= settings_.max_iterations) return ReachStatus::kMaxIterations;

    Mat4 T_sb;
    fk_jacobian_space(model_, state_.q, T_sb, J_s_);
    const Vec3 t = T_sb.template topRightCorner<3, 1>();
    const Mat3 R = T_sb.template topLeftCorner<3, 3>();
    const Vec3 axis = R * settings_.tool_axis_tool;
    const auto J_w = J_s_.template topRows<3>();
    A1_ = point_velocity_jacobian(J_s_, t);
    const Vec3 b1 = p_goal_ - t;

    qp_.reset(N, wall_count_);
    qp_.H.noalias() = A1_.transpose() * A1_;
    qp_.g.noalias() = -(A1_.transpose() * b1);
    if (settings_.keep_axis) {
      const double s = std::sqrt(settings_.eta);
      A2_.noalias() = s * skew(axis) * J_w;
      const Vec3 b2 = -s * (axis_init_ - axis);
      qp_.H.noalias() += A2_.transpose() * A2_;
      qp_.g.noalias() -= A2_.transpose() * b2;
    }
    qp_.H.diagonal().array() += settings_.damping;
    for (int i = 0; i < N; ++i) {
      qp_.lb(i) = std::max(model_.q_min_rad(i) - state_.q(i), dq_lower(i));
      qp_.ub(i) = std::min(model_.q_max_rad(i) - state_.q(i), dq_upper(i));
      if (qp_.lb(i) > qp_.ub(i)) return ReachStatus::kInfeasible;  // caller's bounds leave the limits
    }
    for (int k = 0; k < wall_count_; ++k) {
      const Vec3& n = normals_[static_cast<size_t>(k)];
      qp_.A.row(k) = -(n.transpose() * A1_);
      const double distance_m = n.dot(t) - offsets_[static_cast<size_t>(k)];
      qp_.b(k) = distance_m;
      if (settings_.wall_approach_fraction < 1.0 || settings_.wall_clearance_m > 0.0) {
        double least = 0.0;  // the least approach the bounds allow
        for (int i = 0; i < N; ++i) least += std::min(qp_.A(k, i) * qp_.lb(i), qp_.A(k, i) * qp_.ub(i));
        const double damped =
            std::clamp(settings_.wall_approach_fraction, 0.0, 1.0) * (distance_m - settings_.wall_clearance_m);
        if (least <= damped) qp_.b(k) = damped;
      }
    }
    last_qp_status_ = solver_.solve_warm(qp_, qp_result_);
    if (last_qp_status_ == QpStatus::kInfeasible) return ReachStatus::kInfeasible;
    if (last_qp_status_ != QpStatus::kOptimal) {
      qp_result_.active_count = 0;
      return last_qp_status_ == QpStatus::kInvalidInput ? ReachStatus::kInvalidInput : ReachStatus::kStalled;
    }
    const JointVector<N> dq = qp_result_.x;
    // The QP checks its input, but finite input can still overflow on the way; nothing
    // non-finite is ever taken as an iterate (the daemon would send it to the arm).
    if (!dq.allFinite()) return ReachStatus::kNonFiniteStep;

    // Backtracking: on the tip distance for the axis variants (Algorithm 5), on the real wall
    // side for every variant with walls.
    double alpha = 1.0;
    ReachState<N> candidate;
    bool accepted = false;
    for (int i = 0; i <= settings_.line_search_steps; ++i) {
      make_candidate(dq_fallback + alpha * (dq - dq_fallback), candidate);
      const bool closer = !settings_.keep_axis ||
                          (settings_.line_search_on_objective ? objective(candidate) <= objective(state_)
                                                              : candidate.distance_to_goal <= state_.distance_to_goal);
      const bool inside = candidate.min_wall_distance >= 0.0;
      if (closer && inside) {
        accepted = true;
        break;
      }
      alpha *= settings_.line_search_beta;
    }
    if (!accepted) {
      // The seed takes the last (smallest) alpha anyway; a wall crossing is never taken.
      if (candidate.min_wall_distance < 0.0) return stall_status(dq);
    }
    if ((dq_fallback + alpha * (dq - dq_fallback)).template lpNorm<Eigen::Infinity>() < settings_.stall_step_rad) {
      return stall_status(dq);
    }
    if (!candidate.q.allFinite() || !candidate.tip.allFinite() || std::isnan(candidate.distance_to_goal)) {
      return ReachStatus::kNonFiniteStep;
    }
    state_ = candidate;
    ++iterations_;
    record(state_);
    return converged(state_) ? ReachStatus::kConverged : ReachStatus::kRunning;
  }

  // start() then step() until a verdict.
  ReachResult<N> run(const JointVector<N>& q0, const Vec3& p_goal, std::span<const VirtualWall> walls) {
    ReachResult<N> result;
    ReachStatus status = start(q0, p_goal, walls);
    while (status == ReachStatus::kRunning) status = step();
    result.status = status;
    result.iterations = iterations_;
    result.state = state_;
    result.last_qp_status = last_qp_status_;
    return result;
  }

  // Continues from q instead of the last iterate (same goal, initial axis and walls): for a
  // caller whose iterates can be changed on the way to the arm (helixd's limit enforcer).
  void resync(const JointVector<N>& q) {
    evaluate(q, state_);
    update_wall_distance(state_);
  }

  const ReachState<N>& state() const { return state_; }
  int iterations() const { return iterations_; }
  int wall_count() const { return wall_count_; }
  // Wall k as used: unit normal pointing to the allowed side, allowed when normal . p >= offset.
  const Vec3& wall_normal(int k) const { return normals_[static_cast<size_t>(k)]; }
  double wall_offset(int k) const { return offsets_[static_cast<size_t>(k)]; }

 private:
  void evaluate(const JointVector<N>& q, ReachState<N>& s) const {
    const Mat4 T = fk(model_, q);
    s.q = q;
    s.tip = T.template topRightCorner<3, 1>();
    s.axis = T.template topLeftCorner<3, 3>() * settings_.tool_axis_tool;
    s.distance_to_goal = (s.tip - p_goal_).norm();
    s.axis_change = (s.axis - axis_init_).norm();
  }

  void update_wall_distance(ReachState<N>& s) const {
    s.min_wall_distance = std::numeric_limits<double>::infinity();
    for (int k = 0; k < wall_count_; ++k) s.min_wall_distance = std::min(s.min_wall_distance, wall_distance(s, k));
  }

  double wall_distance(const ReachState<N>& s, int k) const {
    return normals_[static_cast<size_t>(k)].dot(s.tip) - offsets_[static_cast<size_t>(k)];
  }

  void make_candidate(const JointVector<N>& dq, ReachState<N>& c) const {
    JointVector<N> q = state_.q + dq;
    // dq is inside the bounds; this only removes the last-bit rounding of q + (q_max - q).
    q = q.cwiseMax(model_.q_min_rad).cwiseMin(model_.q_max_rad);
    evaluate(q, c);
    update_wall_distance(c);
  }

  double objective(const ReachState<N>& s) const {
    return s.distance_to_goal * s.distance_to_goal + settings_.eta * s.axis_change * s.axis_change;
  }

  bool converged(const ReachState<N>& s) const {
    if (s.distance_to_goal > settings_.position_tolerance_m) return false;
    return !settings_.keep_axis || s.axis_change <= settings_.axis_tolerance;
  }

  ReachStatus stall_status(const JointVector<N>& dq) const {
    (void)dq;
    for (int i = 0; i < N; ++i) {
      const bool at_limit = state_.q(i) <= model_.q_min_rad(i) + 1e-9 || state_.q(i) >= model_.q_max_rad(i) - 1e-9;
      if (at_limit && (qp_result_.lambda_lower(i) > 1e-12 || qp_result_.lambda_upper(i) > 1e-12)) {
        return ReachStatus::kJointLimit;
      }
    }
    return ReachStatus::kStalled;
  }

  // Do the walls' allowed half-spaces have a common point? A 3-variable QP: the point nearest
  // the start tip inside all of them.
  bool walls_contradict() {
    if (wall_count_ < 2) return false;
    wall_qp_.reset(3, wall_count_);
    wall_qp_.H.setIdentity();
    wall_qp_.g = -state_.tip;
    for (int k = 0; k < wall_count_; ++k) {
      wall_qp_.A.row(k) = -normals_[static_cast<size_t>(k)].transpose();
      wall_qp_.b(k) = -offsets_[static_cast<size_t>(k)];
    }
    return wall_solver_.solve(wall_qp_, wall_result_) == QpStatus::kInfeasible;
  }

  void record(const ReachState<N>& s) {
    if (trace_.empty()) return;
    if (trace_size_ >= static_cast<int>(trace_.size())) return;  // the caller's buffer is full
    TraceRow& row = trace_[static_cast<size_t>(trace_size_++)];
    row.iteration = iterations_;
    row.q.resize(N);
    row.q = s.q;
    row.tip = s.tip;
    row.axis = s.axis;
    row.distance_to_goal = s.distance_to_goal;
    row.axis_change = s.axis_change;
    for (int k = 0; k < wall_count_; ++k) row.wall_distance[static_cast<size_t>(k)] = wall_distance(s, k);
  }

  ArmModel<N> model_;
  ToolTipSettings settings_;
  Vec3 p_goal_ = Vec3::Zero();
  Vec3 axis_init_ = Vec3::Zero();
  std::array<Vec3, static_cast<size_t>(MaxWalls > 0 ? MaxWalls : 1)> normals_{};
  std::array<double, static_cast<size_t>(MaxWalls > 0 ? MaxWalls : 1)> offsets_{};
  int wall_count_ = 0;
  int iterations_ = 0;
  bool started_ = false;
  ReachState<N> state_;
  Jacobian<N> J_s_ = Jacobian<N>::Zero();
  Eigen::Matrix<double, 3, N> A1_ = Eigen::Matrix<double, 3, N>::Zero();
  Eigen::Matrix<double, 3, N> A2_ = Eigen::Matrix<double, 3, N>::Zero();
  QpProblem<N, MaxWalls> qp_;
  QpSolver<N, MaxWalls> solver_;
  QpResult<N, MaxWalls> qp_result_;
  QpStatus last_qp_status_ = QpStatus::kOptimal;
  QpProblem<3, MaxWalls> wall_qp_;
  QpSolver<3, MaxWalls> wall_solver_;
  QpResult<3, MaxWalls> wall_result_;
  std::span<TraceRow> trace_;
  int trace_size_ = 0;
};

}  // namespace helix
