#include "view_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "vkloco/error.hpp"
#include "vkloco/io/trajectory.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/mesh.hpp"
#include "vkloco/mesh/subdivide.hpp"

namespace vkloco::cli::view {
namespace {

namespace fs = std::filesystem;
using Rgb = std::array<std::uint8_t, 3>;

// The sensor renders objects with edges split to 6 cm (engine/sensor), so outlines drawn
// with the same subdivision coincide with the synthesized depth edges.
constexpr double kObjectMaxEdgeM = 0.06;
// Trackers and synth write a pose per depth timestamp, printed to the microsecond; a pose
// further away than this belongs to another frame.
constexpr double kPoseMatchToleranceS = 1e-3;

constexpr int kPanelGapPx = 8;
constexpr int kStripHeightPx = 56;
constexpr int kMarginPx = 8;
constexpr int kTextScale = 2;
constexpr Rgb kBackground{32, 32, 32};
constexpr Rgb kTextColor{230, 230, 230};
constexpr Rgb kNoImage{56, 56, 56};
// Colours that the turbo map of the depth never produces, so outlines stand out on it.
constexpr std::array<Rgb, 4> kObjectColors{
    {{255, 255, 255}, {255, 0, 255}, {255, 150, 200}, {0, 0, 0}}};

Rgb object_color(std::size_t track) { return kObjectColors[track % kObjectColors.size()]; }

// --- Drawing on the canvas -------------------------------------------------------------

void put(RgbaImage& canvas, int x, int y, const Rgb& color) {
  if (x < 0 || y < 0 || x >= canvas.width || y >= canvas.height) return;
  std::uint8_t* p =
      &canvas.pixels[(std::size_t(y) * std::size_t(canvas.width) + std::size_t(x)) * 4];
  p[0] = color[0];
  p[1] = color[1];
  p[2] = color[2];
  p[3] = 255;
}

void fill_rect(RgbaImage& canvas, int x, int y, int width, int height, const Rgb& color) {
  for (int yy = y; yy < y + height; ++yy) {
    for (int xx = x; xx < x + width; ++xx) put(canvas, xx, yy, color);
  }
}

// Google's polynomial fit of the turbo colour map: perceptually smooth, and without the
// white and magenta that the outlines use.
Rgb turbo(double x) {
  x = std::clamp(x, 0.0, 1.0);
  const double r =
      0.13572138 +
      x * (4.61539260 +
           x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
  const double g =
      0.09140261 +
      x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
  const double b =
      0.10667330 +
      x * (12.64194608 +
           x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
  const auto byte = [](double v) {
    return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return {byte(r), byte(g), byte(b)};
}

// A 5x7 pixel font (rows top to bottom, bit 4 the left column) for the legend: enough
// for numbers, units and object names, with no font library.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};

constexpr std::array<Glyph, 47> kFont{{
    {' ', {0, 0, 0, 0, 0, 0, 0}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0, 0, 0, 0, 0, 0x0C, 0x0C}},
    {'-', {0, 0, 0, 0x1F, 0, 0, 0}},
    {'_', {0, 0, 0, 0, 0, 0, 0x1F}},
    {':', {0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0}},
    {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
    {'a', {0, 0, 0x0E, 0x01, 0x0F, 0x11, 0x0F}},
    {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
    {'c', {0, 0, 0x0E, 0x10, 0x10, 0x11, 0x0E}},
    {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'e', {0, 0, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'g', {0, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
    {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
    {'j', {0x02, 0, 0x06, 0x02, 0x02, 0x12, 0x0C}},
    {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}},
    {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'m', {0, 0, 0x1A, 0x15, 0x15, 0x11, 0x11}},
    {'n', {0, 0, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0, 0, 0x0E, 0x11, 0x11, 0x11, 0x0E}},
    {'p', {0, 0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10}},
    {'q', {0, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x01}},
    {'r', {0, 0, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0, 0, 0x0F, 0x10, 0x0E, 0x01, 0x1E}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'u', {0, 0, 0x11, 0x11, 0x11, 0x13, 0x0D}},
    {'v', {0, 0, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'w', {0, 0, 0x11, 0x11, 0x15, 0x15, 0x0A}},
    {'x', {0, 0, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
    {'y', {0, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
    {'z', {0, 0, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {',', {0, 0, 0, 0, 0x0C, 0x04, 0x08}},
    {'+', {0, 0x04, 0x04, 0x1F, 0x04, 0x04, 0}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0, 0x04}},
}};
constexpr int kGlyphAdvance = 6;  // 5 columns and a space
constexpr int kGlyphHeight = 7;

const Glyph& glyph(char c) {
  if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  for (const Glyph& g : kFont) {
    if (g.c == c) return g;
  }
  return kFont.back();
}

int text_width(const std::string& text) { return int(text.size()) * kGlyphAdvance * kTextScale; }

void draw_text(RgbaImage& canvas, int x, int y, const std::string& text, const Rgb& color) {
  for (char c : text) {
    const Glyph& g = glyph(c);
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int column = 0; column < 5; ++column) {
        if ((g.rows[std::size_t(row)] >> (4 - column) & 1) == 0) continue;
        fill_rect(canvas, x + column * kTextScale, y + row * kTextScale, kTextScale, kTextScale,
                  color);
      }
    }
    x += kGlyphAdvance * kTextScale;
  }
}

std::string metres(double value_m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f m", value_m);
  return text;
}

std::string state_text(const ObjectState& state) {
  return state.c_T_o ? metres(state.c_T_o->translation().norm()) : "no pose";
}

// --- Loading -------------------------------------------------------------------------

fs::path model_file(const fs::path& models, const std::string& name) {
  static constexpr std::array<const char*, 4> kExtensions{".glb", ".gltf", ".obj", ".ply"};
  std::error_code error;
  for (const char* extension : kExtensions) {
    const fs::path candidate = models / (name + extension);
    if (fs::is_regular_file(candidate, error)) return candidate;
  }
  throw Error(models.string() + ": no model for object '" + name + "' (looked for " + name +
              ".glb, .gltf, .obj, " +
              ".ply); pass the folder of the objects' models with --models");
}

std::vector<ObjectTrack> ground_truth_tracks(const io::Sequence& sequence) {
  std::vector<ObjectTrack> tracks;
  for (const io::StampedObjectPose& pose : sequence.objects) {
    auto track = std::find_if(tracks.begin(), tracks.end(),
                              [&](const ObjectTrack& t) { return t.name == pose.name; });
    if (track == tracks.end()) track = tracks.insert(tracks.end(), ObjectTrack{.name = pose.name});
    track->c_T_o.push_back({pose.timestamp_s, pose.c_T_o});
  }
  return tracks;
}

std::optional<Eigen::Isometry3d> pose_at(const ObjectTrack& track, double timestamp_s) {
  const auto after =
      std::lower_bound(track.c_T_o.begin(), track.c_T_o.end(), timestamp_s,
                       [](const io::StampedPose& p, double t) { return p.timestamp_s < t; });
  for (auto it : {after, after == track.c_T_o.begin() ? after : std::prev(after)}) {
    if (it != track.c_T_o.end() && std::abs(it->timestamp_s - timestamp_s) <= kPoseMatchToleranceS)
      return it->pose;
  }
  return std::nullopt;
}

// A trajectory none of whose poses falls on a frame belongs to another sequence; showing
// no silhouette at all would hide that mistake.
void check_matches_sequence(const ObjectTrack& track, const fs::path& file,
                            const io::Sequence& sequence) {
  if (track.c_T_o.empty()) return;
  for (const io::ImageEntry& entry : sequence.depth) {
    if (pose_at(track, entry.timestamp_s)) return;
  }
  throw Error(file.string() + ": none of its " + std::to_string(track.c_T_o.size()) +
              " timestamps is a depth timestamp of " + sequence.folder.string() +
              " (within 1 ms); is it a trajectory of this sequence?");
}

std::vector<ObjectTrack> trajectory_tracks(const std::vector<fs::path>& files,
                                           const io::Sequence& sequence) {
  std::vector<ObjectTrack> tracks;
  std::set<std::string> names;
  for (const fs::path& file : files) {
    ObjectTrack track{
        .name = file.stem().string(), .c_T_o = io::read_tum_trajectory(file), .tracked = true};
    if (!names.insert(track.name).second) {
      throw Error(file.string() + ": a second trajectory of object '" + track.name +
                  "'; the file stem names the object, one file per object");
    }
    check_matches_sequence(track, file, sequence);
    tracks.push_back(std::move(track));
  }
  return tracks;
}

std::uint32_t add_object_model(render::DepthRenderer& renderer, const fs::path& file) {
  const mesh::Model model =
      mesh::subdivide_long_edges(mesh::load_model(file), {.max_edge_m = kObjectMaxEdgeM});
  const mesh::Mesh merged = mesh::merge_meshes(model);
  return renderer.add_mesh(merged.positions, merged.indices);
}

// The RGB panel keeps the colour image's aspect at the depth image's height.
int rgb_panel_width(const io::Sequence& sequence) {
  if (sequence.rgb.empty()) return 0;
  const int depth_height = sequence.calibration.depth.height;
  const auto [width, height] = [&] {
    if (sequence.calibration.color)
      return std::pair(sequence.calibration.color->width, sequence.calibration.color->height);
    const io::ColorImage first = io::read_rgb(sequence, 0);
    return std::pair(first.width, first.height);
  }();
  return std::max(1, int(std::lround(double(width) * depth_height / height)));
}

// --- Depth and silhouettes -----------------------------------------------------------

// A range that ignores the farthest and nearest 1 % (mixed pixels, far walls), fixed at
// the first frame shown, so that a colour means the same depth in every frame.
std::pair<double, double> depth_range_of(const io::DepthImage& depth, double depth_scale) {
  std::vector<double> valid_m;
  for (std::uint16_t d : depth.pixels) {
    if (d != 0) valid_m.push_back(d * depth_scale);
  }
  if (valid_m.empty()) return {0.5, 5.0};
  const auto percentile = [&](double q) {
    auto it = valid_m.begin() + std::ptrdiff_t(q * double(valid_m.size() - 1));
    std::nth_element(valid_m.begin(), it, valid_m.end());
    return *it;
  };
  const double near_m = percentile(0.01);
  const double far_m = percentile(0.99);
  return {near_m, std::max(far_m, near_m + 0.1)};
}

// Object pixels with a 4-neighbour of another id (another object or nothing).
std::vector<std::pair<int, int>> outline_pixels(const render::DepthFrame& frame) {
  std::vector<std::pair<int, int>> outline;
  const auto id = [&](int u, int v) {
    return frame.object_id[std::size_t(v) * std::size_t(frame.width) + std::size_t(u)];
  };
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const std::uint32_t own = id(u, v);
      if (own == 0) continue;
      const bool edge =
          (u > 0 && id(u - 1, v) != own) || (u + 1 < frame.width && id(u + 1, v) != own) ||
          (v > 0 && id(u, v - 1) != own) || (v + 1 < frame.height && id(u, v + 1) != own);
      if (edge) outline.emplace_back(u, v);
    }
  }
  return outline;
}

std::uint32_t id_at(const render::DepthFrame& frame, int u, int v) {
  return frame.object_id[std::size_t(v) * std::size_t(frame.width) + std::size_t(u)];
}

// Each outline pixel and its neighbours outside every object: two pixels wide, visible at
// a glance, and never hiding the object's own edge pixels behind another object's colour.
void draw_depth_outlines(RgbaImage& canvas, const render::DepthFrame& silhouettes) {
  for (const auto& [u, v] : outline_pixels(silhouettes)) {
    const Rgb color = object_color(id_at(silhouettes, u, v) - 1);
    put(canvas, u, v, color);
    for (const auto& [du, dv] :
         {std::pair(1, 0), std::pair(-1, 0), std::pair(0, 1), std::pair(0, -1)}) {
      const int nu = u + du, nv = v + dv;
      if (nu >= 0 && nv >= 0 && nu < silhouettes.width && nv < silhouettes.height &&
          id_at(silhouettes, nu, nv) == 0) {
        put(canvas, nu, nv, color);
      }
    }
  }
}

// Bilinear sample of channel c at (x, y), pixel centres at integers, clamped at the border.
double sample(const io::ColorImage& image, double x, double y, int c) {
  x = std::clamp(x, 0.0, double(image.width - 1));
  y = std::clamp(y, 0.0, double(image.height - 1));
  const int x0 = int(x), y0 = int(y);
  const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
  const double fx = x - x0, fy = y - y0;
  const auto at = [&](int xx, int yy) {
    return double(image.pixels[(std::size_t(yy) * std::size_t(image.width) + std::size_t(xx)) *
                                   std::size_t(image.channels) +
                               std::size_t(c)]);
  };
  return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) +
         (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

}  // namespace

ViewScene ViewScene::open(const SceneOptions& options) {
  io::Sequence sequence = io::read_sequence(options.sequence, {.calibration = options.calibration});
  if (sequence.depth.empty())
    throw Error(options.sequence.string() + ": depth.txt lists no frames");
  std::vector<ObjectTrack> tracks = options.trajectories.empty()
                                        ? ground_truth_tracks(sequence)
                                        : trajectory_tracks(options.trajectories, sequence);
  gpu::Context context = gpu::Context::create({.device_selector = options.device});
  const camera::RayTable rays(sequence.calibration.depth);
  render::DepthRenderer renderer =
      render::DepthRenderer::create(context, sequence.calibration.depth, rays);
  std::vector<std::uint32_t> meshes;
  for (const ObjectTrack& track : tracks)
    meshes.push_back(add_object_model(renderer, model_file(options.models, track.name)));
  return ViewScene(std::move(sequence), std::move(tracks), std::move(context), std::move(renderer),
                   std::move(meshes));
}

ViewScene::ViewScene(io::Sequence sequence, std::vector<ObjectTrack> tracks, gpu::Context context,
                     render::DepthRenderer renderer, std::vector<std::uint32_t> meshes)
    : sequence_(std::move(sequence)),
      pairs_(io::associate_frames(sequence_)),
      tracks_(std::move(tracks)),
      context_(std::move(context)),
      renderer_(std::move(renderer)),
      meshes_(std::move(meshes)),
      depth_rays_(sequence_.calibration.depth),
      rgb_width_(rgb_panel_width(sequence_)) {
  const camera::Calibration& calibration = sequence_.calibration;
  if (calibration.color && calibration.color_T_depth) color_camera_.emplace(*calibration.color);
}

bool ViewScene::tracked() const {
  return std::any_of(tracks_.begin(), tracks_.end(),
                     [](const ObjectTrack& t) { return t.tracked; });
}

std::vector<ObjectState> ViewScene::object_states(std::size_t frame) const {
  std::vector<ObjectState> states;
  for (const ObjectTrack& track : tracks_)
    states.push_back({track.name, pose_at(track, timestamp_s(frame))});
  return states;
}

std::string ViewScene::describe(std::size_t frame) const {
  char head[96];
  std::snprintf(head, sizeof head, "frame %zu/%zu  t %.3f s", frame, frame_count(),
                timestamp_s(frame));
  std::string text = head;
  if (tracks_.empty()) return text + "  no objects";
  text += tracked() ? "  tracked:" : "  ground truth:";
  for (const ObjectState& state : object_states(frame))
    text += " " + state.name + " " + state_text(state) + ",";
  text.pop_back();
  return text;
}

render::DepthFrame ViewScene::render_silhouettes(std::size_t frame) const {
  std::vector<render::MeshInstance> instances;
  const std::vector<ObjectState> states = object_states(frame);
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i].c_T_o)
      instances.push_back(
          {.mesh = meshes_[i], .c_T_o = *states[i].c_T_o, .object_id = std::uint32_t(i + 1)});
  }
  if (instances.empty()) {
    const camera::Intrinsics& depth = sequence_.calibration.depth;
    const std::size_t pixels = std::size_t(depth.width) * std::size_t(depth.height);
    return {.width = depth.width,
            .height = depth.height,
            .depth_m = std::vector<float>(pixels, 0.0f),
            .object_id = std::vector<std::uint32_t>(pixels, 0)};
  }
  return renderer_.render(instances);
}

RgbaImage ViewScene::compose(std::size_t frame) {
  const io::DepthImage depth = io::read_depth(sequence_, frame);
  if (!range_) {
    const auto [near_m, far_m] = depth_range_of(depth, sequence_.calibration.depth_scale);
    range_ = DepthRange{near_m, far_m};
  }
  const int width = depth.width + (rgb_width_ > 0 ? kPanelGapPx + rgb_width_ : 0);
  const int height = depth.height + kStripHeightPx;
  RgbaImage canvas{
      .width = width,
      .height = height,
      .pixels = std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height) * 4)};
  fill_rect(canvas, 0, 0, width, height, kBackground);
  draw_depth_panel(canvas, depth);
  const render::DepthFrame silhouettes = render_silhouettes(frame);
  draw_depth_outlines(canvas, silhouettes);
  if (rgb_width_ > 0) {
    draw_rgb_panel(canvas, frame);
    if (color_camera_) draw_rgb_outlines(canvas, silhouettes);
  }
  draw_legend(canvas, frame);
  return canvas;
}

void ViewScene::draw_depth_panel(RgbaImage& canvas, const io::DepthImage& depth) const {
  const double scale = sequence_.calibration.depth_scale;
  const double span_m = range_->far_m - range_->near_m;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const std::uint16_t d =
          depth.pixels[std::size_t(v) * std::size_t(depth.width) + std::size_t(u)];
      put(canvas, u, v, d == 0 ? Rgb{0, 0, 0} : turbo((d * scale - range_->near_m) / span_m));
    }
  }
}

void ViewScene::draw_rgb_panel(RgbaImage& canvas, std::size_t frame) const {
  const int x0 = sequence_.calibration.depth.width + kPanelGapPx;
  const int height = sequence_.calibration.depth.height;
  const std::optional<std::size_t> rgb = pairs_[frame].rgb;
  if (!rgb) {
    fill_rect(canvas, x0, 0, rgb_width_, height, kNoImage);
    draw_text(canvas, x0 + kMarginPx, kMarginPx, "no rgb frame within 20 ms", kTextColor);
    return;
  }
  const io::ColorImage image = io::read_rgb(sequence_, *rgb);
  const double sx = double(image.width) / rgb_width_, sy = double(image.height) / height;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < rgb_width_; ++u) {
      const double x = (u + 0.5) * sx - 0.5, y = (v + 0.5) * sy - 0.5;
      const auto channel = [&](int c) { return std::uint8_t(std::lround(sample(image, x, y, c))); };
      put(canvas, x0 + u, v, {channel(0), channel(1), channel(2)});
    }
  }
}

// The depth outline's object pixels, back-projected with their rendered depth and
// projected through the colour camera's own distortion: what the colour camera sees of
// the same silhouette, without a second render.
void ViewScene::draw_rgb_outlines(RgbaImage& canvas, const render::DepthFrame& silhouettes) const {
  const camera::Intrinsics& color = *sequence_.calibration.color;
  const Eigen::Isometry3d& color_T_depth = *sequence_.calibration.color_T_depth;
  const int x0 = sequence_.calibration.depth.width + kPanelGapPx;
  const double scale = double(sequence_.calibration.depth.height) / color.height;
  for (const auto& [u, v] : outline_pixels(silhouettes)) {
    const std::optional<Eigen::Vector2f> ray = depth_rays_.ray(u, v);
    const double depth_m =
        silhouettes.depth_m[std::size_t(v) * std::size_t(silhouettes.width) + std::size_t(u)];
    if (!ray || depth_m <= 0.0) continue;
    const Eigen::Vector3d p_depth = depth_m * Eigen::Vector3d(ray->x(), ray->y(), 1.0);
    const std::optional<Eigen::Vector2d> uv = color_camera_->project(color_T_depth * p_depth);
    if (!uv || (*uv)[0] < -0.5 || (*uv)[1] < -0.5 || (*uv)[0] > color.width - 0.5 ||
        (*uv)[1] > color.height - 0.5)
      continue;
    const int pu = int(std::floor(((*uv)[0] + 0.5) * scale)),
              pv = int(std::floor(((*uv)[1] + 0.5) * scale));
    // Two by two: neighbouring depth pixels land up to two panel pixels apart.
    const Rgb c = object_color(id_at(silhouettes, u, v) - 1);
    for (int dv = 0; dv < 2; ++dv) {
      for (int du = 0; du < 2; ++du) {
        if (pu + du < rgb_width_ && pv + dv < sequence_.calibration.depth.height)
          put(canvas, x0 + pu + du, pv + dv, c);
      }
    }
  }
}

// The depth colour bar with its range, and one swatch, name and state per object.
void ViewScene::draw_legend(RgbaImage& canvas, std::size_t frame) const {
  const int top = sequence_.calibration.depth.height;
  const int bar_width = sequence_.calibration.depth.width - 2 * kMarginPx;
  for (int x = 0; x < bar_width; ++x) {
    fill_rect(canvas, kMarginPx + x, top + 6, 1, 10, turbo(double(x) / (bar_width - 1)));
  }
  const std::string near_text = metres(range_->near_m), far_text = metres(range_->far_m);
  draw_text(canvas, kMarginPx, top + 20, near_text, kTextColor);
  draw_text(canvas, kMarginPx + bar_width - text_width(far_text), top + 20, far_text, kTextColor);
  int x = kMarginPx;
  const std::vector<ObjectState> states = object_states(frame);
  for (std::size_t i = 0; i < states.size(); ++i) {
    fill_rect(canvas, x, top + 39, 12, 12, object_color(i));
    const std::string label = states[i].name + " " + state_text(states[i]);
    draw_text(canvas, x + 18, top + 38, label, kTextColor);
    x += 18 + text_width(label) + 24;
  }
}

}  // namespace vkloco::cli::view
