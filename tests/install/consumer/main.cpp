// panda_fk Q1 ... Q7: the Panda's flange pose T (the model's default tool) from the installed
// share/helix/config/panda.yaml, printed as 16 numbers row-major.
#include <cstdio>
#include <cstdlib>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/model/robot_model_loader.hpp"

int main(int argc, char** argv) {
  if (argc != 8) return 2;
  const helix::ArmModel<7> arm = helix::make_arm_model<7>(helix::config::load_robot_model(PANDA_MODEL));
  helix::JointVector<7> q;
  for (int i = 0; i < 7; ++i) q[i] = std::strtod(argv[i + 1], nullptr);
  const helix::Mat4 T = helix::fk(arm, q);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) std::printf("%.17g%c", T(r, c), r == 3 && c == 3 ? '\n' : ' ');
  }
  return 0;
}
