#include "mjcf.hpp"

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

void write_bobbin(std::ostringstream& xml, const BobbinSpec& spec, const BobbinBuild& build) {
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
}

}  // namespace

std::string world_mjcf(const WorldSpec& spec, const FrictionSpec& friction, const BobbinBuild& bobbin,
                       const std::vector<StaticBox>& boxes) {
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
  write_bobbin(xml, spec.bobbin, bobbin);
  xml << "  </worldbody>\n</mujoco>\n";
  return xml.str();
}

}  // namespace vkloco::sim
