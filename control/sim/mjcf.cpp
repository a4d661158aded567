#include "mjcf.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

namespace vkloco::sim {

namespace {

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream text;
  text.precision(10);
  text << v.x() << ' ' << v.y() << ' ' << v.z();
  return text.str();
}

std::string quaternion_text(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  std::ostringstream text;
  text.precision(12);
  text << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return text.str();
}

// A cylinder along the bobbin's axle between y0 and y1.
void write_axial_cylinder(std::ostringstream& xml, const char* name, double radius_m, double y0, double y1) {
  xml << "      <geom name=\"" << name << "\" type=\"cylinder\" size=\"" << radius_m << "\" fromto=\"0 " << y0
      << " 0 0 " << y1 << " 0\"/>\n";
}

}  // namespace

std::string bobbin_mjcf(const BobbinSpec& spec, const BobbinBuild& build) {
  std::ostringstream xml;
  xml.precision(10);
  const double half_span_m = spec.rim_centre_y_m + 0.5 * spec.rim_thickness_m;
  const double r = spec.winding_radius_m;
  const double axial_inertia = 0.5 * spec.mass_kg * r * r;
  const double cross_inertia = spec.mass_kg * (3.0 * r * r + 4.0 * half_span_m * half_span_m) / 12.0;
  xml << "    <body name=\"" << kBobbinBody << "\" pos=\"" << vector_text(build.lab_T_bobbin.translation())
      << "\" quat=\"" << quaternion_text(build.lab_T_bobbin.linear()) << "\">\n"
      << "      <freejoint/>\n"
      << "      <inertial pos=\"0 0 0\" mass=\"" << spec.mass_kg << "\" diaginertia=\""
      << vector_text({cross_inertia, axial_inertia, cross_inertia}) << "\"/>\n";
  const double c = spec.rim_centre_y_m;
  const double rim = 0.5 * spec.rim_thickness_m;
  const double hub = 0.5 * spec.hub_thickness_m;
  write_axial_cylinder(xml, "rim_left", build.left_rim_radius_m, c - rim, c + rim);
  write_axial_cylinder(xml, "rim_right", build.right_rim_radius_m, -c - rim, -c + rim);
  write_axial_cylinder(xml, "hub_left", spec.hub_radius_m, c - hub, c + hub);
  write_axial_cylinder(xml, "hub_right", spec.hub_radius_m, -c - hub, -c + hub);
  write_axial_cylinder(xml, "axle", spec.axle_radius_m, -spec.axle_half_length_m, spec.axle_half_length_m);
  xml << "    </body>\n";
  return xml.str();
}

namespace {

// The wheelbarrow's frame shapes, in its frame, before they are written with one density.
struct FrameBox {
  std::string name;
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;  // columns: the box's x, y, z in the wheelbarrow's frame
  Eigen::Vector3d half_size_m;
  double volume_m3() const { return 8.0 * half_size_m.prod(); }
};

struct FrameCapsule {
  std::string name;
  Eigen::Vector3d from;
  Eigen::Vector3d to;
  double volume_m3(double radius_m) const {
    return std::numbers::pi * radius_m * radius_m * ((to - from).norm() + 4.0 / 3.0 * radius_m);
  }
};

// A tray wall facing `outward` (a horizontal unit vector): its outer face on the line from
// the bottom's edge, bottom_offset_m from the tray's centre line, to the rim's edge,
// rim_offset_m from it; as wide as the mean of its bottom and rim edges (its corners then
// stand a few cm short of the rim's corners and over the bottom's, within the trough's hull).
FrameBox tray_wall(const WheelbarrowSpec& w, const std::string& name, const Eigen::Vector3d& outward,
                   double bottom_offset_m, double rim_offset_m, double bottom_edge_m, double rim_edge_m) {
  const Eigen::Vector3d centre_line(w.tray_centre_x_m, 0.0, 0.0);
  const Eigen::Vector3d bottom = centre_line + bottom_offset_m * outward + w.tray_bottom_z_m * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d rim = centre_line + rim_offset_m * outward + w.tray_rim_z_m * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_slope = (rim - bottom).normalized();
  const Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(outward);
  const Eigen::Vector3d out_of_wall = along.cross(up_slope);  // outward and down, normal to the wall
  Eigen::Matrix3d axes;
  axes << along, up_slope, out_of_wall;
  const double half_thickness_m = 0.5 * w.tray_wall_thickness_m;
  return {name, 0.5 * (bottom + rim) - half_thickness_m * out_of_wall, axes,
          {0.25 * (bottom_edge_m + rim_edge_m), 0.5 * (rim - bottom).norm(), half_thickness_m}};
}

std::vector<FrameBox> frame_boxes(const WheelbarrowSpec& w) {
  const double t = w.tray_wall_thickness_m;
  std::vector<FrameBox> boxes{
      {"wheelbarrow/tray_bottom",
       {w.tray_centre_x_m, 0.0, w.tray_bottom_z_m - 0.5 * t},
       Eigen::Matrix3d::Identity(),
       {0.5 * w.tray_bottom_length_m, 0.5 * w.tray_bottom_width_m, 0.5 * t}},
      tray_wall(w, "wheelbarrow/tray_front", Eigen::Vector3d::UnitX(), 0.5 * w.tray_bottom_length_m,
                0.5 * w.tray_rim_length_m, w.tray_bottom_width_m, w.tray_rim_width_m),
      tray_wall(w, "wheelbarrow/tray_back", -Eigen::Vector3d::UnitX(), 0.5 * w.tray_bottom_length_m,
                0.5 * w.tray_rim_length_m, w.tray_bottom_width_m, w.tray_rim_width_m),
      tray_wall(w, "wheelbarrow/tray_left", Eigen::Vector3d::UnitY(), 0.5 * w.tray_bottom_width_m,
                0.5 * w.tray_rim_width_m, w.tray_bottom_length_m, w.tray_rim_length_m),
      tray_wall(w, "wheelbarrow/tray_right", -Eigen::Vector3d::UnitY(), 0.5 * w.tray_bottom_width_m,
                0.5 * w.tray_rim_width_m, w.tray_bottom_length_m, w.tray_rim_length_m),
  };
  for (const auto& [side, sign] : {std::pair{"left", 1.0}, std::pair{"right", -1.0}}) {
    boxes.push_back({std::string("wheelbarrow/foot_") + side,
                     {w.foot_x_m, sign * w.foot_y_m, 0.5 * w.foot_height_m},
                     Eigen::Matrix3d::Identity(),
                     {0.5 * w.foot_length_m, 0.5 * w.foot_width_m, 0.5 * w.foot_height_m}});
  }
  return boxes;
}

std::vector<FrameCapsule> frame_capsules(const WheelbarrowSpec& w) {
  std::vector<FrameCapsule> capsules;
  for (const auto& [side, sign] : {std::pair{"left", 1.0}, std::pair{"right", -1.0}}) {
    const Eigen::Vector3d grip_end(w.grip_end_x_m, sign * w.grip_y_m, w.grip_z_m);
    const Eigen::Vector3d grip_start(w.grip_start_x_m, sign * w.grip_y_m, w.grip_z_m);
    const Eigen::Vector3d fork(w.wheel_x_m, sign * w.fork_y_m, w.wheel_radius_m);
    const double along = (w.leg_top_x_m - grip_start.x()) / (fork.x() - grip_start.x());
    // The leg stands on its foot rather than reaching the floor beside it.
    const Eigen::Vector3d leg_bottom(w.foot_x_m, sign * w.foot_y_m, w.foot_height_m + w.tube_radius_m);
    capsules.push_back({std::string("wheelbarrow/grip_") + side, grip_end, grip_start});
    capsules.push_back({std::string("wheelbarrow/tube_") + side, grip_start, fork});
    capsules.push_back({std::string("wheelbarrow/leg_") + side, leg_bottom, grip_start + along * (fork - grip_start)});
  }
  return capsules;
}

}  // namespace

std::string wheelbarrow_mjcf(const WheelbarrowSpec& spec, const Eigen::Isometry3d& lab_T_wheelbarrow) {
  const std::vector<FrameBox> boxes = frame_boxes(spec);
  const std::vector<FrameCapsule> capsules = frame_capsules(spec);
  double frame_volume_m3 = 0.0;
  for (const FrameBox& box : boxes) frame_volume_m3 += box.volume_m3();
  for (const FrameCapsule& capsule : capsules) frame_volume_m3 += capsule.volume_m3(spec.tube_radius_m);
  const double density = (spec.mass_kg - spec.wheel_mass_kg) / frame_volume_m3;
  std::ostringstream xml;
  xml.precision(10);
  xml << "    <body name=\"" << kWheelbarrowBody << "\" pos=\"" << vector_text(lab_T_wheelbarrow.translation())
      << "\" quat=\"" << quaternion_text(lab_T_wheelbarrow.linear()) << "\">\n"
      << "      <freejoint/>\n";
  for (const FrameBox& box : boxes) {
    xml << "      <geom name=\"" << box.name << "\" type=\"box\" size=\"" << vector_text(box.half_size_m)
        << "\" pos=\"" << vector_text(box.centre) << "\" quat=\"" << quaternion_text(box.axes) << "\" density=\""
        << density << "\"/>\n";
  }
  for (const FrameCapsule& capsule : capsules) {
    xml << "      <geom name=\"" << capsule.name << "\" type=\"capsule\" size=\"" << spec.tube_radius_m
        << "\" fromto=\"" << vector_text(capsule.from) << ' ' << vector_text(capsule.to) << "\" density=\"" << density
        << "\"/>\n";
  }
  const double half_width_m = 0.5 * spec.wheel_width_m;
  xml << "      <body name=\"wheelbarrow/wheel\" pos=\"" << spec.wheel_x_m << " 0 " << spec.wheel_radius_m << "\">\n"
      << "        <joint name=\"" << kWheelbarrowAxle << "\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "        <geom name=\"wheelbarrow/wheel\" type=\"cylinder\" size=\"" << spec.wheel_radius_m << "\" fromto=\"0 "
      << -half_width_m << " 0 0 " << half_width_m << " 0\" mass=\"" << spec.wheel_mass_kg << "\"/>\n"
      << "      </body>\n"
      << "    </body>\n";
  return xml.str();
}

std::string world_mjcf(const WorldSpec& spec, const FrictionSpec& friction, const std::vector<StaticBox>& boxes,
                       const std::string& object_body) {
  std::ostringstream xml;
  xml.precision(10);
  // Elliptic friction cones: the torsional and rolling friction of a rim skidding through a
  // turn and rolling to a stop are then bounded together with its sliding friction.
  // condim 6 everywhere: sliding, torsional and rolling friction on every contact.
  xml << "<mujoco model=\"vkloco_world\">\n"
      << "  <option timestep=\"" << spec.time_step_s << "\" gravity=\"0 0 -9.81\" cone=\"elliptic\"/>\n"
      << "  <default>\n"
      << "    <geom condim=\"6\" friction=\"" << friction.sliding << ' ' << friction.torsional_m << ' '
      << friction.rolling_m << "\"/>\n"
      << "  </default>\n"
      << "  <worldbody>\n"
      << "    <geom name=\"" << kFloorGeom << "\" type=\"plane\" size=\"0 0 1\"/>\n";
  for (const StaticBox& box : boxes) {
    xml << "    <geom name=\"" << box.name() << "\" type=\"box\" size=\"" << vector_text(box.half_size_m)
        << "\" pos=\"" << vector_text(box.lab_T_box.translation()) << "\" quat=\""
        << quaternion_text(box.lab_T_box.linear()) << "\"/>\n";
  }
  xml << object_body << "  </worldbody>\n</mujoco>\n";
  return xml.str();
}

}  // namespace vkloco::sim
