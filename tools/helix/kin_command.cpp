// `helix kin fk|jacobian|manip|singular`: the kinematics core on the command line.
#include <memory>

#include "kin_arm.hpp"
#include "commands.hpp"

namespace helix::cli {
namespace {

using kin::KinOptions;
using kin::Query;

void run(Query query, const KinOptions& o) {
  const RobotDescription robot = load_model(o.model);
  with_arm_model(robot, o.model.tool, [&](const auto& model) { run_kin(query, o, model); });
}

void add_query(CLI::App& kin, const char* name, const char* help, Query query) {
  auto options = std::make_shared<KinOptions>();
  CLI::App* sub = kin.add_subcommand(name, help);
  add_model_options(*sub, options->model);
  sub->add_option("--form", options->form, "space or body form")
      ->check(CLI::IsMember({"space", "body"}))
      ->capture_default_str();
  sub->add_flag("--deg", options->degrees, "joint values on the command line are in degrees");
  sub->add_flag("--batch", options->batch,
                "read one configuration per stdin line (radians; '#' starts a comment)");
  sub->add_option("q", options->q, "joint values q1 ... qN (radians unless --deg)");
  sub->callback([options, query] { run(query, *options); });
}

}  // namespace

void register_kin_command(CLI::App& app) {
  CLI::App* kin = app.add_subcommand("kin", "forward kinematics, Jacobians, manipulability, singularities");
  kin->require_subcommand(1);
  add_query(*kin, "fk", "tool pose T (4x4; --batch: 16 numbers row-major)", Query::kFk);
  add_query(*kin, "jacobian", "space or body Jacobian, rows [omega; v] (--batch: 6N numbers row-major)",
            Query::kJacobian);
  add_query(*kin, "manip", "isotropy, condition number, volume and ellipsoid axes (full, angular, linear)",
            Query::kManip);
  add_query(*kin, "singular", "rank and linearly dependent joint columns", Query::kSingular);
}

}  // namespace helix::cli
