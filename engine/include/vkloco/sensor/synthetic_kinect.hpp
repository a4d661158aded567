#pragma once
// A synthetic Azure Kinect: renders a scene of posed models through a depth calibration
// (default WFOV 2x2 binned) with the sensor's measurement errors (depth_noise.hpp), and
// through its colour camera (own intrinsics, distortion, extrinsic color_T_depth). Every
// frame carries its ground truth: the camera in the world and each named object in the
// depth camera. Frames are a pure function of (seed, frame index, poses).
//
// Depth comes from one of two sources. The GPU render is the tracker's own renderer
// (per-vertex distortion, so models must be subdivided for the lens): fast, but a bias
// shared by the renderer and the tracker cancels in any accuracy measured on it. The CPU
// ray-cast intersects every pixel's exact ray (camera::RayTable, the unprojection of the
// calibration's model) with the models as they are, unsubdivided: slower, and independent
// of the tracker's rendering.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/mesh/mesh.hpp"
#include "vkloco/sensor/color_renderer.hpp"
#include "vkloco/sensor/depth_noise.hpp"

namespace vkloco::sensor {

// Where the synthetic depth comes from.
enum class DepthSource {
  gpu_render,  // render::DepthRenderer of the models given for rendering
  ray_cast,    // render::ray_cast of the exact models, on the CPU
};

// The synthetic sensor's noise, seed, depth source and colour rendering.
struct SensorOptions {
  DepthNoiseOptions noise;
  std::uint64_t seed = 0;
  DepthSource depth_source = DepthSource::gpu_render;
  // CPU threads of the ray-cast source, 0: one per hardware thread. Any count gives the
  // same bytes.
  unsigned ray_cast_threads = 0;
  // Render the colour camera; needs the calibration's color and color_T_depth. Colour is
  // always the GPU render of the models given for rendering, whatever the depth source.
  bool color = true;
  ColorRenderOptions color_render;
  // Direction towards the scene's distant light in the world (z up: from above).
  Eigen::Vector3d light_w{0.3, 0.5, 1.0};
};

// A model in the world for one frame. Objects with a name are reported in the frame's
// ground truth (static machines too); unnamed ones (hands, the lab) are scenery.
struct Placement {
  std::uint32_t model = 0;  // from SyntheticKinect::add_model()
  Eigen::Isometry3d w_T_o = Eigen::Isometry3d::Identity();
  std::string name;
};

// One instant of the colour camera's exposure: where the depth camera and the scene are.
struct ColorInstant {
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();  // depth camera in world
  std::vector<Placement> scene;
};

// An object's ground truth in one frame.
struct ObjectTruth {
  std::string name;
  Eigen::Isometry3d c_T_o;  // in the depth camera
};

// One synthetic frame: depth, optional colour, and their ground truth.
struct SensorFrame {
  std::uint64_t index = 0;
  io::DepthImage depth;               // measured, units of the calibration's depth_scale
  std::optional<io::ColorImage> rgb;  // RGB8 of the colour camera
  std::vector<float> exact_depth_m;   // the noiseless depth source, metres along z, 0 = nothing
  Eigen::Isometry3d w_T_c;            // depth camera in world
  std::vector<ObjectTruth> objects;
};

// The synthetic Azure Kinect: frames of posed models with the sensor's errors.
class SyntheticKinect {
 public:
  // Set-up for one calibration. Throws vkloco::Error for invalid options or when colour
  // is asked for and the calibration has no colour camera or no color_T_depth.
  static SyntheticKinect create(const gpu::Context& context, const camera::Calibration& calibration,
                                const SensorOptions& options = {});

  // Adds a model (all its meshes, for depth and colour) and returns its handle;
  // vkloco::Error for an invalid model. Both depth sources use `model` as it is.
  std::uint32_t add_model(const mesh::Model& model);
  // The same, with two forms of one surface: `rendered` (subdivided for the lens) is what
  // the GPU draws, the depth of the gpu_render source and the colour; `exact` (e.g. as
  // loaded from its file) is what the ray_cast source's rays hit.
  std::uint32_t add_model(const mesh::Model& rendered, const mesh::Model& exact);

  // Renders (or ray-casts) frame `index` with the depth camera at w_T_c; the same index,
  // poses and seed always give the same bytes. The colour image is taken at the same
  // instant, or, when `color_exposure` is given, is the mean in linear light of colour
  // renders at each of its instants: the motion blur of a colour camera whose exposure
  // those instants sample, at a time of its own (a Kinect v1's colour and depth are not
  // synchronized). vkloco::Error for an exposure given without a colour camera.
  SensorFrame capture(std::uint64_t index, const Eigen::Isometry3d& w_T_c, std::span<const Placement> scene,
                      std::span<const ColorInstant> color_exposure = {});

  // The calibration it renders through.
  const camera::Calibration& calibration() const;
  // The options it was made with.
  const SensorOptions& options() const;

  ~SyntheticKinect();
  // Movable, not copyable: it owns GPU renderers.
  SyntheticKinect(SyntheticKinect&&) noexcept;
  SyntheticKinect& operator=(SyntheticKinect&&) noexcept;  // the same by assignment

 private:
  struct State;
  explicit SyntheticKinect(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::sensor
