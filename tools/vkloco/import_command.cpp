// `vkloco import redwood`: a Redwood / Open3D RGB-D folder (colour images, 16-bit depth
// PNGs, a pinhole intrinsics JSON and a trajectory .log) as a vkloco sequence folder, the
// layout in which the ICL-NUIM micro cut (shared/data/icl_livingroom1_micro) is scored: RGB
// as PNG, stamps start + i / fps, a pinhole calibration.json and groundtruth.txt from the
// .log.
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/io/trajectory.hpp"

namespace vkloco::cli {
namespace {

namespace fs = std::filesystem;

struct RedwoodOptions {
  std::string images;
  std::string depth;
  std::string log;
  std::string intrinsics;
  std::string out;
  double depth_scale = 0.001;
  double start_s = 1.0;
  double fps = 30.0;
  int frames = 0;
  bool zero_central_third = false;
  bool overwrite = false;
};

// The image files of a folder with one of `extensions`, sorted by name (Redwood numbers its
// frames 00000, 00001, ...).
std::vector<fs::path> image_files(const std::string& folder, const std::vector<std::string>& extensions,
                                  const char* option) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw Error(std::string(option) + " " + folder + ": no such folder");
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (entry.is_regular_file() && std::find(extensions.begin(), extensions.end(), extension) != extensions.end()) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(std::string(option) + " " + folder + ": no image files in the folder");
  return files;
}

// Open3D's PinholeCameraIntrinsic JSON: width, height and a column-major 3x3 matrix.
camera::Intrinsics read_open3d_intrinsics(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": no such intrinsics file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": malformed JSON: " + e.what());
  }
  const auto number = [&](const nlohmann::json& value, const std::string& name) {
    if (!value.is_number()) throw Error(path + ": " + name + " must be a number, got " + value.dump());
    return value.get<double>();
  };
  if (!j.is_object() || !j.contains("width") || !j.contains("height") || !j.contains("intrinsic_matrix")) {
    throw Error(path + ": expected Open3D's camera intrinsics JSON with width, height and intrinsic_matrix");
  }
  const nlohmann::json& k = j["intrinsic_matrix"];
  if (!k.is_array() || k.size() != 9) {
    throw Error(path + ": intrinsic_matrix must have 9 numbers (column-major 3x3), got " + k.dump());
  }
  camera::Intrinsics intrinsics{.model = camera::LensModel::pinhole,
                                .width = int(number(j["width"], "width")),
                                .height = int(number(j["height"], "height")),
                                .fx = number(k[0], "intrinsic_matrix[0]"),
                                .fy = number(k[4], "intrinsic_matrix[4]"),
                                .cx = number(k[6], "intrinsic_matrix[6]"),
                                .cy = number(k[7], "intrinsic_matrix[7]")};
  camera::validate(intrinsics, path);
  return intrinsics;
}

io::ColorImage read_color_image(const fs::path& path) {
  const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw Error(path.string() + ": cannot read the colour image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  io::ColorImage image{.width = rgb.cols, .height = rgb.rows, .channels = 3, .pixels = {}};
  image.pixels.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return image;
}

int run_import_redwood(const RedwoodOptions& o) {
  if (!(o.depth_scale > 0.0)) throw Error("--depth-scale must be > 0 metres per unit");
  if (!(o.fps > 0.0)) throw Error("--fps must be > 0");
  if (o.frames < 0) throw Error("--frames must be >= 0 (0: all), got " + std::to_string(o.frames));
  const std::vector<fs::path> images = image_files(o.images, {".jpg", ".jpeg", ".png"}, "--images");
  const std::vector<fs::path> depths = image_files(o.depth, {".png"}, "--depth");
  if (images.size() != depths.size()) {
    throw Error("--images " + o.images + " has " + std::to_string(images.size()) + " images, --depth " + o.depth +
                " has " + std::to_string(depths.size()) + "; Redwood pairs them by order");
  }
  const std::vector<Eigen::Isometry3d> poses = io::read_redwood_log(o.log);
  if (poses.size() < images.size()) {
    throw Error(o.log + ": " + std::to_string(poses.size()) + " poses for " + std::to_string(images.size()) + " frames");
  }
  camera::Calibration calibration{.depth_scale = o.depth_scale, .depth = read_open3d_intrinsics(o.intrinsics)};
  const std::size_t frames = o.frames == 0 ? images.size() : std::min(images.size(), std::size_t(o.frames));
  io::SequenceWriter writer = io::SequenceWriter::create(o.out, calibration, {.overwrite = o.overwrite});
  const Progress progress("import", int(frames));
  const auto start = std::chrono::steady_clock::now();
  std::size_t zeroed = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    const double timestamp = o.start_s + double(f) / o.fps;
    io::DepthImage depth = io::read_depth_png(depths[f]);
    if (depth.width != calibration.depth.width || depth.height != calibration.depth.height) {
      throw Error(depths[f].string() + ": the depth image is " + std::to_string(depth.width) + "x" +
                  std::to_string(depth.height) + ", the intrinsics' camera " + std::to_string(calibration.depth.width) +
                  "x" + std::to_string(calibration.depth.height));
    }
    if (o.zero_central_third) {
      // A band of all rows: what a large object in the middle of the view hides.
      const int begin = depth.width / 3, end = 2 * depth.width / 3;
      for (int v = 0; v < depth.height; ++v) {
        for (int u = begin; u < end; ++u) {
          std::uint16_t& d = depth.pixels[std::size_t(v) * std::size_t(depth.width) + std::size_t(u)];
          zeroed += d != 0 ? 1 : 0;
          d = 0;
        }
      }
    }
    writer.add_depth(timestamp, depth);
    writer.add_rgb(timestamp, read_color_image(images[f]));
    writer.add_groundtruth(timestamp, poses[f]);
    progress.frame_done(int(f + 1), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  writer.finish();
  std::printf("imported %zu frames (%dx%d, fx %.1f fy %.1f cx %.1f cy %.1f) into %s%s, %.1f MB\n", frames,
              calibration.depth.width, calibration.depth.height, calibration.depth.fx, calibration.depth.fy,
              calibration.depth.cx, calibration.depth.cy, o.out.c_str(),
              o.zero_central_third ? (", the central third of the columns zeroed (" + std::to_string(zeroed) +
                                      " depth pixels)").c_str()
                                   : "",
              double(writer.bytes_written()) / 1e6);
  return 0;
}

}  // namespace

void add_import_command(CLI::App& app, const GlobalOptions&, Run& run) {
  CLI::App* import = app.add_subcommand("import", "Convert other RGB-D dataset layouts into sequence folders");
  import->require_subcommand(1);
  auto o = std::make_shared<RedwoodOptions>();
  CLI::App* redwood = import->add_subcommand(
      "redwood", "A Redwood / Open3D folder (colour images, depth PNGs, intrinsics JSON, trajectory .log)");
  redwood->footer(
      "Frame i of --images and --depth (sorted by name) and pose i of the .log (world_T_camera) become a\n"
      "frame stamped START + i / FPS with RGB as PNG, the depth as it is (or with its central third of\n"
      "columns zeroed), and groundtruth.txt; calibration.json is the pinhole of --intrinsics (Open3D's\n"
      "PinholeCameraIntrinsic JSON) with --depth-scale.");
  redwood->add_option("--images", o->images, "folder of colour images (JPEG or PNG)")->required();
  redwood->add_option("--depth", o->depth, "folder of 16-bit depth PNGs")->required();
  redwood->add_option("--log", o->log, "trajectory in Redwood's .log format")->required();
  redwood->add_option("--intrinsics", o->intrinsics, "Open3D camera intrinsics JSON")->required();
  redwood->add_option("--out", o->out, "sequence folder to write")->required();
  redwood->add_option("--depth-scale", o->depth_scale, "metres per depth unit")->capture_default_str();
  redwood->add_option("--start", o->start_s, "timestamp of the first frame, s")->capture_default_str();
  redwood->add_option("--fps", o->fps, "frame rate the stamps follow")->capture_default_str();
  redwood->add_option("--frames", o->frames, "import only the first N frames (0: all)")->capture_default_str();
  redwood->add_flag("--zero-central-third", o->zero_central_third,
                    "zero the central third of the columns of every depth image (a band over all rows)");
  redwood->add_flag("--overwrite", o->overwrite, "replace a sequence in a non-empty folder");
  redwood->callback([&run, o] { run = [o] { return run_import_redwood(*o); }; });
}

}  // namespace vkloco::cli
