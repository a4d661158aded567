#pragma once
// The world's MuJoCo model as MJCF text (internal to vkloco_sim).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vkloco/sim/scene.hpp"
#include "vkloco/sim/world.hpp"

namespace vkloco::sim {

// The bobbin as built: its rims' radii (one smaller when worn) and its start pose.
struct BobbinBuild {
  double left_rim_radius_m = 0.0;  // the rim at +y
  double right_rim_radius_m = 0.0;
  Eigen::Isometry3d lab_T_bobbin = Eigen::Isometry3d::Identity();
};

inline constexpr const char* kFloorGeom = "floor";
inline constexpr const char* kBobbinBody = "bobbin";
inline constexpr const char* kWheelbarrowBody = "wheelbarrow";
inline constexpr const char* kWheelbarrowAxle = "wheelbarrow/axle";  // the wheel's hinge

// The bobbin as a free body with its rims, hubs and axle as cylinders and a full bobbin's
// inertia.
std::string bobbin_mjcf(const BobbinSpec& spec, const BobbinBuild& build);
// The wheelbarrow as a free body at lab_T_wheelbarrow (WheelbarrowSpec's shapes, the frame's
// mass at one density over them), its wheel a child body on a hinge about y.
std::string wheelbarrow_mjcf(const WheelbarrowSpec& spec, const Eigen::Isometry3d& lab_T_wheelbarrow);

// The MJCF: options, the floor plane, every static box as a geom named box.name(), and the
// object's body (bobbin_mjcf or wheelbarrow_mjcf).
std::string world_mjcf(const WorldSpec& spec, const FrictionSpec& friction, const std::vector<StaticBox>& boxes,
                       const std::string& object_body);

}  // namespace vkloco::sim
