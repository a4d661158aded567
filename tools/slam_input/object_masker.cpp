#include "vkloco/slam_input/object_masker.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "vkloco/camera/ray_table.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mask/object_mask.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::slam_input {

struct ObjectMasker::State {
  camera::Intrinsics depth_camera;
  ObjectMaskerOptions options;
  std::vector<MaskedObjectSpec> objects;
  std::vector<std::uint32_t> meshes;  // renderer handle per object
  std::vector<MaskedObjectCounts> counts;
  render::DepthRenderer renderer;
};

ObjectMasker::ObjectMasker(std::unique_ptr<State> state) : state_(std::move(state)) {}
ObjectMasker::~ObjectMasker() = default;
ObjectMasker::ObjectMasker(ObjectMasker&&) noexcept = default;
ObjectMasker& ObjectMasker::operator=(ObjectMasker&&) noexcept = default;

ObjectMasker ObjectMasker::create(const gpu::Context& context, const camera::Intrinsics& depth_camera,
                                  const std::vector<MaskedObjectSpec>& objects, const ObjectMaskerOptions& options) {
  if (options.margin_px < 0) {
    throw Error("the mask margin must be >= 0 pixels, got " + std::to_string(options.margin_px));
  }
  if (!(options.max_difference_s >= 0.0)) {
    throw Error("the mask's pose window must be >= 0 seconds, got " + std::to_string(options.max_difference_s));
  }
  const camera::RayTable rays(depth_camera);
  auto state = std::make_unique<State>(State{.depth_camera = depth_camera,
                                             .options = options,
                                             .objects = objects,
                                             .meshes = {},
                                             .counts = {},
                                             .renderer = render::DepthRenderer::create(context, depth_camera, rays)});
  for (MaskedObjectSpec& object : state->objects) {
    if (object.name.empty()) object.name = object.model.stem().string();
    if (object.c_T_o.empty()) throw Error(object.name + ": the mask trajectory has no pose");
    const mesh::Mesh model =
        track::tracked_mesh(mesh::load_model(object.model), depth_camera, options.subdivide_nearest_m);
    state->meshes.push_back(state->renderer.add_mesh(model.positions, model.indices));
    state->counts.push_back({.name = object.name});
  }
  return ObjectMasker(std::move(state));
}

std::size_t ObjectMasker::apply(double timestamp_s, io::DepthImage& depth) {
  State& s = *state_;
  if (depth.width != s.depth_camera.width || depth.height != s.depth_camera.height) {
    throw Error("object mask: the depth image is " + std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                ", the depth camera is " + std::to_string(s.depth_camera.width) + "x" +
                std::to_string(s.depth_camera.height));
  }
  std::vector<render::MeshInstance> instances;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const io::StampedPose* pose = nearest_pose(s.objects[i].c_T_o, timestamp_s, s.options.max_difference_s);
    if (pose == nullptr) {
      ++s.counts[i].unposed_frames;
      continue;
    }
    ++s.counts[i].masked_frames;
    instances.push_back({.mesh = s.meshes[i], .c_T_o = pose->pose, .object_id = std::uint32_t(i + 1)});
  }
  if (instances.empty()) return 0;
  const render::DepthFrame ids = s.renderer.render(instances);
  std::size_t zeroed = 0;
  // One object's mask at a time, for its count; the union is what the depth loses.
  for (const render::MeshInstance& instance : instances) {
    const std::uint32_t id = instance.object_id;
    const mask::Mask m = mask::object_mask(ids.object_id, ids.width, ids.height, s.options.margin_px,
                                           std::span<const std::uint32_t>(&id, 1));
    s.counts[id - 1].masked_pixels += std::size_t(std::count(m.pixels.begin(), m.pixels.end(), std::uint8_t(1)));
    for (std::size_t p = 0; p < m.pixels.size(); ++p) zeroed += (m.pixels[p] != 0 && depth.pixels[p] != 0) ? 1 : 0;
    mask::apply_mask(depth, m);
  }
  return zeroed;
}

const std::vector<MaskedObjectCounts>& ObjectMasker::counts() const { return state_->counts; }

const io::StampedPose* nearest_pose(const std::vector<io::StampedPose>& trajectory, double timestamp_s,
                                    double max_difference_s) {
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), timestamp_s,
                                      [](const io::StampedPose& p, double t) { return p.timestamp_s < t; });
  const io::StampedPose* best = nullptr;
  double best_difference = max_difference_s;
  const auto consider = [&](const io::StampedPose& p) {
    const double difference = std::abs(p.timestamp_s - timestamp_s);
    if (difference <= best_difference) {
      best = &p;
      best_difference = difference;
    }
  };
  if (after != trajectory.begin()) consider(*(after - 1));
  if (after != trajectory.end()) consider(*after);
  return best;
}

}  // namespace vkloco::slam_input
