// helixctl: helixd's command-line client over DDS. Sends one motion request, waits for the
// daemon's reply and (unless --no-wait) for completion, printing the distance to go on a
// terminal; or prints the joint state (state [--follow]) or the controller status (status).
// Exit status: 0 done, 1 rejected or failed (the daemon's reason on stderr) or not permitted
// (a DDS Security observer identity), 2 bad command line or settings, 3 no daemon answered.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "common/cli_exit.hpp"
#include "common/cli_number.hpp"
#include "config/trajectory_csv.hpp"
#include "dds/conversions.hpp"
#include "dds/dds_client.hpp"
#include "dds/dds_participant.hpp"
#include "helix/input_error.hpp"
#include "types/motion_types.hpp"
#include "types/trajectory_payload.hpp"

namespace {

using helix::dds::DdsClient;
using helix::runtime::ControllerStatus;
using helix::runtime::MotionReply;
using helix::runtime::MotionRequest;
using helix::runtime::ReplyKind;
using helix::runtime::RequestKind;
using Seconds = DdsClient::Seconds;

// The exit-status table every tool shares (tools/common/cli_exit.hpp).
constexpr int kExitRefused = helix::cli::kExitFailed;
using helix::cli::kExitBadInput;
using helix::cli::kExitDone;
using helix::cli::kExitNoDaemon;
constexpr double kDegToRad = M_PI / 180.0;

// The first SIGINT/SIGTERM, and a second one (while the interrupted motion is being stopped).
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_interrupted_again{false};

using helix::cli::kFiniteNumber;

struct Options {
  helix::dds::DdsSettings dds;
  double timeout_s = 5.0;
  bool no_wait = false;
  bool no_stop_on_interrupt = false;
  bool dds_log = false;
  // move-joints
  std::vector<double> q;
  bool degrees = false;
  double speed = 1.0;
  // move-pose
  std::vector<double> T;
  std::vector<double> xyz;
  std::vector<double> rpy;
  std::string method = "dls";
  // move-point
  std::vector<double> point;
  bool keep_axis = false;
  std::vector<std::vector<double>> walls;
  // run-trajectory
  std::string trajectory_file;
  double blend = 0.0;
  // state
  bool follow = false;
  long count = 0;
};

std::string no_daemon_message(const Options& o) {
  char text[256];
  std::snprintf(text, sizeof text, "no helixd answered on domain %d prefix %s within %g s",
                o.dds.domain_id, o.dds.topic_prefix.c_str(), o.timeout_s);
  return text;
}

// A client without DDS Security meets a secure helixd in silence (DDS lets it know nothing of
// the refused handshake): the message names that cause too.
int fail_no_daemon(const Options& o, const helix::dds::DdsParticipant& participant) {
  std::cerr << "helixctl: " << no_daemon_message(o)
            << (participant.identity() ? "" : " (a secure daemon refuses unauthenticated clients: give --profile)") << "\n";
  return kExitNoDaemon;
}

// Below the ids helixd keeps for its own (ROS 2 trajectories), which it rejects from a client.
uint32_t fresh_request_id() {
  std::random_device device;
  std::uniform_int_distribution<uint32_t> pick(1, helix::dds::kFirstDaemonRequestId - 1);
  return pick(device);
}

std::string format_q(const double* q, int n) {
  std::string out;
  char number[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(number, sizeof number, "%s%.6f", i == 0 ? "" : " ", q[i]);
    out += number;
  }
  return out;
}

MotionRequest build_request(RequestKind kind, const Options& o) {
  MotionRequest r;
  r.id = fresh_request_id();
  r.kind = kind;
  r.speed_scale = o.speed;
  switch (kind) {
    case RequestKind::kMoveJoints: {
      if (o.q.size() > helix::runtime::kMaxJoints) {
        throw helix::InputError("", 0, "q", "at most " +
                                                std::to_string(helix::runtime::kMaxJoints) +
                                                " joint values");
      }
      r.joint_count = static_cast<uint8_t>(o.q.size());
      for (size_t i = 0; i < o.q.size(); ++i) r.q_target[i] = o.q[i] * (o.degrees ? kDegToRad : 1.0);
      break;
    }
    case RequestKind::kMovePose:
    case RequestKind::kMoveLinear: {
      if (!helix::dds::parse_ik_method(o.method.c_str(), r.ik_method)) {
        throw helix::InputError("", 0, "--method", "unknown IK method '" + o.method + "'");
      }
      if (!o.T.empty()) {
        if (o.T.size() != 16) {
          throw helix::InputError("", 0, "T", "needs 16 numbers (row-major 4x4), got " +
                                                  std::to_string(o.T.size()));
        }
        for (size_t i = 0; i < 16; ++i) r.T_target[i] = o.T[i];
      } else {
        if (o.xyz.size() != 3) {
          throw helix::InputError("", 0, "--xyz", "give 16 numbers, or --xyz x y z --rpy r p y");
        }
        // No default orientation: identity would turn a tool that points down by half a turn.
        if (o.rpy.empty()) {
          throw helix::InputError("", 0, "--rpy", "needed with --xyz: the tool's orientation (180 0 0 --deg points it down)");
        }
        const double a = o.degrees ? kDegToRad : 1.0;
        const std::vector<double>& rpy = o.rpy;
        // Fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
        const Eigen::Matrix3d R =
            (Eigen::AngleAxisd(rpy[2] * a, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(rpy[1] * a, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(rpy[0] * a, Eigen::Vector3d::UnitX()))
                .toRotationMatrix();
        for (int row = 0; row < 3; ++row) {
          for (int col = 0; col < 3; ++col) r.T_target[4 * row + col] = R(row, col);
          r.T_target[4 * row + 3] = o.xyz[row];
        }
        r.T_target[15] = 1.0;
      }
      break;
    }
    case RequestKind::kMovePoint: {
      for (size_t i = 0; i < 3; ++i) r.p_goal[i] = o.point[i];
      r.keep_axis = o.keep_axis;
      if (o.walls.size() > helix::runtime::kMaxWalls) {
        throw helix::InputError("", 0, "--wall", "at most " +
                                                     std::to_string(helix::runtime::kMaxWalls) +
                                                     " walls");
      }
      r.wall_count = static_cast<uint8_t>(o.walls.size());
      for (size_t w = 0; w < o.walls.size(); ++w) {
        if (o.walls[w].size() != 6) {
          throw helix::InputError("", 0, "--wall", "wall " + std::to_string(w + 1) +
                                                       " needs 6 numbers (nx ny nz px py pz), got " +
                                                       std::to_string(o.walls[w].size()));
        }
        for (size_t i = 0; i < 3; ++i) {
          r.walls[w].normal[i] = o.walls[w][i];
          r.walls[w].point[i] = o.walls[w][3 + i];
        }
      }
      break;
    }
    case RequestKind::kExecuteTrajectory: {
      // The waypoints outlive every request this process sends (one).
      static helix::runtime::TrajectoryPayload points;
      helix::config::to_payload(helix::config::read_trajectory_csv(o.trajectory_file), points);
      if (o.blend > 0.0 && (points.has_times || points.has_velocities)) {
        throw helix::InputError(o.trajectory_file, 0, "--blend",
                                "applies to untimed waypoints of positions only (this file has a " +
                                    std::string(points.has_times ? "t" : "dq") + " column)");
      }
      points.blend_tolerance_rad = o.blend;
      r.trajectory = &points;
      break;
    }
    default:
      break;
  }
  return r;
}

int interrupted_exit() {
  std::cerr << "helixctl: interrupted\n";
  return kExitRefused;
}

// Ctrl-C during a motion stops the arm, as every robot CLI does: a stop request, then the wait
// for the arm at rest. A second Ctrl-C leaves at once (the stop goes on in helixd).
int stop_after_interrupt(DdsClient& client, const Options& o) {
  std::cerr << "helixctl: interrupted: stopping the arm (Ctrl-C again leaves at once)\n";
  client.set_interrupt(&g_interrupted_again);
  MotionRequest stop;
  stop.id = fresh_request_id();
  stop.kind = RequestKind::kStop;
  if (const helix::dds::SendStatus sent = client.send(stop); sent != helix::dds::SendStatus::kWritten) {
    std::cerr << "helixctl: could not send stop: " << helix::dds::to_string(sent) << "\n";
    return kExitNoDaemon;
  }
  const auto give_up = std::chrono::steady_clock::now() + Seconds(o.timeout_s);
  while (!g_interrupted_again.load() && std::chrono::steady_clock::now() < give_up) {
    MotionReply reply;
    if (!client.next_reply(reply, Seconds(0.05)) || reply.request_id != stop.id) continue;
    const std::string reason = helix::dds::reason_text(reply.reason);
    switch (reply.kind) {
      case ReplyKind::kAccepted:
        break;
      case ReplyKind::kCompleted:
        std::cerr << "helixctl: stopped: the arm is at rest (state holding)\n";
        return kExitRefused;
      case ReplyKind::kRejected:
      case ReplyKind::kFailed:
        std::cerr << "helixctl: stop " << (reply.kind == ReplyKind::kRejected ? "rejected" : "failed") << ": " << reason
                  << "\n";
        return kExitRefused;
    }
  }
  if (g_interrupted_again.load()) {
    std::cerr << "helixctl: interrupted again: left while the arm brakes\n";
    return kExitRefused;
  }
  std::cerr << "helixctl: no reply to stop within " << o.timeout_s << " s\n";
  return kExitNoDaemon;
}

int send_request(const MotionRequest& request, const Options& o) {
  const RequestKind kind = request.kind;
  helix::dds::DdsParticipant participant(o.dds, "helixctl");
  DdsClient client(participant);
  client.set_interrupt(&g_interrupted);
  const Seconds timeout(o.timeout_s);
  if (!client.wait_for_daemon(timeout)) return client.interrupted() ? interrupted_exit() : fail_no_daemon(o, participant);
  if (const int daemons = client.daemons_matched(); daemons > 1) {
    // Two daemons on one domain and prefix would both execute the request.
    std::cerr << "helixctl: " << daemons << " daemons answer on domain " << o.dds.domain_id << " prefix "
              << o.dds.topic_prefix << ": not sending " << helix::dds::to_string(kind)
              << " (stop all but one helixd)\n";
    return kExitRefused;
  }
  if (const helix::dds::SendStatus sent = client.send(request);
      sent != helix::dds::SendStatus::kWritten) {
    std::cerr << "helixctl: could not send the request: " << helix::dds::to_string(sent) << "\n";
    return kExitNoDaemon;
  }
  const bool tty = isatty(STDOUT_FILENO) != 0;
  const char* kind_name = helix::dds::to_string(kind);
  bool accepted = false;
  bool progress_shown = false;
  auto last_heard = std::chrono::steady_clock::now();
  while (!g_interrupted.load()) {
    MotionReply reply;
    while (client.next_reply(reply, Seconds(0.02))) {
      if (reply.request_id != request.id) continue;  // another client's
      last_heard = std::chrono::steady_clock::now();
      const std::string reason = helix::dds::reason_text(reply.reason);
      if (progress_shown) std::cout << "\n";
      progress_shown = false;
      switch (reply.kind) {
        case ReplyKind::kRejected:
          std::cerr << "helixctl: " << kind_name << " rejected: " << reason << "\n";
          return kExitRefused;
        case ReplyKind::kFailed:
          std::cerr << "helixctl: " << kind_name << " failed: " << reason << "\n";
          return kExitRefused;
        case ReplyKind::kAccepted:
          accepted = true;
          std::cout << kind_name << " " << request.id << ": accepted" << std::endl;
          if (o.no_wait) return kExitDone;
          break;
        case ReplyKind::kCompleted:
          std::cout << kind_name << " " << request.id << ": completed"
                    << (reason.empty() ? "" : " (" + reason + ")") << std::endl;
          return kExitDone;
      }
    }
    ControllerStatus status;
    helix::dds::BridgeCounters counters;
    if (client.next_status(status, counters, Seconds(0.0))) {
      // Before the request is accepted only its reply counts: a daemon that never got it
      // (or a second one that will not answer) must not keep this wait alive by its status.
      if (accepted) last_heard = std::chrono::steady_clock::now();
      if (tty && accepted && status.active_request_id == request.id) {
        std::printf("\r%s %u: distance to go %.6f   ", kind_name, request.id,
                    status.distance_to_go);
        std::fflush(stdout);
        progress_shown = true;
      }
    }
    const Seconds silent = std::chrono::steady_clock::now() - last_heard;
    if (silent > timeout) {
      if (progress_shown) std::cout << "\n";
      if (!accepted) {
        std::cerr << "helixctl: no reply to " << kind_name << " " << request.id << " within " << o.timeout_s
                  << " s\n";
        return kExitNoDaemon;
      }
      std::cerr << "helixctl: helixd went silent for " << o.timeout_s << " s during "
                << kind_name << " " << request.id << "\n";
      return kExitNoDaemon;
    }
  }
  if (progress_shown) std::cout << "\n";
  const bool moves_the_arm = kind != RequestKind::kRecover && !helix::runtime::uses(kind, helix::runtime::kBrakes);
  if (!moves_the_arm || o.no_stop_on_interrupt) {
    std::cerr << "helixctl: interrupted (the request keeps running in helixd)\n";
    return kExitRefused;
  }
  return stop_after_interrupt(client, o);
}

int show_state(const Options& o) {
  helix::dds::DdsParticipant participant(o.dds, "helixctl");
  DdsClient client(participant, o.follow ? 64 : 1);
  client.set_interrupt(&g_interrupted);
  helix::runtime::JointStateSample state;
  uint64_t stamp = 0;
  long printed = 0;
  const Seconds timeout(o.timeout_s);
  while (!g_interrupted.load()) {
    if (!client.next_state(state, stamp, timeout)) {
      if (client.interrupted()) break;
      if (printed == 0) return fail_no_daemon(o, participant);
      std::cerr << "helixctl: joint_state stopped for " << o.timeout_s << " s\n";
      return kExitNoDaemon;
    }
    std::printf("seq %llu t %.3f q %s\n", static_cast<unsigned long long>(state.sequence),
                state.time_s, format_q(state.q.data(), state.joint_count).c_str());
    ++printed;
    if (!o.follow || (o.count > 0 && printed >= o.count)) break;
  }
  std::fflush(stdout);
  return kExitDone;
}

int show_status(const Options& o) {
  helix::dds::DdsParticipant participant(o.dds, "helixctl");
  DdsClient client(participant);
  client.set_interrupt(&g_interrupted);
  ControllerStatus s;
  helix::dds::BridgeCounters counters;
  if (!client.next_status(s, counters, Seconds(o.timeout_s))) {
    return client.interrupted() ? interrupted_exit() : fail_no_daemon(o, participant);
  }
  const std::string fault = helix::dds::reason_text(s.fault_reason);
  std::printf("state %s\n", helix::dds::to_string(s.state));
  std::printf("active request %u\n", s.active_request_id);
  std::printf("distance to go %.6f\n", s.distance_to_go);
  std::printf("fault reason %s\n", fault.empty() ? "-" : fault.c_str());
  std::printf("enforcer cuts %llu\n", static_cast<unsigned long long>(s.enforcer_cuts));
  std::printf("signal violations %llu\n", static_cast<unsigned long long>(s.signal_violations));
  std::printf("ticks %llu overruns %llu\n", static_cast<unsigned long long>(s.loop.ticks),
              static_cast<unsigned long long>(s.loop.overruns));
  std::printf("log rows dropped %llu\n", static_cast<unsigned long long>(s.loop.log_records_dropped));
  std::printf("wake-up latency us p50 %.1f p99 %.1f max %.1f\n", s.loop.wakeup_latency_p50_us,
              s.loop.wakeup_latency_p99_us, s.loop.wakeup_latency_max_us);
  std::printf("compute us p50 %.1f p99 %.1f max %.1f\n", s.loop.compute_p50_us,
              s.loop.compute_p99_us, s.loop.compute_max_us);
  std::printf("dds dropped samples %llu rejected requests %llu refused requests %llu\n",
              static_cast<unsigned long long>(counters.dropped_samples),
              static_cast<unsigned long long>(counters.rejected_requests),
              static_cast<unsigned long long>(counters.refused_requests));
  std::printf("ros2 trajectories refused %llu replaced or stopped %llu\n",
              static_cast<unsigned long long>(counters.ros2_trajectories_refused),
              static_cast<unsigned long long>(counters.ros2_trajectories_superseded));
  return kExitDone;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"helixctl: send motion requests to helixd and watch its state over DDS"};
  app.require_subcommand(1);
  app.fallthrough();  // global options may also follow the subcommand
  Options o;
  app.add_option("--profile", o.dds.profile_file, "Fast DDS XML profile file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--profile-name", o.dds.profile_name, "participant profile in that file")
      ->capture_default_str();
  app.add_option("--domain", o.dds.domain_id, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, helix::dds::kMaxDomainId))
      ->capture_default_str();
  app.add_option("--prefix", o.dds.topic_prefix, "topic prefix")->capture_default_str();
  app.add_option("--timeout", o.timeout_s, "seconds to wait for helixd, (0, 3600]")
      ->check(kFiniteNumber & CLI::Range(1e-3, 3600.0))
      ->capture_default_str();
  app.add_flag("--no-wait", o.no_wait, "return once the request is accepted");
  app.add_flag("--dds-log", o.dds_log, "show Fast DDS's own log (off: helix names each refusal in one line)");
  app.add_flag("--no-stop-on-interrupt", o.no_stop_on_interrupt,
               "Ctrl-C during a motion leaves it running (default: sends stop and waits for rest)");

  // One subcommand per request kind, named and described by its row of the request-kind table
  // (types/request_kinds.hpp); its options are its own, below.
  std::array<CLI::App*, helix::runtime::kRequestKindCount> kind_commands{};
  const auto add_kind_command = [&app, &kind_commands](RequestKind kind) {
    const auto& row = helix::runtime::info(kind);
    return kind_commands[static_cast<size_t>(kind)] = app.add_subcommand(row.command, row.help);
  };
  auto* move_joints = add_kind_command(RequestKind::kMoveJoints);
  move_joints->add_option("q", o.q, "target joint values")->required()->check(kFiniteNumber);
  move_joints->add_flag("--deg", o.degrees, "values in degrees");
  move_joints->add_option("--speed", o.speed, "fraction of the velocity limits, [0.001, 1]")
      ->check(kFiniteNumber & CLI::Range(helix::runtime::kMinSpeedScale, 1.0));

  // The goal pose of move-pose and move-linear: 16 numbers, or --xyz --rpy [--deg].
  const auto add_pose_options = [&o](CLI::App* command) {
    command->add_option("T", o.T, "16 numbers, row-major 4x4")->check(kFiniteNumber);
    command->add_option("--xyz", o.xyz, "position, m")->expected(3)->check(kFiniteNumber);
    command->add_option("--rpy", o.rpy, "roll pitch yaw, rad (fixed axes); needed with --xyz")->expected(3)->check(kFiniteNumber);
    command->add_flag("--deg", o.degrees, "--rpy in degrees");
  };
  auto* move_pose = add_kind_command(RequestKind::kMovePose);
  add_pose_options(move_pose);
  move_pose->add_option("--method", o.method, "IK method")
      ->check(CLI::IsMember({"newton", "transpose", "redundancy", "dls", "best"}))
      ->capture_default_str();
  move_pose->add_option("--speed", o.speed, "fraction of the velocity limits, [0.001, 1]")
      ->check(kFiniteNumber & CLI::Range(helix::runtime::kMinSpeedScale, 1.0));

  auto* move_linear = add_kind_command(RequestKind::kMoveLinear);
  add_pose_options(move_linear);
  move_linear->add_option("--speed", o.speed, "fraction of the Cartesian limits, [0.001, 1]")
      ->check(kFiniteNumber & CLI::Range(helix::runtime::kMinSpeedScale, 1.0));

  auto* move_point = add_kind_command(RequestKind::kMovePoint);
  move_point->add_option("p", o.point, "x y z")->expected(3)->required()->check(kFiniteNumber);
  move_point->add_flag("--keep-axis", o.keep_axis, "keep the tool axis direction");
  move_point->add_option("--wall", o.walls, "virtual wall: nx ny nz px py pz (allowed side n)")
      ->expected(6)
      ->allow_extra_args(false)
      ->check(kFiniteNumber);
  move_point->add_option("--speed", o.speed, "fraction of the velocity limits, [0.001, 1]")
      ->check(kFiniteNumber & CLI::Range(helix::runtime::kMinSpeedScale, 1.0));

  auto* run_trajectory = add_kind_command(RequestKind::kExecuteTrajectory);
  run_trajectory->add_option("file", o.trajectory_file, "trajectory CSV, up to 256 waypoints")
      ->required()
      ->check(CLI::ExistingFile);
  run_trajectory->add_option("--speed", o.speed, "untimed: fraction of the speed, [0.001, 1]")
      ->check(kFiniteNumber & CLI::Range(helix::runtime::kMinSpeedScale, 1.0));
  run_trajectory
      ->add_option("--blend", o.blend,
                   "untimed: pass interior waypoints within this many rad (each joint) instead of exactly, [0, 0.5]")
      ->check(kFiniteNumber & CLI::Range(0.0, helix::runtime::kMaxBlendTolerance_rad));

  add_kind_command(RequestKind::kStop);
  add_kind_command(RequestKind::kHold);
  add_kind_command(RequestKind::kRecover);
  auto* state = app.add_subcommand("state", "print the measured joint state");
  state->add_flag("--follow", o.follow, "print every sample until interrupted");
  state->add_option("--count", o.count, "with --follow: stop after this many samples");
  auto* status = app.add_subcommand("status", "print the controller status");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return helix::cli::parse_error_status(app, e, argc, argv, "helixctl");  // help: 0; a mistake: one line, 2
  }
  helix::dds::show_fast_dds_log(o.dds_log);
  const auto on_signal = [](int) { (g_interrupted.exchange(true) ? g_interrupted_again : g_interrupted).store(true); };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // The request is built (and its arguments checked) before any daemon is looked for: bad
  // input is exit 2 whether or not a daemon runs.
  const auto send = [&o](RequestKind kind) { return send_request(build_request(kind, o), o); };
  try {
    // ROS_DOMAIN_ID replaces the default domain; an explicit --domain is more specific still.
    if (app.get_option("--domain")->count() == 0) helix::dds::apply_ros_domain_id(o.dds);
    for (const auto& row : helix::runtime::kRequestKinds) {
      const CLI::App* command = kind_commands[static_cast<size_t>(row.kind)];
      if (command != nullptr && *command) return send(row.kind);
    }
    if (*state) return show_state(o);
    if (*status) return show_status(o);
  } catch (const helix::dds::NotPermitted& e) {  // DDS Security: an observer identity
    std::cerr << "helixctl: " << e.what() << "\n";
    return kExitRefused;
  } catch (const helix::InputError& e) {
    std::cerr << "helixctl: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "helixctl: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitDone;
}
