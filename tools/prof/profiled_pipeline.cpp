#include "profiled_pipeline.hpp"

#include <algorithm>
#include <optional>

#include "vkloco/camera/ray_table.hpp"
#include "vkloco/mask/gpu_depth_rectifier.hpp"
#include "vkloco/mask/gpu_object_mask.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::prof {
namespace {

// The rectified pinhole's default size, as the SLAM's input uses it: the colour image
// halved until it is at most 1.25 times as wide as the depth (Azure Kinect: 640x360).
std::pair<int, int> rectified_size(const camera::Calibration& c) {
  int width = c.color->width, height = c.color->height;
  while (width > 1.25 * c.depth.width && width % 2 == 0 && height % 2 == 0) width /= 2, height /= 2;
  return {width, height};
}

}  // namespace

struct ProfiledPipeline::State {
  const ProfiledInput& input;
  int mask_margin_px;
  track::Tracker tracker;
  mask::GpuObjectMask mask;
  std::optional<camera::RayTable> rays;
  std::optional<mask::GpuDepthRectifier> rectifier;
  std::vector<float> depth_m;
};

ProfiledPipeline::ProfiledPipeline(std::unique_ptr<State> state) : state_(std::move(state)) {}
ProfiledPipeline::~ProfiledPipeline() = default;
ProfiledPipeline::ProfiledPipeline(ProfiledPipeline&&) noexcept = default;
ProfiledPipeline& ProfiledPipeline::operator=(ProfiledPipeline&&) noexcept = default;

ProfiledPipeline ProfiledPipeline::create(const gpu::Context& context, const ProfiledInput& input,
                                          const track::TrackerOptions& options, int mask_margin_px,
                                          std::vector<std::string>& notes) {
  const camera::Calibration& c = input.calibration;
  auto state = std::unique_ptr<State>(new State{
      .input = input, .mask_margin_px = mask_margin_px,
      .tracker = track::Tracker::create(context, c.depth, options),
      .mask = mask::GpuObjectMask::create(context, c.depth.width, c.depth.height),
      .rays = std::nullopt, .rectifier = std::nullopt, .depth_m = {}});
  for (const TrackedObject& object : input.objects) {
    state->tracker.initialize(state->tracker.add_object(object.mesh, object.name), object.c_T_o);
  }
  if (!c.color || !c.color_T_depth) {
    notes.push_back("the calibration has no colour camera: no rectification");
  } else if (!context.device().shader_float64) {
    notes.push_back("the device has no shaderFloat64: no GPU rectification");
  } else {
    state->rays.emplace(c.depth);
    const auto [width, height] = rectified_size(c);
    state->rectifier.emplace(mask::GpuDepthRectifier::create(context, *state->rays, *c.color, *c.color_T_depth, width, height));
  }
  return ProfiledPipeline(std::move(state));
}

void ProfiledPipeline::run_frame(std::size_t frame) {
  State& s = *state_;
  const io::DepthImage& depth = s.input.depth.at(frame);
  const double depth_scale = s.input.calibration.depth_scale;
  s.tracker.track(depth.pixels, depth_scale);
  const std::vector<std::uint32_t> ids = s.tracker.rendered_ids();
  s.depth_m.resize(depth.pixels.size());
  std::transform(depth.pixels.begin(), depth.pixels.end(), s.depth_m.begin(),
                 [&](std::uint16_t d) { return float(double(d) * depth_scale); });
  s.mask.apply(ids, s.mask_margin_px, {}, s.depth_m);
  if (s.rectifier) s.rectifier->rectify(s.depth_m);
}

}  // namespace vkloco::prof
