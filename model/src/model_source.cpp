#include "helix/model/model_source.hpp"

#include "helix/model/robot_model_loader.hpp"
#include "helix/model/urdf_model_loader.hpp"

namespace helix::config {

RobotDescription load_model(const ModelSource& source) {
  using Format = ModelSource::Format;
  const bool urdf = source.format == Format::kUrdf ||
                    (source.format == Format::kByContent && is_urdf_file(source.file));
  if (urdf) return load_urdf_model(source.file, source.base_link, source.tip_link);
  if (!source.base_link.empty() || !source.tip_link.empty()) {
    throw InputError(
        source.file, 0, source.base_link.empty() ? "tip_link" : "base_link",
        "a base or tip link is for a URDF model; this is helix's YAML model, whose chain is fixed");
  }
  return load_robot_model(source.file);
}

}  // namespace helix::config
