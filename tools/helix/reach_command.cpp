// `helix reach`: the chapter 3 tool-tip controllers on the command line, with an optional
// per-iteration trace CSV for the plots.
#include <memory>

#include "commands.hpp"
#include "common/cli_exit.hpp"
#include "reach_arm.hpp"
#include "reach_cases.hpp"

namespace helix::cli {

using reach::ReachOptions;

void register_reach_command(CLI::App& app) {
  auto o = std::make_shared<ReachOptions>();
  CLI::App* sub = app.add_subcommand(
      "reach", "chapter 3 tool-tip controller: move the tool tip to a goal (QP steps, joint limits, walls)");
  add_model_options(*sub, o->model);
  sub->add_option("--goal", o->goal, "goal point x y z (m)")->expected(3)->required();
  sub->add_flag("--keep-axis", o->keep_axis, "also keep the tool axis (seed 3.7, eta = 0.1, line search)");
  sub->add_option("--wall", o->walls,
                  "virtual wall nx ny nz px py pz: allowed side n . (p - p_wall) >= 0 (repeatable)")
      ->expected(6);
  sub->add_option("--start", o->start, "start configuration q1 ... qN in radians (default seed q0)");
  sub->add_option("--max-iterations", o->max_iterations, "iteration budget")->capture_default_str()->check(CLI::Range(1, 100000));
  sub->add_option("--trace", o->trace, "write the per-iteration trace CSV here");
  sub->callback([o] {
    const RobotDescription robot = load_model(o->model);
    bool converged = false;
    // The chapter 3 cylinder when the model has it (config/panda.yaml), else the model's default.
    const std::string tool = !o->model.tool.empty() ? o->model.tool : robot.find_tool(kReachTool) ? kReachTool : "";
    with_arm_model(robot, tool, [&](const auto& model) {
      converged = run_reach(*o, model);
    });
    if (!converged) throw CLI::RuntimeError(kExitFailed);  // ran, but did not reach the goal
  });
}

}  // namespace helix::cli
