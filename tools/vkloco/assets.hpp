#pragma once
// Where the vkloco program finds its assets (models, calibrations, missions, robot
// profiles, waypoints): installed, in <prefix>/share/vkloco; in the build tree, in the
// source's assets/ it was built from.

#include <filesystem>
#include <string>

namespace vkloco::cli {

// share/vkloco beside the program's bin/ folder when that exists (an installed program,
// wherever the prefix was moved), else the source tree's assets/.
const std::filesystem::path& assets_dir();

// assets/calibrations/azure_kinect_wfov_2x2binned.json: the camera the defaults assume.
std::string default_calibration();

}  // namespace vkloco::cli
