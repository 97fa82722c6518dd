// `helix traj`'s work on a fixed-size arm, instantiated once per joint count (see with_arm_model
// in cli_common.hpp).
#pragma once

#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "cli_common.hpp"
#include "common/cli_exit.hpp"
#include "helix/planners/franka_signal_check.hpp"
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"
#include "traj_csv.hpp"

namespace helix::cli::traj {

struct TrajOptions {
  ModelOptions model;
  bool limits = false;
  bool batch = false;
  std::vector<double> from, to, from_vel, from_acc, to_vel;
  bool degrees = false;
  std::string csv;
  bool check = false;
  double rate_hz = 0.0;  // 0: the model's command_rate_hz, else 1000
  double speed_scale = 1.0;
};

// Exit status 1 (refused or failed) with a one-line reason, as opposed to InputError's 2.
struct Refused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <int N>
JointVector<N> to_vector(const std::vector<double>& v) {
  JointVector<N> out;
  for (int i = 0; i < N; ++i) out(i) = v[static_cast<size_t>(i)];
  return out;
}

template <int N>
void check_inside_range(const ArmModel<N>& model, const JointVector<N>& q, const std::string& what,
                        const std::string& file = "<command line>", int line = 0) {
  for (int i = 0; i < N; ++i) {
    if (q(i) < model.q_min_rad(i) || q(i) > model.q_max_rad(i)) {
      throw InputError(file, line, what,
                       "joint " + std::to_string(i + 1) + " at " + format_number(q(i)) + " rad is outside [" +
                           format_number(model.q_min_rad(i)) + ", " + format_number(model.q_max_rad(i)) + "]");
    }
  }
}

template <int N>
void print_limits(const OtgLimits<N>& l) {
  std::printf("v_max %s\n", join_numbers(l.v_max.data(), N).c_str());
  std::printf("a_max %s\n", join_numbers(l.a_max.data(), N).c_str());
  std::printf("j_max %s\n", join_numbers(l.j_max.data(), N).c_str());
}

template <int N>
void run_batch(const ArmModel<N>& model, const OtgLimits<N>& l) {
  JerkLimitedTrajectory<N> trajectory;
  for_each_batch_line(std::cin, 4 * N, "q0 dq0 ddq0 qT", [&](int line, const std::vector<double>& v) {
    OtgState<N> s;
    JointVector<N> target;
    for (int i = 0; i < N; ++i) {
      s.q(i) = v[static_cast<size_t>(i)];
      s.dq(i) = v[static_cast<size_t>(N + i)];
      s.ddq(i) = v[static_cast<size_t>(2 * N + i)];
      target(i) = v[static_cast<size_t>(3 * N + i)];
    }
    // The start is checked as --from is; the target is the planner's (target_outside_range).
    check_inside_range(model, s.q, "q0", "<stdin>", line);
    const OtgStatus status = trajectory.plan(s, target, l, model.q_min_rad, model.q_max_rad);
    if (status == OtgStatus::kOk) {
      std::printf("ok %s\n", format_number(trajectory.duration()).c_str());
    } else {
      std::printf("fail %s\n", to_string(status));
    }
    std::fflush(stdout);
  });
}

inline const char* sync_name(OtgSynchronization s) {
  switch (s) {
    case OtgSynchronization::kPhase: return "phase";
    case OtgSynchronization::kTime: return "time";
    case OtgSynchronization::kNone: break;
  }
  return "none";
}

// One row a command period from t = 0 to the first period at or after the end (the target).
template <int N>
void write_csv(const std::string& file, const JerkLimitedTrajectory<N>& tr, double dt, long ticks) {
  std::vector<TrajRow> rows;
  rows.reserve(static_cast<size_t>(ticks + 1));
  for (long k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    const OtgSample<N> x = tr.at(t);
    rows.push_back({t, std::vector<double>(x.q.data(), x.q.data() + N), std::vector<double>(x.dq.data(), x.dq.data() + N),
                    std::vector<double>(x.ddq.data(), x.ddq.data() + N)});
  }
  write_traj_csv(file, rows);
}

template <int N>
int run_motion(const TrajOptions& o, const ArmModel<N>& model, const OtgLimits<N>& l, double dt) {
  const auto values = [&](const std::vector<double>& given, const char* what) {
    return to_vector<N>(given.empty() ? std::vector<double>(N, 0.0) : joint_values(given, N, o.degrees, what));
  };
  OtgState<N> s;
  s.q = values(o.from, "--from");
  s.dq = values(o.from_vel, "--from-vel");
  s.ddq = values(o.from_acc, "--from-acc");
  const JointVector<N> target = values(o.to, "--to");
  const JointVector<N> vf = values(o.to_vel, "--to-vel");
  check_inside_range(model, s.q, "--from");
  check_inside_range(model, target, "--to");
  for (int i = 0; i < N; ++i) {
    if (std::abs(vf(i)) > l.v_max(i)) {
      throw InputError("<command line>", 0, "--to-vel",
                       "joint " + std::to_string(i + 1) + " at " + format_number(vf(i)) + " rad/s is above its limit " +
                           format_number(l.v_max(i)));
    }
  }
  JerkLimitedTrajectory<N> tr;
  const OtgStatus status = tr.plan(s, target, l, model.q_min_rad, model.q_max_rad, vf);
  if (status != OtgStatus::kOk) throw Refused(std::string("refused: ") + to_string(status));
  const long ticks = static_cast<long>(std::ceil(tr.duration() / dt - 1e-9));
  std::printf("duration_s %s ticks %ld limiting_joint %d synchronisation %s\n", format_number(tr.duration()).c_str(),
              ticks, tr.limiting_joint() + 1, sync_name(tr.synchronization()));
  if (!o.csv.empty()) write_csv<N>(o.csv, tr, dt, ticks);
  if (!o.check) return kExitDone;
  FrankaSignalCheck<N> check(l.v_max, l.a_max, l.j_max, dt);
  check.reset(s.q, s.dq, s.ddq);
  check.begin_motion();
  for (long k = 1; k <= ticks; ++k) check.push(tr.at(static_cast<double>(k) * dt).q);
  check.end_motion();
  const auto& c = check.counts();
  const auto& p = check.peaks();
  std::printf("check velocity %lld acceleration %lld jerk %lld start %lld end %lld (peaks %s %s %s of the limits)\n",
              static_cast<long long>(c.velocity), static_cast<long long>(c.acceleration),
              static_cast<long long>(c.jerk), static_cast<long long>(c.start), static_cast<long long>(c.end),
              format_ratio(p.velocity).c_str(), format_ratio(p.acceleration).c_str(), format_ratio(p.jerk).c_str());
  return c.total() == 0 ? kExitDone : kExitFailed;
}

// The generator's work on a fixed-size arm: --limits, --batch or one motion. Returns the exit code.
template <int N>
int run_traj(const TrajOptions& o, const std::string& source, double rate_hz, const ArmModel<N>& model) {
  OtgLimits<N> l = generator_limits(model, source);
  l.v_max *= o.speed_scale;
  if (o.limits) {
    print_limits<N>(l);
  } else if (o.batch) {
    run_batch<N>(model, l);
  } else {
    return run_motion<N>(o, model, l, 1.0 / rate_hz);
  }
  return kExitDone;
}

}  // namespace helix::cli::traj

// PREFIX `template`: the definition for N (a translation unit of its own per count, generated by
// tools/CMakeLists.txt); `extern template`: everywhere else.
#define HELIX_TRAJ_ARM(PREFIX, N)                                                                  \
  PREFIX int helix::cli::traj::run_traj<N>(const helix::cli::traj::TrajOptions&, const std::string&, double, \
                                           const helix::ArmModel<N>&);
HELIX_FOR_EACH_JOINT_COUNT(HELIX_TRAJ_ARM, extern template)
