// The start shared by the motions planned off the loop (trajectory_move.hpp, linear_move.hpp).
// On the motion's first tick the command brakes to rest, jerk-limited, from the commanded state
// (at once done when it is at rest: JerkBrake). The plan is handed to the planning worker as
// soon as the worker is free, starting from the brake's rest, so its start is known before the
// planning begins whatever the planning takes. The motion begins on the first tick on which the
// plan is done and the brake has reached its rest: its first command follows the brake's last
// without a jump in position, velocity or acceleration, also when it replaces a running motion.
// Real-time safe: fixed-size, no allocation.
#pragma once

#include <cstdint>

#include "controller/controller_io.hpp"
#include "controller/jerk_brake.hpp"
#include "controller/motion.hpp"
#include "loop/off_loop_job.hpp"

namespace helix::runtime {

enum class StartStep : uint8_t {
  kBraking,  // q_next is the brake's command
  kRefused,  // the plan is done and plan_ok() said no: the motion fails before it moves
  kStarted,  // this tick is the motion's first (moving_ticks() == 1)
  kMoving,   // a later tick of the motion
};

template <int N>
class PlannedStart {
 public:
  // Every tick of the motion. set_problem(rest_q) gives the worker its problem, once, when
  // `planning` is free; plan_ok() says whether the finished plan can be followed.
  template <typename SetProblem, typename PlanOk>
  StartStep step(const MotionTick<N>& t, OffLoopJob& planning, ControllerIo& io, SetProblem&& set_problem,
                 PlanOk&& plan_ok, JointVector<N>& q_next) {
    if (ticks_ == 0) brake_.plan(t.state, t.otg);
    ++ticks_;
    if (started_) return StartStep::kMoving;
    if (!submitted_ && !planning.busy()) {
      set_problem(brake_.end_q());
      submitted_ = io.run_off_loop(planning);
    }
    if (submitted_ && !planning.busy()) {
      if (!plan_ok()) return StartStep::kRefused;
      if (static_cast<double>(ticks_ - 1) * t.dt >= brake_.duration_s()) {
        started_ = true;
        start_tick_ = ticks_ - 1;
        return StartStep::kStarted;
      }
    }
    q_next = brake_.q_at(static_cast<double>(ticks_) * t.dt);
    return StartStep::kBraking;
  }

  bool started() const { return started_; }
  // Ticks since the tick before the motion's first.
  int64_t moving_ticks() const { return ticks_ - start_tick_; }

 private:
  JerkBrake<N> brake_;
  int64_t ticks_ = 0;
  int64_t start_tick_ = 0;
  bool submitted_ = false;
  bool started_ = false;
};

}  // namespace helix::runtime
