// `helix traj`: the jerk-limited trajectory generator offline, on the limits a model file gives
// (after its margins), and Franka's signal checks on what it commands.
//
//   helix traj --model M --limits               v_max / a_max / j_max lines, N numbers each
//   helix traj --model M --batch                 stdin: q0 dq0 ddq0 qT (4N numbers) a line;
//                                                prints "ok DURATION_S" or "fail STATUS" a line
//   helix traj --model M --from q.. --to q.. [--from-vel ..] [--from-acc ..] [--deg]
//              [--csv FILE] [--check]            one motion: a summary line, the samples at the
//                                                model's command rate, the checks on them
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common/cli_exit.hpp"
#include "helix/io/atomic_file.hpp"
#include "traj_arm.hpp"
#include "types/motion_types.hpp"

namespace helix::cli {
namespace {

using traj::Refused;
using traj::TrajOptions;

int run(const TrajOptions& o) {
  const int modes = (o.limits ? 1 : 0) + (o.batch ? 1 : 0) + (!o.from.empty() || !o.to.empty() ? 1 : 0);
  if (modes != 1) {
    throw InputError("<command line>", 0, "helix traj", "give exactly one of --limits, --batch, or --from ... --to ...");
  }
  if ((o.from.empty() != o.to.empty())) {
    throw InputError("<command line>", 0, o.from.empty() ? "--from" : "--to", "a motion needs both --from and --to");
  }
  if (!(o.rate_hz >= 0.0) || !std::isfinite(o.rate_hz)) throw InputError("<command line>", 0, "--rate-hz", "must be positive");
  // helixd's range: a smaller share would plan a motion lasting beyond any tick count.
  if (!(o.speed_scale >= runtime::kMinSpeedScale && o.speed_scale <= 1.0)) {
    throw InputError("<command line>", 0, "--speed-scale", "must be in [0.001, 1], as helixd's speed_scale");
  }
  const RobotDescription robot = load_model(o.model);
  if (!o.csv.empty()) io::refuse_to_replace_inputs(o.csv, {robot.source}, "--csv");
  const double rate_hz = o.rate_hz > 0.0 ? o.rate_hz : robot.command_rate_hz > 0.0 ? robot.command_rate_hz : 1000.0;
  int code = kExitDone;
  with_arm_model(robot, o.model.tool, [&](const auto& model) { code = run_traj(o, robot.source, rate_hz, model); });
  return code;
}

}  // namespace

void register_traj_command(CLI::App& app) {
  auto options = std::make_shared<TrajOptions>();
  CLI::App* traj = app.add_subcommand(
      "traj", "jerk-limited trajectories on the model's limits (after its margins) and Franka's signal checks");
  add_model_options(*traj, options->model);
  traj->add_flag("--limits", options->limits, "print the limits the generator uses: v_max, a_max, j_max lines");
  traj->add_flag("--batch", options->batch,
                 "read 'q0 dq0 ddq0 qT' (4N numbers) a line from stdin; print 'ok DURATION_S' or 'fail STATUS'");
  traj->add_option("--from", options->from, "start position q1 ... qN (rad, or deg with --deg)")->expected(1, 64);
  traj->add_option("--to", options->to, "target position q1 ... qN")->expected(1, 64);
  traj->add_option("--from-vel", options->from_vel, "start velocity (rad/s, or deg/s; default 0)")->expected(1, 64);
  traj->add_option("--from-acc", options->from_acc, "start acceleration (rad/s^2, or deg/s^2; default 0)")->expected(1, 64);
  traj->add_option("--to-vel", options->to_vel, "target velocity (rad/s, or deg/s; default 0)")->expected(1, 64);
  traj->add_flag("--deg", options->degrees, "joint values on the command line in degrees");
  traj->add_option("--csv", options->csv, "write t,q1..qN,dq1..dqN,ddq1..ddqN at the command rate to FILE");
  traj->add_flag("--check", options->check, "run Franka's signal checks on the commanded positions (exit 1 on a violation)");
  traj->add_option("--rate-hz", options->rate_hz, "command rate (default: the model's command_rate_hz, else 1000)");
  traj->add_option("--speed-scale", options->speed_scale, "share of the velocity limits to use, as helixd's speed_scale")
      ->capture_default_str();
  traj->callback([options] {
    const int code = [&] {
      try {
        return run(*options);
      } catch (const Refused& e) {
        std::cerr << "helix: " << e.what() << "\n";
        return kExitFailed;
      }
    }();
    if (code != kExitDone) throw CLI::RuntimeError(code);
  });
}

}  // namespace helix::cli
