// Where the tools find their default data (model files, helixd.yaml, DDS profiles, the plot
// script): in an installed tree, <prefix>/share/helix beside <prefix>/bin; in the build tree,
// the source paths the build passes in as defines.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

namespace helix::config {

// <prefix>/share/helix when the running executable is <prefix>/bin/<name> and
// <prefix>/share/helix/config exists; empty otherwise (the build tree: build/bin has no
// build/share beside it). Looked up once: the executable does not move while it runs.
inline const std::filesystem::path& installed_share_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (error) return std::filesystem::path{};
    std::filesystem::path share = exe.parent_path().parent_path() / "share" / "helix";
    if (!std::filesystem::is_directory(share / "config", error)) return std::filesystem::path{};
    return share;
  }();
  return dir;
}

// The default data file `relative` (to share/helix, e.g. "config/panda.yaml") of an installed
// executable, or `build_tree_path` when the executable runs from the build tree.
inline std::string data_file(std::string_view relative, std::string_view build_tree_path) {
  const std::filesystem::path& share = installed_share_dir();
  if (share.empty()) return std::string(build_tree_path);
  return (share / relative).string();
}

}  // namespace helix::config
