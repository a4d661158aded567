#pragma once
// The SLAM's map: keyframes with their ORB features, the 3-D map points those features
// observe, and the links between keyframes that the pose graph optimizes. Plain data: the
// SLAM (slam.hpp) builds and changes it, map_file.hpp stores it.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::slam {

using KeyframeId = std::int64_t;
using PointId = std::int64_t;
inline constexpr PointId kNoPoint = -1;

// Where a keyframe or map point belongs. Mapping builds `prior` (the map that is saved
// and later loaded); mapping-while-localizing keeps the loaded prior fixed and adds
// `temporary` keyframes and points, which forget_temporary() drops.
enum class Layer : std::uint8_t { prior = 0, temporary = 1 };

// "prior" / "temporary", as maps and summaries name the layers.
std::string_view to_string(Layer layer);

// An ORB 256-bit descriptor.
using Descriptor = std::array<std::uint8_t, 32>;

// One ORB feature of a keyframe.
struct Feature {
  Eigen::Vector2f uv_px;   // detected pixel in the (possibly distorted) feature image
  Eigen::Vector2f xy;      // undistorted normalized ray (x/z, y/z)
  float depth_m = 0.0f;    // z in the camera at the feature; 0 = no depth (no 3-D point)
  std::int32_t octave = 0;  // pyramid level it was detected on
  float angle_deg = 0.0f;   // ORB orientation
  Descriptor descriptor{};
  PointId point = kNoPoint;  // the map point it observes, if any
};

struct Keyframe {
  KeyframeId id = 0;
  double timestamp_s = 0.0;
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();  // camera in the map
  Layer layer = Layer::prior;
  std::vector<Feature> features;
};

struct MapPoint {
  PointId id = 0;
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();
  Descriptor descriptor{};  // the observation's descriptor closest to all others
  Layer layer = Layer::prior;
  KeyframeId reference_keyframe = 0;  // the keyframe that created it
};

enum class LinkKind : std::uint8_t {
  neighbour = 0,  // consecutive keyframes of one tracking run
  loop = 1,       // a verified loop closure
  layer = 2,      // a temporary keyframe tied to the prior map it was tracked against
};

// "neighbour" / "loop" / "layer".
std::string_view to_string(LinkKind kind);

// A relative-pose constraint between two keyframes: from_T_to measured, with its weight.
struct Link {
  KeyframeId from = 0;
  KeyframeId to = 0;
  LinkKind kind = LinkKind::neighbour;
  Eigen::Isometry3d from_T_to = Eigen::Isometry3d::Identity();
  // Information (inverse covariance) of the 6-vector (translation m, rotation rad, in
  // `from`'s frame).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
};

struct Map {
  // The camera the features were detected in (their uv_px) and undistorted from (xy).
  camera::Intrinsics camera;
  std::vector<Keyframe> keyframes;  // ordered by id
  std::vector<MapPoint> points;     // ordered by id
  std::vector<Link> links;
  // Free-form facts about the map (source sequence, creation time, tool version), kept
  // with it; the enriched map's later layers add their own tables.
  std::map<std::string, std::string> metadata;
};

}  // namespace vkloco::slam
