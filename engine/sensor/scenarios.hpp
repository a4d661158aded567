#pragma once
// The scenarios of scenario.hpp, one function each, and what they share.

#include <filesystem>
#include <string>

#include "vkloco/sensor/scenario.hpp"

namespace vkloco::sensor {

Scenario make_lab_walk(const std::filesystem::path& models_folder);
Scenario make_lab_map(const std::filesystem::path& models_folder);
Scenario make_lab_map_partial(const std::filesystem::path& models_folder);
Scenario make_lab_mission_map(const std::filesystem::path& models_folder);
Scenario make_unwinder_orbit(const std::filesystem::path& models_folder);
Scenario make_fuselage_walkin(const std::filesystem::path& models_folder);
Scenario make_bobbin_handheld(const std::filesystem::path& models_folder);
Scenario make_lab_turn(const std::filesystem::path& models_folder);
Scenario make_bobbin_robot(const std::filesystem::path& models_folder);
Scenario make_robot_route(const std::filesystem::path& models_folder);
Scenario make_blocks_approach(const std::filesystem::path& models_folder);
Scenario make_bobbin_insertion(const std::filesystem::path& models_folder);

}  // namespace vkloco::sensor
