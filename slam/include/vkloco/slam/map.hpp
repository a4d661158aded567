#pragma once
// The SLAM's map: keyframes with their ORB features, the 3-D map points those features
// observe, and the links between keyframes that the pose graph optimizes. Plain data: the
// SLAM (slam.hpp) builds and changes it, map_file.hpp stores it.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::slam {

// A keyframe's id, unique in a map.
using KeyframeId = std::int64_t;
// A map point's id, unique in a map; kNoPoint for none.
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

// A keyframe: the camera's pose in the map and the features seen from it.
struct Keyframe {
  KeyframeId id = 0;
  double timestamp_s = 0.0;
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();  // camera in the map
  Layer layer = Layer::prior;
  std::vector<Feature> features;
};

// A 3-D point of the map, seen by the features of one or more keyframes.
struct MapPoint {
  PointId id = 0;
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();
  Descriptor descriptor{};  // the observation's descriptor closest to all others
  Layer layer = Layer::prior;
  KeyframeId reference_keyframe = 0;  // the keyframe that created it
};

// Why two keyframes are linked.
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

// The enriched map's layers (paper III-C1; DESIGN.md, "SLAM"): built offline by `vkloco
// map`, in the map frame, which `map build` makes z-up with the floor at z = 0. The SLAM
// keeps them as it loaded them: tracking, optimize() and forget_temporary() never change
// them.

// The map's dense point cloud, fused from the keyframes' depth: one point per occupied
// voxel (the mean of the depth points in it), with a unit normal facing the cameras that
// saw it.
struct DenseCloud {
  double voxel_m = 0.0;  // the voxel's edge; 0 for an empty cloud
  std::vector<Eigen::Vector3f> points_w;
  std::vector<Eigen::Vector3f> normals_w;  // one per point
};

// The floor: the points x with normal_w . x + offset_m = 0, normal_w pointing up.
struct GroundPlane {
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
  double rms_m = 0.0;        // the inliers' distances to the plane
  std::int64_t inliers = 0;  // cloud points within the fit's threshold
  // The angle between normal_w and up from the IMU's gravity, where the mapping sequence
  // had imu.txt; unset where the floor alone gave the plane.
  std::optional<double> gravity_angle_rad;
};

// A machine's CAD model registered into the map (`vkloco map register`).
struct Machine {
  std::string name;   // unique in the map
  std::string model;  // the model's file, as it was given
  Eigen::Isometry3d map_T_machine = Eigen::Isometry3d::Identity();
  double fitness = 0.0;  // fraction of the model's visible surface samples with a map point near
  double rmse_m = 0.0;   // of the inlier correspondences
  // Of the pose's 6-vector (translation m, rotation rad, in the machine's frame), from the
  // final ICP's information.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

// What a waypoint is for: approaching the machine, a point on the way, or the insertion.
enum class WaypointKind : std::uint8_t { approach = 0, milestone = 1, insertion = 2 };

// "approach" / "milestone" / "insertion"; parse_waypoint_kind throws vkloco::Error listing
// the names for another one.
std::string_view to_string(WaypointKind kind);
// The kind called `name` (see to_string above).
WaypointKind parse_waypoint_kind(std::string_view name);

// An operator waypoint or target pose for the manipulated object, defined in a machine's
// frame and carried into the map's.
struct Waypoint {
  std::string machine;  // the Machine::name whose frame defines it
  std::string name;     // unique among the machine's waypoints
  WaypointKind kind = WaypointKind::milestone;
  Eigen::Isometry3d machine_T_waypoint = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d map_T_waypoint = Eigen::Isometry3d::Identity();
  double tolerance_m = 0.0;    // allowed distance of the object's position
  double tolerance_rad = 0.0;  // allowed angle of its orientation
};

// The layers `vkloco map` adds to a SLAM map: dense cloud, floor, machines, waypoints.
struct Enrichment {
  DenseCloud cloud;
  std::optional<GroundPlane> ground;
  std::vector<Machine> machines;    // in the order they were registered
  std::vector<Waypoint> waypoints;  // in mission order
};

// A SLAM map: keyframes, points, links, metadata and its enrichment (one SQLite file on
// disk, map_file.hpp).
struct Map {
  // The camera the features were detected in (their uv_px) and undistorted from (xy).
  camera::Intrinsics camera;
  std::vector<Keyframe> keyframes;  // ordered by id
  std::vector<MapPoint> points;     // ordered by id
  std::vector<Link> links;
  // Free-form facts about the map (source sequence, creation time, tool version), kept
  // with it.
  std::map<std::string, std::string> metadata;
  Enrichment enrichment;
};

}  // namespace vkloco::slam
