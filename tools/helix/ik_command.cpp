// `helix ik T` / `helix ik --batch`: inverse kinematics for one target pose given on the command
// line or one per stdin line (16 numbers, T row-major), one answer line per target: ok|fail STATUS ITERATIONS POS_ERR ROT_ERR q1 ... qN.
// --method analytic (panda-like and ur-like arms): the closed form, the solution nearest the
// seed (over q7's range, or at --q7); with --all, every branch instead: branch K ok|fail STATUS
// q1 ... qN, eight lines a target.
#include <memory>

#include "commands.hpp"
#include "common/cli_number.hpp"
#include "ik_arm.hpp"

namespace helix::cli {
namespace {

using ik::IkCommandOptions;
using cli::kFiniteNumber;

void run(const IkCommandOptions& o) {
  if (o.batch && !o.T.empty()) throw InputError("<command line>", 0, "T", "give the target on the command line or --batch, not both");
  if (!o.batch && o.T.size() != 16) {
    throw InputError("<command line>", 0, "T",
                     "expected 16 numbers (T row-major), got " + std::to_string(o.T.size()) +
                         "; or --batch to read targets from stdin");
  }
  const RobotDescription robot = load_model(o.model);
  with_arm_model(robot, o.model.tool, [&](const auto& model) { run_ik(o, model); });
}

}  // namespace

void register_ik_command(CLI::App& app) {
  auto options = std::make_shared<IkCommandOptions>();
  CLI::App* ik = app.add_subcommand(
      "ik", "inverse kinematics of a target T (16 numbers, row-major) or, with --batch, one per stdin line; prints "
            "'ok|fail STATUS ITERATIONS POS_ERR ROT_ERR q1 ... qN' per target");
  add_model_options(*ik, options->model);
  ik->add_option("--method", options->method,
                 "solver: best (limits, restarts; closed-form start on panda-like and ur-like arms), analytic "
                 "(closed form only), or the seed's newton, transpose, redundancy, dls")
      ->check(CLI::IsMember({"newton", "transpose", "redundancy", "dls", "best", "analytic"}))
      ->capture_default_str();
  ik->add_option("--q7", options->q7, "analytic: solve at this q7 (rad) instead of searching q7's range");
  ik->add_flag("--all", options->all,
               "analytic: print every branch at --q7 (default: the seed's q7), 'branch K ok|fail STATUS q1 ... qN'");
  ik->add_option("--seed", options->seed, "start configuration q1 ... qN in radians (default: middle of the joint ranges)")
      ->expected(1, 64);
  ik->add_option("T", options->T, "one target: 16 numbers, T row-major (without --batch)")->check(kFiniteNumber);
  ik->add_flag("--batch", options->batch, "read targets from stdin, one a line ('#' starts a comment)");
  ik->callback([options] { run(*options); });
}

}  // namespace helix::cli
