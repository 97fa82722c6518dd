// ArmBackend for an external arm driver reached over DDS: helixd writes the limited command
// to <prefix>/driver/joint_command every tick and reads the driver's measured state from
// <prefix>/driver/joint_state. (Separate from helixd's own <prefix>/joint_state and
// joint_command, which monitor the loop, so helixd never reads its own samples back.)
// Same queue scheme as DdsControllerIo: the loop only try-pushes and try-pops.
#pragma once

#include <atomic>
#include <memory>

#include "backend/arm_backend.hpp"
#include "dds/bridge_queues.hpp"
#include "dds/conversions.hpp"
#include "dds/dds_participant.hpp"
#include "dds/pump_thread.hpp"
#include "loop/stop_flag.hpp"

namespace helix::dds {

inline constexpr const char* kDriverStateLeaf = "driver/joint_state";
inline constexpr const char* kDriverCommandLeaf = "driver/joint_command";

class DdsArmBackend final : public runtime::ArmBackend {
 public:
  static constexpr size_t kQueueCapacity = 64;

  // Set-up: waits for the driver's first joint state (the loop must not start on no state),
  // throws InputError when none comes within first_state_timeout_s or it has another joint
  // count. A stop requested meanwhile ends the wait within 100 ms: started() is then false.
  DdsArmBackend(DdsParticipant& participant, int joint_count, double first_state_timeout_s = 10.0,
                const runtime::StopFlag* stop = nullptr);
  bool started() const { return thread_ != nullptr; }
  ~DdsArmBackend() override;
  DdsArmBackend(const DdsArmBackend&) = delete;
  DdsArmBackend& operator=(const DdsArmBackend&) = delete;

  // ArmBackend: loop thread only, real-time safe.
  int joint_count() const override { return joint_count_; }
  // The newest driver sample since the last call; kNoData if none; kError if the driver
  // reports a different joint count.
  runtime::BackendStatus read_state(double time_s, runtime::JointStateSample& state) override;
  runtime::BackendStatus write_command(const runtime::JointCommandSample& command) override;

  uint64_t dropped_samples() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  template <typename T>
  using Queue = SpscQueue<T, kQueueCapacity>;

  void pump();  // DDS thread
  // false: stopped before the first state came.
  bool wait_for_first_state(double timeout_s, const runtime::StopFlag* stop);

  DdsParticipant& participant_;
  int joint_count_;
  Queue<runtime::JointStateSample> state_queue_;
  Queue<Stamped<runtime::JointCommandSample>> command_queue_;
  std::atomic<uint64_t> dropped_{0};

  msg::JointState state_msg_;
  msg::JointCommand command_msg_;
  fdds::DataWriter* command_writer_ = nullptr;
  fdds::DataReader* state_reader_ = nullptr;
  std::atomic<PumpThread*> wake_target_{nullptr};
  WakeOnData state_listener_{wake_target_};
  std::unique_ptr<PumpThread> thread_;
};

}  // namespace helix::dds
