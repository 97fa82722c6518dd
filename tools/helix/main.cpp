// helix: the offline tool (kinematics, IK, calibration, plots, trajectories, the DDS Security
// keystore) on the same math core as helixd.
#include <CLI/CLI.hpp>
#include <filesystem>

#include "commands.hpp"
#include "common/cli_exit.hpp"
#include "config/data_files.hpp"

int main(int argc, char** argv) {
  CLI::App app{"helix: kinematics, inverse kinematics, calibration, plots and trajectories for serial arms"};
  app.require_subcommand(1);
  app.footer("Model files and DDS profiles: " +
             std::filesystem::path(helix::config::data_file("config/panda.yaml", HELIX_DEFAULT_CONFIG))
                 .parent_path()
                 .string());
  helix::cli::register_kin_command(app);
  helix::cli::register_reach_command(app);
  helix::cli::register_ik_command(app);
  helix::cli::register_calib_command(app);
  helix::cli::register_plot_command(app);
  helix::cli::register_security_command(app);
  helix::cli::register_traj_command(app);
  // Every subcommand does its work in its callback, during the parse.
  return helix::cli::run_command_line(app, argc, argv, "helix", [] { return helix::cli::kExitDone; });
}
