// helix: the offline tool (kinematics, IK, calibration, plots, trajectories, the DDS Security
// keystore) on the same math core as helixd.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "config/data_files.hpp"
#include "helix/input_error.hpp"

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
  helix::cli::register_model_command(app);
  helix::cli::register_security_command(app);
  helix::cli::register_traj_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const helix::InputError& e) {
    std::cerr << "helix: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "helix: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
