#pragma once
// What `vkloco view` shows, composed on the CPU into one RGBA8 image per frame: the
// colour-mapped depth and the RGB side by side, each object's model silhouette on top, and
// a strip with the depth legend and the objects' states. The window and the screenshot
// show the same image, so a screenshot taken in CI is what a user would have seen.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/render/depth_renderer.hpp"

namespace vkloco::cli::view {

// Row-major, 4 bytes per pixel, the top row first.
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

struct SceneOptions {
  std::filesystem::path sequence;
  // Tracked TUM trajectories (c_T_o per depth timestamp), one per object, named by the
  // file stem; empty: the sequence's ground truth (objects.txt).
  std::vector<std::filesystem::path> trajectories;
  std::filesystem::path models;  // <models>/<object name>.glb (or .gltf, .obj, .ply)
  std::optional<camera::Calibration> calibration;  // instead of the folder's calibration.json
  std::string device;                              // GPU selector for the silhouette renders
};

// One object's poses over the sequence and where they came from.
struct ObjectTrack {
  std::string name;
  std::vector<io::StampedPose> c_T_o;  // increasing timestamps
  bool tracked = false;                // from a tracker's trajectory, not ground truth
};

// The state of one object at one frame.
struct ObjectState {
  std::string name;
  std::optional<Eigen::Isometry3d> c_T_o;  // none when the object has no pose at the frame
};

class ViewScene {
 public:
  // Reads the sequence, the trajectories and the objects' models and prepares the renderer.
  // Throws vkloco::Error naming the input: a bad sequence folder, trajectory file or
  // model, an object without a model file, no GPU.
  static ViewScene open(const SceneOptions& options);

  std::size_t frame_count() const { return sequence_.depth.size(); }
  double timestamp_s(std::size_t frame) const { return sequence_.depth[frame].timestamp_s; }
  std::vector<ObjectState> object_states(std::size_t frame) const;
  bool tracked() const;

  // The composed view of depth frame `frame` (< frame_count()); every frame of a scene has
  // the same size.
  RgbaImage compose(std::size_t frame);

  // One line for a window title or a log: frame, time and each object's state.
  std::string describe(std::size_t frame) const;

 private:
  struct DepthRange {
    double near_m = 0.0;
    double far_m = 0.0;
  };

  ViewScene(io::Sequence sequence, std::vector<ObjectTrack> tracks, gpu::Context context,
            render::DepthRenderer renderer, std::vector<std::uint32_t> meshes);

  render::DepthFrame render_silhouettes(std::size_t frame) const;
  void draw_depth_panel(RgbaImage& canvas, const io::DepthImage& depth) const;
  void draw_rgb_panel(RgbaImage& canvas, std::size_t frame) const;
  void draw_rgb_outlines(RgbaImage& canvas, const render::DepthFrame& silhouettes) const;
  void draw_legend(RgbaImage& canvas, std::size_t frame) const;

  io::Sequence sequence_;
  std::vector<io::FramePair> pairs_;
  std::vector<ObjectTrack> tracks_;
  gpu::Context context_;
  render::DepthRenderer renderer_;
  std::vector<std::uint32_t> meshes_;  // renderer handle per track
  camera::RayTable depth_rays_;
  std::optional<camera::CameraModel<double>> color_camera_;  // with color_T_depth only
  int rgb_width_ = 0;  // of the RGB panel, scaled to the depth image's height; 0: no RGB
  std::optional<DepthRange> range_;
};

}  // namespace vkloco::cli::view
