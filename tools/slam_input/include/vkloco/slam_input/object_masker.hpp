#pragma once
// Hides modelled objects from the SLAM (the paper's section III-C): each object's model is
// rendered at its pose in the depth camera (c_T_o, as `vkloco track` writes it) into an id
// image with the distorted depth renderer, the ids are dilated by a margin (mask::
// object_mask) and the captured depth is zeroed there (mask::apply_mask), before any
// rectification, so that masked pixels give the SLAM no 3-D points.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/io/trajectory.hpp"

namespace vkloco::slam_input {

struct MaskedObjectSpec {
  std::filesystem::path model;       // glTF, OBJ or PLY, metres
  std::vector<io::StampedPose> c_T_o;  // the object in the depth camera, stamps increasing
  std::string name;                  // for summaries; the model file's stem if empty
};

struct ObjectMaskerOptions {
  int margin_px = 8;  // dilation of the rendered silhouettes, pixels of the depth image
  // A frame uses the pose whose stamp is nearest its own if they are at most this far apart;
  // otherwise the object is not masked in that frame.
  double max_difference_s = 0.02;
  // Models are subdivided for the lens from this distance, as `vkloco track` does.
  double subdivide_nearest_m = 0.5;
};

// Per object, over all apply() calls.
struct MaskedObjectCounts {
  std::string name;
  std::size_t masked_frames = 0;   // frames with a pose
  std::size_t unposed_frames = 0;  // frames without a pose within max_difference_s
  std::size_t masked_pixels = 0;   // depth pixels the object's mask covered (with margin)
};

class ObjectMasker {
 public:
  // Loads and subdivides the models and sets up the renderer for `depth_camera`. Throws
  // vkloco::Error for a model that cannot be loaded, an empty trajectory, a negative margin
  // or window.
  static ObjectMasker create(const gpu::Context& context, const camera::Intrinsics& depth_camera,
                             const std::vector<MaskedObjectSpec>& objects, const ObjectMaskerOptions& options = {});
  ~ObjectMasker();
  ObjectMasker(ObjectMasker&&) noexcept;
  ObjectMasker& operator=(ObjectMasker&&) noexcept;

  // Zeroes `depth` (of the depth camera) on the dilated silhouettes of every object that
  // has a pose at `timestamp_s`; returns how many pixels were zeroed (0 when no object
  // has one). vkloco::Error when the image does not have the camera's size.
  std::size_t apply(double timestamp_s, io::DepthImage& depth);

  const std::vector<MaskedObjectCounts>& counts() const;

 private:
  struct State;
  explicit ObjectMasker(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// The pose of `trajectory` (stamps increasing) whose stamp is nearest `timestamp_s`, if it
// is at most `max_difference_s` away; nullptr otherwise.
const io::StampedPose* nearest_pose(const std::vector<io::StampedPose>& trajectory, double timestamp_s,
                                    double max_difference_s);

}  // namespace vkloco::slam_input
