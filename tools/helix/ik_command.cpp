// `helix ik --batch`: inverse kinematics for one target pose per stdin line (16 numbers, T
// row-major), one answer line per target: ok|fail STATUS ITERATIONS POS_ERR ROT_ERR q1 ... qN.
#include <memory>

#include "ik_arm.hpp"
#include "commands.hpp"

namespace helix::cli {
namespace {

using ik::IkCommandOptions;

void run(const IkCommandOptions& o) {
  if (!o.batch) throw InputError("<command line>", 0, "--batch", "helix ik reads targets from stdin: give --batch");
  const RobotDescription robot = load_model(o.model);
  with_arm_model(robot, o.model.tool, [&](const auto& model) { run_ik(o, model); });
}

}  // namespace

void register_ik_command(CLI::App& app) {
  auto options = std::make_shared<IkCommandOptions>();
  CLI::App* ik = app.add_subcommand(
      "ik", "inverse kinematics, one target per stdin line (16 numbers, T row-major); prints "
            "'ok|fail STATUS ITERATIONS POS_ERR ROT_ERR q1 ... qN' per target");
  add_model_options(*ik, options->model);
  ik->add_option("--method", options->method, "solver: best (limits, restarts) or the seed's newton, transpose, redundancy, dls")
      ->check(CLI::IsMember({"newton", "transpose", "redundancy", "dls", "best"}))
      ->capture_default_str();
  ik->add_option("--seed", options->seed, "start configuration q1 ... qN in radians (default: middle of the joint ranges)")
      ->expected(1, 64);
  ik->add_flag("--batch", options->batch, "read targets from stdin ('#' starts a comment)");
  ik->callback([options] { run(*options); });
}

}  // namespace helix::cli
