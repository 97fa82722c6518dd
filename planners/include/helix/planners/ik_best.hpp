// `best`: the IK solver for arbitrary target poses, the one helix uses.
//
// Each iteration is one bounded Levenberg-Marquardt step solved as a box QP (box_qp.hpp):
//   minimize 0.5 |J dq - e|^2 + 0.5 mu |dq|^2   subject to   q_min - q <= dq <= q_max - q
// with e = [log(R_sd R_sb^T); p_sd - p_sb] (space-frame rotation, positional error of the tool
// point) and J the matching Jacobian (J_s with its linear rows moved to the tool point). The
// box keeps every iterate inside the joint limits, so a joint at its stop stops and the others
// take up the motion, instead of a clamped step that would point elsewhere. mu adapts: a step
// that lowers |e| is kept and mu shrinks, otherwise it is refused and mu grows. An attempt
// that stalls (mu too big) or runs out of iterations restarts from a pseudo-random
// configuration inside the limits. The generator is reseeded by every init(), so the same
// input gives the same answer as long as the iteration/restart caps, not the time budget, end
// the search.
//
// On an arm of a family with a closed form (arm_family.hpp: panda-like, ur-like), init() starts
// from the closed-form solution nearest the seed inside the limits (ik_analytic.hpp; for the
// Panda at the seed's q7 or the nearest grid value of q7 where one exists) and polishes it with up to two Newton steps, so a reachable target is
// usually converged when init() returns; only if that finds nothing inside the limits does the
// iterative search below run. A ur-like arm's target with no closed-form root at all is
// kUnreachable at once.
//
// Real-time safe after construction: fixed-size storage, no allocation, no throw. One step()
// is one QP solve plus one FK-and-Jacobian evaluation; solve() also reads the clock.
#pragma once

#include <Eigen/Cholesky>
#include <time.h>

#include <cstdint>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/lie_group.hpp"
#include "helix/planners/ik_analytic.hpp"
#include "helix/planners/ik_result.hpp"
#include "helix/planners/ik_solver_base.hpp"
#include "helix/planners/box_qp.hpp"

namespace helix {

// best's closed-form start: at the seed's q7 if some branch is inside the limits there (the one
// nearest the seed), else the nearest q7 on the grid where one is. Without the fine samples
// around the seed's q7 (seed_neighbourhood): best needs a branch inside the limits, not the
// nearest one, and on the TRAC-IK protocol they cost 5.6 of 10.9 branch sets a target on the
// mean (about 0.3 us each) and found the same 10,000 of 10,000.
inline AnalyticSearchOptions fast_analytic_search() {
  AnalyticSearchOptions o;
  o.stop_at_first = true;
  o.seed_neighbourhood = 0;
  return o;
}

struct IkBestOptions {
  double tolerance = 1e-6;             // on |p error| (m) and the rotation angle error (rad)
  double time_budget_us = 5000.0;      // solve() only; the stepwise API counts iterations
  // false: the budget is wall time (CLOCK_MONOTONIC), what a caller with a deadline means;
  // true: this thread's CPU time, for benchmarks on a shared machine where preemption would
  // otherwise eat the budget.
  bool budget_in_thread_cpu_time = false;
  int max_iterations = 20000;          // over all attempts
  int max_restarts = 1000;
  int max_attempt_iterations = 30;     // an attempt this long without converging restarts
  double rigid_tolerance = 1e-6;
  std::uint64_t random_seed = 0x5eed5eed5eedULL;  // restart generator (reseeded by init)
  bool use_analytic = true;            // start from the closed form where the arm has one
  AnalyticSearchOptions analytic = fast_analytic_search();  // its search over the free joint
};

template <int N>
class IkBest {
 public:
  static constexpr double kInitialDamping = 1e-3;
  static constexpr double kMinDamping = 1e-6;
  static constexpr double kMaxDamping = 1e3;  // above this the attempt is stuck: restart

  explicit IkBest(const ArmModel<N>& model, const IkBestOptions& options = {})
      : model_(&model), options_(options), analytic_(model) {}

  IkStatus init(const Mat4& T_sd, const JointVector<N>& q_start) {
    result_ = IkResult<N>{};
    result_.q = q_start.allFinite() ? q_start : JointVector<N>::Zero();
    // Unknown until an iterate is measured: a target so far away that its error overflows
    // is never measured, and must never read as converged.
    result_.position_error_m = std::numeric_limits<double>::infinity();
    result_.orientation_error_rad = std::numeric_limits<double>::infinity();
    restarts_ = 0;
    qp_solves_ = 0;
    rng_state_ = options_.random_seed;
    if (!q_start.allFinite() || !is_rigid_transform(T_sd, options_.rigid_tolerance)) {
      result_.status = IkStatus::kInvalidInput;
      return result_.status;
    }
    T_sd_ = T_sd;
    // A seed outside the limits is moved onto them: the box below needs a feasible start.
    const JointVector<N> q_inside = result_.q.cwiseMax(model_->q_min_rad).cwiseMin(model_->q_max_rad);
    if (options_.use_analytic && analytic_.available()) {
      const AnalyticSolution<N> a = analytic_.nearest(T_sd, q_inside, options_.analytic);
      if (a.found) {
        start_attempt(a.q);
        polish();
        record_trace();
        if (converged()) result_.status = IkStatus::kConverged;
        return result_.status;  // otherwise the iterations go on from there
      } else if (!a.reachable && analytic_.free_joint() < 0) {
        result_.status = IkStatus::kUnreachable;
        return result_.status;
      }
    }
    start_attempt(q_inside);
    record_trace();
    if (converged()) result_.status = IkStatus::kConverged;
    return result_.status;
  }

  // Exactly one iteration (one bounded step, accepted or refused; a restart when the attempt
  // is spent). Returns the status so far.
  IkStatus step() {
    if (result_.status != IkStatus::kRunning) return result_.status;
    ++result_.iterations;
    ++attempt_iterations_;

    const JointVector<N> lower = (model_->q_min_rad - q_).cwiseMin(0.0);  // rounding may leave
    const JointVector<N> upper = (model_->q_max_rad - q_).cwiseMax(0.0);  // q a hair past a limit
    // The unconstrained minimiser first, J^T (J J^T + mu I)^-1 e (a 6x6 solve): when it lies
    // inside the box it IS the QP's solution, and most steps away from the stops are like that.
    // Otherwise the QP finds the bounded one.
    Mat6 A = J_ * J_.transpose();
    A.diagonal().array() += damping_;
    JointVector<N> dq = J_.transpose() * Eigen::LLT<Mat6>(A).solve(e_);
    bool step_ok = dq.allFinite();
    if (!step_ok || (dq.array() < lower.array()).any() || (dq.array() > upper.array()).any()) {
      Eigen::Matrix<double, N, N> H;
      H.noalias() = J_.transpose() * J_;
      H.diagonal().array() += damping_;
      const BoxQpResult<N> bounded = solve_box_qp<N>(H, JointVector<N>(-(J_.transpose() * e_)), lower, upper);
      step_ok = bounded.status == BoxQpStatus::kOptimal;
      dq = bounded.x;
      ++qp_solves_;
    }

    bool accepted = false;
    if (step_ok) {
      const JointVector<N> q_try = (q_ + dq).cwiseMax(model_->q_min_rad).cwiseMin(model_->q_max_rad);
      Mat4 T_try;
      Jacobian<N> J_s_try;
      fk_jacobian_space(*model_, q_try, T_try, J_s_try);
      Twist e_try;
      error_twist(T_try, e_try);
      const double error_try = e_try.squaredNorm();
      if (error_try < error_) {
        accepted = true;
        q_ = q_try;
        T_sb_ = T_try;
        e_ = e_try;
        error_ = error_try;
        geometric_jacobian(T_try, J_s_try, J_);
        damping_ = std::max(damping_ * 0.1, kMinDamping);
      }
    }
    if (!accepted) damping_ *= 10.0;

    if (accepted) {
      update_best();
      if (converged()) {
        result_.status = IkStatus::kConverged;
        record_trace();
        return result_.status;
      }
    }
    record_trace();
    if (result_.iterations >= options_.max_iterations) {
      result_.status = IkStatus::kMaxIterations;
    } else if (damping_ > kMaxDamping || attempt_iterations_ >= options_.max_attempt_iterations) {
      if (restarts_ >= options_.max_restarts) {
        result_.status = IkStatus::kMaxIterations;
      } else {
        ++restarts_;
        start_attempt(random_configuration());
      }
    }
    return result_.status;
  }

  // init + step until a verdict or until the time budget is spent (kMaxIterations then).
  // The budget's clock starts after init(), which is bounded (one FK, or the closed-form start's
  // branch sets: a few microseconds, a few hundred at most): a closed-form start that converges
  // then costs no clock read at all (a thread-CPU-time read is a system call of about 1 us on a
  // VM, a fifth of such a solve).
  IkResult<N> solve(const Mat4& T_sd, const JointVector<N>& q_seed) {
    if (init(T_sd, q_seed) != IkStatus::kRunning) return result_;
    const std::int64_t deadline_ns = now_ns() + static_cast<std::int64_t>(options_.time_budget_us * 1e3);
    while (step() == IkStatus::kRunning) {
      // The clock is read every few iterations only: an iteration costs microseconds.
      if ((result_.iterations & 7) == 0 && now_ns() >= deadline_ns) {
        result_.status = IkStatus::kMaxIterations;
        break;
      }
    }
    return result_;
  }

  const IkResult<N>& result() const { return result_; }
  const IkAnalytic<N>& analytic() const { return analytic_; }
  int restarts() const { return restarts_; }
  // Steps of the current solve that hit the box and went through the QP.
  int qp_solves() const { return qp_solves_; }
  const IkBestOptions& options() const { return options_; }
  void set_options(const IkBestOptions& options) { options_ = options; }
  void set_trace(IkTraceSink<N>* sink) { trace_ = sink; }

 private:
  // e = [omega; dp]: the rotation that takes R_sb to R_sd in the space frame, and the tool
  // point's position error. Both vanish exactly at the target.
  void error_twist(const Mat4& T_sb, Twist& e) const {
    const Mat3 R_sb = T_sb.topLeftCorner<3, 3>();
    e.head<3>() = log3(T_sd_.topLeftCorner<3, 3>() * R_sb.transpose());
    e.tail<3>() = T_sd_.topRightCorner<3, 1>() - T_sb.topRightCorner<3, 1>();
  }

  // Rows [omega; p_dot] for the tool point p.
  static void geometric_jacobian(const Mat4& T_sb, const Jacobian<N>& J_s, Jacobian<N>& J) {
    J.template topRows<3>() = J_s.template topRows<3>();
    J.template bottomRows<3>() = point_velocity_jacobian(J_s, Vec3(T_sb.topRightCorner<3, 1>()));
  }

  // Up to two undamped Newton steps (J^T (J J^T)^-1 e), each kept only if it stays inside the
  // limits and lowers the error: a closed-form start is within 1e-10 and usually at round-off,
  // these take the rest to about 1e-15.
  void polish() {
    for (int k = 0; k < 2 && error_ > 1e-26; ++k) {
      const Mat6 A = J_ * J_.transpose();
      const JointVector<N> dq = J_.transpose() * Eigen::LLT<Mat6>(A).solve(e_);
      const JointVector<N> q_try = q_ + dq;
      if (!dq.allFinite() || !within_limits(*model_, q_try)) return;
      Mat4 T_try;
      Jacobian<N> J_s_try;
      fk_jacobian_space(*model_, q_try, T_try, J_s_try);
      Twist e_try;
      error_twist(T_try, e_try);
      if (!(e_try.squaredNorm() < error_)) return;
      ++result_.iterations;
      q_ = q_try;
      T_sb_ = T_try;
      e_ = e_try;
      error_ = e_try.squaredNorm();
      geometric_jacobian(T_try, J_s_try, J_);
      update_best();
    }
  }

  void start_attempt(const JointVector<N>& q) {
    q_ = q;
    Jacobian<N> J_s;
    fk_jacobian_space(*model_, q_, T_sb_, J_s);
    geometric_jacobian(T_sb_, J_s, J_);
    error_twist(T_sb_, e_);
    error_ = e_.squaredNorm();
    damping_ = kInitialDamping;
    attempt_iterations_ = 0;
    if (restarts_ == 0) {
      best_error_ = std::numeric_limits<double>::infinity();
    }
    update_best();
  }

  // result_ holds the best iterate of all attempts, so a spent budget still returns the
  // closest configuration found (always inside the limits).
  void update_best() {
    if (error_ >= best_error_) return;
    best_error_ = error_;
    result_.q = q_;
    pose_errors(T_sb_, T_sd_, result_.position_error_m, result_.orientation_error_rad);
  }

  // (NaN compares false: a non-finite error never converges.)
  bool converged() const {
    return result_.position_error_m <= options_.tolerance &&
           result_.orientation_error_rad <= options_.tolerance;
  }

  std::int64_t now_ns() const {
    timespec ts{};
    clock_gettime(options_.budget_in_thread_cpu_time ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
  }

  // splitmix64: tiny, fast and fully determined by its seed.
  double next_uniform() {
    std::uint64_t z = (rng_state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }

  JointVector<N> random_configuration() {
    JointVector<N> q;
    for (int i = 0; i < N; ++i) {
      q(i) = model_->q_min_rad(i) + next_uniform() * (model_->q_max_rad(i) - model_->q_min_rad(i));
    }
    return q;
  }

  void record_trace() {
    if (trace_ == nullptr) return;
    IkTraceRow<N> row;
    row.iteration = result_.iterations;
    row.q = q_;
    pose_errors(T_sb_, T_sd_, row.position_error_m, row.orientation_error_rad);
    trace_->record(row);
  }

  const ArmModel<N>* model_;
  IkBestOptions options_;
  IkAnalytic<N> analytic_;
  IkResult<N> result_;
  Mat4 T_sd_ = Mat4::Identity();
  Mat4 T_sb_ = Mat4::Identity();
  JointVector<N> q_ = JointVector<N>::Zero();
  Jacobian<N> J_ = Jacobian<N>::Zero();
  Twist e_ = Twist::Zero();
  double error_ = 0.0;
  double best_error_ = 0.0;
  double damping_ = kInitialDamping;
  int attempt_iterations_ = 0;
  int restarts_ = 0;
  int qp_solves_ = 0;
  std::uint64_t rng_state_ = 0;
  IkTraceSink<N>* trace_ = nullptr;
};

}  // namespace helix
