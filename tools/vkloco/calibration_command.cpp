// `vkloco calibration`: import an Azure Kinect calibration and inspect calibration files.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/camera/ray_table.hpp"

namespace vkloco::cli {
namespace {

struct ImportOptions {
  std::string azure_json;
  std::string depth_mode = "wfov-2x2-binned";
  std::string color_resolution;
  std::string out;
};

struct ShowOptions {
  std::string file;
};

int import_calibration(const ImportOptions& o) {
  const std::optional<camera::ColorResolution> color =
      o.color_resolution.empty() ? std::nullopt
                                 : std::optional(camera::parse_color_resolution(o.color_resolution));
  const camera::Calibration calibration = camera::import_azure_kinect_calibration(
      o.azure_json, camera::parse_depth_mode(o.depth_mode), color);
  camera::write_calibration(calibration, o.out);
  std::printf("wrote %s: depth %s %dx%d fx %.3f fy %.3f cx %.3f cy %.3f%s\n", o.out.c_str(),
              o.depth_mode.c_str(), calibration.depth.width, calibration.depth.height,
              calibration.depth.fx, calibration.depth.fy, calibration.depth.cx, calibration.depth.cy,
              calibration.color ? (", colour " + o.color_resolution).c_str() : "");
  return 0;
}

// Half-angle of view along +x from the principal point, from the unprojected edge pixel.
double half_fov_deg(const camera::RayTable& rays, const camera::Intrinsics& in) {
  const int v = int(std::lround(in.cy));
  for (int u = in.width - 1; u >= 0; --u) {
    if (const auto ray = rays.ray(u, v)) return std::atan(double(ray->x())) * 180.0 / M_PI;
  }
  return 0.0;
}

nlohmann::json describe(const camera::Intrinsics& in) {
  const camera::RayTable rays(in);
  const double share = double(rays.valid_pixel_count()) / double(in.width * in.height);
  return {{"model", camera::to_string(in.model)}, {"width", in.width}, {"height", in.height},
          {"fx", in.fx}, {"fy", in.fy}, {"cx", in.cx}, {"cy", in.cy},
          {"valid_pixel_share", share}, {"half_fov_x_deg", half_fov_deg(rays, in)}};
}

int show_calibration(const ShowOptions& o, const GlobalOptions& global) {
  const camera::Calibration c = camera::read_calibration(o.file);
  nlohmann::json out{{"file", o.file}, {"depth_scale", c.depth_scale}, {"depth", describe(c.depth)}};
  if (c.color) out["color"] = describe(*c.color);
  if (c.color_T_depth) out["baseline_m"] = c.color_T_depth->translation().norm();
  if (c.imu_T_depth) out["imu_offset_m"] = c.imu_T_depth->translation().norm();
  if (global.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("%s: depth_scale %g m per unit\n", o.file.c_str(), c.depth_scale);
  for (const char* camera_name : {"depth", "color"}) {
    if (!out.contains(camera_name)) continue;
    const auto& d = out[camera_name];
    std::printf("  %-5s %s %dx%d  fx %.3f fy %.3f cx %.3f cy %.3f  valid pixels %.1f %%  half FoV (x) %.1f deg\n",
                camera_name, d["model"].get<std::string>().c_str(), d["width"].get<int>(),
                d["height"].get<int>(), d["fx"].get<double>(), d["fy"].get<double>(),
                d["cx"].get<double>(), d["cy"].get<double>(), 100.0 * d["valid_pixel_share"].get<double>(),
                d["half_fov_x_deg"].get<double>());
  }
  if (c.color_T_depth) std::printf("  colour-depth baseline %.1f mm\n", 1000.0 * out["baseline_m"].get<double>());
  if (c.imu_T_depth) std::printf("  IMU %.1f mm from the depth camera\n", 1000.0 * out["imu_offset_m"].get<double>());
  return 0;
}

}  // namespace

void add_calibration_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* cmd = app.add_subcommand("calibration", "Import and inspect camera calibrations");
  cmd->require_subcommand(1);

  auto import_options = std::make_shared<ImportOptions>();
  CLI::App* import = cmd->add_subcommand(
      "import", "Convert an Azure Kinect calibration JSON (as k4arecorder stores it) to calibration.json");
  import->add_option("--azure", import_options->azure_json, "Azure Kinect calibration JSON")->required();
  import->add_option("--mode", import_options->depth_mode,
                     "depth mode: wfov-2x2-binned, wfov-unbinned, nfov-2x2-binned, nfov-unbinned, passive-ir")
      ->capture_default_str();
  import->add_option("--color", import_options->color_resolution,
                     "also import the colour camera at 720p, 1080p, 1440p, 1536p, 2160p or 3072p");
  import->add_option("--out", import_options->out, "calibration.json to write")->required();
  import->callback([&run, import_options] { run = [import_options] { return import_calibration(*import_options); }; });

  auto show_options = std::make_shared<ShowOptions>();
  CLI::App* show = cmd->add_subcommand("show", "Print a calibration.json's cameras, valid pixels and field of view");
  show->add_option("file", show_options->file, "calibration.json")->required();
  show->callback([&run, &global, show_options] {
    run = [&global, show_options] { return show_calibration(*show_options, global); };
  });
}

}  // namespace vkloco::cli
