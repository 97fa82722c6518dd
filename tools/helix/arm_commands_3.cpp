// The subcommands' work on a 3-joint arm (see arm_instances.hpp).
#include "arm_instances.hpp"

HELIX_ARM_COMMANDS(template, 3)
