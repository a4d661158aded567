// Our calibration.json (DESIGN.md, "Data formats"): strict reading, where an unknown
// field is an error, and atomic writing that always reads back to the same calibration.

#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "json_fields.hpp"
#include "vkloco/number_text.hpp"
#include "rigid_transform.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"

namespace vkloco::camera {
namespace {

LensModel read_lens_model(const JsonField& field) {
  const std::string name = field.string();
  if (name == "pinhole") return LensModel::pinhole;
  if (name == "brown_conrady") return LensModel::brown_conrady;
  field.fail("\"pinhole\" or \"brown_conrady\"");
}

void read_distortion(const JsonField& field, Intrinsics& intrinsics) {
  const std::vector<double> k = field.member("k").numbers(6);
  std::copy(k.begin(), k.end(), intrinsics.k.begin());
  const std::vector<double> p = field.member("p").numbers(2);
  intrinsics.p1 = p[0];
  intrinsics.p2 = p[1];
  const std::vector<double> cod = field.member("cod").numbers(2);
  intrinsics.codx = cod[0];
  intrinsics.cody = cod[1];
  // The SDK reads a radius <= 1e-4 as "not estimated, use 1.7"; a calibration.json
  // states the radius it was made with, so such a value is a mistake here.
  const JsonField radius = field.member("metric_radius");
  intrinsics.metric_radius = radius.number();
  if (!(intrinsics.metric_radius > kUnsetMetricRadiusLimit))
    radius.fail("> " + number_text(kUnsetMetricRadiusLimit) + " (a normalized radius)");
}

Intrinsics read_intrinsics(const JsonField& field) {
  Intrinsics intrinsics;
  intrinsics.model = read_lens_model(field.member("model"));
  if (intrinsics.model == LensModel::pinhole) {
    field.require_known_members({"model", "width", "height", "fx", "fy", "cx", "cy"});
  } else {
    field.require_known_members({"model", "width", "height", "fx", "fy", "cx", "cy", "k", "p",
                                 "cod", "metric_radius"});
  }
  intrinsics.width = field.member("width").integer();
  intrinsics.height = field.member("height").integer();
  intrinsics.fx = field.member("fx").number();
  intrinsics.fy = field.member("fy").number();
  intrinsics.cx = field.member("cx").number();
  intrinsics.cy = field.member("cy").number();
  if (intrinsics.model == LensModel::brown_conrady) read_distortion(field, intrinsics);
  validate(intrinsics, field.path());
  return intrinsics;
}

Eigen::Isometry3d read_rigid_transform(const JsonField& field) {
  Eigen::Matrix4d matrix;
  const std::vector<JsonField> rows = field.elements(4, "rows");
  for (int r = 0; r < 4; ++r) {
    const std::vector<double> row = rows[r].numbers(4);
    for (int c = 0; c < 4; ++c) matrix(r, c) = row[c];
  }
  if (matrix.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) rows[3].fail("[0, 0, 0, 1]");
  return checked_rigid_transform(matrix.topLeftCorner<3, 3>(), matrix.topRightCorner<3, 1>(),
                                 field.path());
}

// The rules that reading enforces field by field, for a calibration built in code.
void check_calibration(const Calibration& calibration) {
  if (!(std::isfinite(calibration.depth_scale) && calibration.depth_scale > 0.0))
    throw Error("depth_scale must be > 0, got " + number_text(calibration.depth_scale));
  validate(calibration.depth, "depth");
  if (calibration.color) validate(*calibration.color, "color");
  if (calibration.color_T_depth) {
    if (!calibration.color) throw Error("color_T_depth is given but color is not");
    checked_rigid_transform(calibration.color_T_depth->linear(),
                            calibration.color_T_depth->translation(), "color_T_depth");
  }
  if (calibration.imu_T_depth) {
    checked_rigid_transform(calibration.imu_T_depth->linear(), calibration.imu_T_depth->translation(),
                            "imu_T_depth");
  }
}

Calibration read_document(const JsonField& root) {
  root.require_known_members({"depth_scale", "depth", "color", "color_T_depth", "imu_T_depth"});
  Calibration calibration;
  calibration.depth_scale = root.member("depth_scale").number();
  calibration.depth = read_intrinsics(root.member("depth"));
  if (const auto color = root.optional_member("color")) calibration.color = read_intrinsics(*color);
  if (const auto transform = root.optional_member("color_T_depth"))
    calibration.color_T_depth = read_rigid_transform(*transform);
  if (const auto transform = root.optional_member("imu_T_depth"))
    calibration.imu_T_depth = read_rigid_transform(*transform);
  check_calibration(calibration);
  return calibration;
}

using ordered_json = nlohmann::ordered_json;

ordered_json intrinsics_json(const Intrinsics& intrinsics) {
  ordered_json json;
  json["model"] = to_string(intrinsics.model);
  json["width"] = intrinsics.width;
  json["height"] = intrinsics.height;
  json["fx"] = intrinsics.fx;
  json["fy"] = intrinsics.fy;
  json["cx"] = intrinsics.cx;
  json["cy"] = intrinsics.cy;
  if (intrinsics.model == LensModel::brown_conrady) {
    json["k"] = intrinsics.k;
    json["p"] = {intrinsics.p1, intrinsics.p2};
    json["cod"] = {intrinsics.codx, intrinsics.cody};
    // Written resolved, so that the file reads back (it rejects the SDK's "unset" 0).
    json["metric_radius"] = effective_metric_radius(intrinsics);
  }
  return json;
}

ordered_json rigid_transform_json(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix4d& matrix = transform.matrix();
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({matrix(r, 0), matrix(r, 1), matrix(r, 2), matrix(r, 3)});
  return rows;
}

ordered_json calibration_json(const Calibration& calibration) {
  ordered_json json;
  json["depth_scale"] = calibration.depth_scale;
  json["depth"] = intrinsics_json(calibration.depth);
  if (calibration.color) json["color"] = intrinsics_json(*calibration.color);
  if (calibration.color_T_depth) json["color_T_depth"] = rigid_transform_json(*calibration.color_T_depth);
  if (calibration.imu_T_depth) json["imu_T_depth"] = rigid_transform_json(*calibration.imu_T_depth);
  return json;
}

// One field per line and arrays of numbers on one line, so that the file reads like the
// example in DESIGN.md; nlohmann's own indentation would put every number on a line.
void append_text(std::string& text, const ordered_json& json, const std::string& indent) {
  const bool nested = json.is_object() ||
                      (json.is_array() && !json.empty() && json.front().is_structured());
  if (!nested) {
    if (!json.is_array()) {
      text += json.dump();
      return;
    }
    text += "[";
    for (std::size_t i = 0; i < json.size(); ++i) text += (i ? ", " : "") + json[i].dump();
    text += "]";
    return;
  }
  const std::string inner = indent + "  ";
  text += json.is_object() ? "{\n" : "[\n";
  std::size_t i = 0;
  for (const auto& [key, value] : json.items()) {
    text += inner;
    if (json.is_object()) text += ordered_json(key).dump() + ": ";
    append_text(text, value, inner);
    text += ++i < json.size() ? ",\n" : "\n";
  }
  text += indent + (json.is_object() ? "}" : "]");
}

}  // namespace

Calibration read_calibration(const std::filesystem::path& path) {
  const nlohmann::json document = read_json_file(path);
  if (document.is_object() && document.contains("CalibrationInformation")) {
    throw Error(path.string() + ": this is an Azure Kinect calibration JSON, not a vkloco "
                "calibration.json; convert it with `vkloco calibration import --azure " +
                path.string() + " --mode wfov-2x2-binned --out calibration.json`");
  }
  return with_file_name(path, [&] { return read_document(JsonField(document, "")); });
}

void write_calibration(const Calibration& calibration, const std::filesystem::path& path) {
  std::string text;
  with_file_name(path, [&] {
    check_calibration(calibration);
    append_text(text, calibration_json(calibration), "");
  });
  files::write_file_atomically(path, text + "\n");
}

}  // namespace vkloco::camera
