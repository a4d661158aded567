#pragma once
// Poses that `vkloco map build` keeps in a map's metadata (slam::Map::metadata, text) for
// the tools that score a map against the ground truth of the sequence it was built from:
// a JSON array of the 16 numbers of the row-major 4x4 matrix, which JSON keeps exactly.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vkloco/error.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::cli {

// The map's frame in the ground truth's world.
inline constexpr const char* kGroundTruthTMap = "groundtruth_T_map";

// An object of the sequence's objects.txt in the ground truth's world.
inline std::string ground_truth_object_key(const std::string& name) { return "groundtruth_T_object." + name; }

// The 16 numbers of the pose's row-major 4x4 matrix, as the map commands' JSON prints
// poses and the metadata keeps them.
inline nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  std::vector<double> values;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) values.push_back(pose.matrix()(r, c));
  }
  return values;
}

inline void set_metadata_pose(slam::Map& map, const std::string& key, const Eigen::Isometry3d& pose) {
  map.metadata[key] = pose_json(pose).dump();
}

// The pose under `key`, none where the map has no such entry; vkloco::Error naming the key
// where the entry is not 16 numbers.
inline std::optional<Eigen::Isometry3d> metadata_pose(const slam::Map& map, const std::string& key) {
  const auto it = map.metadata.find(key);
  if (it == map.metadata.end()) return std::nullopt;
  const nlohmann::json values = nlohmann::json::parse(it->second, nullptr, false);
  if (!values.is_array() || values.size() != 16) throw Error("the map's metadata " + key + " is not 16 numbers");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!values[std::size_t(4 * r + c)].is_number()) throw Error("the map's metadata " + key + " is not 16 numbers");
      pose.matrix()(r, c) = values[std::size_t(4 * r + c)].get<double>();
    }
  }
  return pose;
}

}  // namespace vkloco::cli
