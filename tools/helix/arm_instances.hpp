// The subcommands' work on the fixed-size ArmModel<N>, for every joint count the tool handles.
// Each count is instantiated in a translation unit of its own (arm_commands_1.cpp ...
// arm_commands_8.cpp), so the counts compile in parallel; everywhere else the instantiations
// are declared extern, and a subcommand's file only dispatches to them (with_arm_model).
#pragma once

#include "ik_arm.hpp"
#include "kin_arm.hpp"
#include "plot_arm.hpp"
#include "reach_arm.hpp"

// PREFIX is `template` (the definitions, in arm_commands_N.cpp) or `extern template`.
#define HELIX_ARM_COMMANDS(PREFIX, N)                                                                     \
  PREFIX void helix::cli::kin::run_kin<N>(helix::cli::kin::Query, const helix::cli::kin::KinOptions&,     \
                                          const helix::ArmModel<N>&);                                     \
  PREFIX void helix::cli::ik::run_ik<N>(const helix::cli::ik::IkCommandOptions&, const helix::ArmModel<N>&); \
  PREFIX bool helix::cli::reach::run_reach<N>(const helix::cli::reach::ReachOptions&, const helix::ArmModel<N>&); \
  PREFIX void helix::cli::plot::plot_robot<N>(const helix::cli::plot::RobotOptions&, const helix::RobotDescription&, \
                                              const helix::ArmModel<N>&);                                 \
  PREFIX void helix::cli::plot::plot_ellipsoid<N>(const helix::cli::plot::RobotOptions&,                  \
                                                  const helix::RobotDescription&, const helix::ArmModel<N>&); \
  PREFIX void helix::cli::plot::plot_reach<N>(const helix::cli::plot::ReachOptions&, const helix::RobotDescription&, \
                                              const helix::cli::Trace&, const helix::ArmModel<N>&);

HELIX_ARM_COMMANDS(extern template, 1)
HELIX_ARM_COMMANDS(extern template, 2)
HELIX_ARM_COMMANDS(extern template, 3)
HELIX_ARM_COMMANDS(extern template, 4)
HELIX_ARM_COMMANDS(extern template, 5)
HELIX_ARM_COMMANDS(extern template, 6)
HELIX_ARM_COMMANDS(extern template, 7)
HELIX_ARM_COMMANDS(extern template, 8)
