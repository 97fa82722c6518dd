// The seam between the control loop and whatever feeds it requests and takes its output:
// the script runner in deterministic (--sim-time) runs, the DDS bridge in real runs, fakes in
// tests. Every method is called from the loop thread once per tick at most and must be
// real-time safe: no allocation, no lock a non-loop thread can hold, no I/O (the DDS bridge
// implements them with lock-free SPSC queues drained by its own thread).
#pragma once

#include "loop/off_loop_job.hpp"
#include "types/motion_types.hpp"

namespace helix::runtime {

class ControllerIo {
 public:
  virtual ~ControllerIo() = default;
  // Next pending request, if any; false when none is waiting.
  virtual bool poll_request(MotionRequest& request) = 0;
  virtual void publish_reply(const MotionReply& reply) = 0;
  // Every tick.
  virtual void publish_joint_state(const JointStateSample& state) = 0;
  virtual void publish_joint_command(const JointCommandSample& command) = 0;
  // At the status rate (a few tens of Hz).
  virtual void publish_status(const ControllerStatus& status) = 0;
  // Every tick: true (with why) when the transport has found a reason the controller must
  // fault, e.g. a second daemon on the same topics, whose commands would fight this one's.
  virtual bool transport_fault(Reason& why) {
    (void)why;
    return false;
  }
  // Runs `job` where it cannot delay the loop, and returns at once; the caller polls
  // job.busy(). This default runs it here and now: deterministic (script runs, tests), at the
  // cost of that tick's compute time. helixd's DDS bridge runs it on a worker thread
  // (loop/off_loop_worker.hpp). False: not taken (one is still pending), try again next tick.
  virtual bool run_off_loop(OffLoopJob& job) {
    job.mark_busy();
    job.execute();
    return true;
  }
};

}  // namespace helix::runtime
