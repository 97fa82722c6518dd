// One registration function per subcommand; each adds its CLI11 subcommand and callback.
#pragma once

#include <CLI/CLI.hpp>

namespace helix::cli {

void register_kin_command(CLI::App& app);
void register_reach_command(CLI::App& app);
void register_ik_command(CLI::App& app);
void register_calib_command(CLI::App& app);
void register_plot_command(CLI::App& app);
void register_security_command(CLI::App& app);
void register_traj_command(CLI::App& app);

}  // namespace helix::cli
