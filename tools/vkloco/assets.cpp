#include "assets.hpp"

#include <system_error>

namespace vkloco::cli {
namespace {

std::filesystem::path find_assets_dir() {
  // The program's own path, not argv[0]: found the same way whether it was run by name
  // from PATH, by a relative path or through a symbolic link.
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = self.parent_path() / VKLOCO_INSTALLED_ASSETS_FROM_BIN;
    if (std::filesystem::is_directory(installed, error)) return installed.lexically_normal();
  }
  return VKLOCO_SOURCE_ASSETS_DIR;
}

}  // namespace

const std::filesystem::path& assets_dir() {
  static const std::filesystem::path dir = find_assets_dir();
  return dir;
}

std::string default_calibration() {
  return (assets_dir() / "calibrations" / "azure_kinect_wfov_2x2binned.json").string();
}

}  // namespace vkloco::cli
