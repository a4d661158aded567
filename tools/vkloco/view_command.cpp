// `vkloco view`: a sequence's colour-mapped depth and its RGB side by side, with the
// objects' model silhouettes (ground truth or tracked) on top, in a GLFW window or as a
// PNG screenshot. Frames are composed on the CPU (view_scene.hpp) and shown with plain
// OpenGL, so the viewer needs nothing beyond GLFW and libGL and works under Xvfb.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "assets.hpp"
#include "commands.hpp"
#include "view_scene.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/image.hpp"

namespace vkloco::cli {
namespace {

constexpr double kPlaybackRateHz = 30.0;

struct ViewOptions {
  std::string sequence;
  std::vector<std::string> trajectories;
  std::string models = (assets_dir() / "models").string();
  std::string calibration;
  std::size_t frame = 0;
  std::string screenshot;
  bool play = false;
  std::optional<double> quit_after_s;
};

view::ViewScene open_scene(const ViewOptions& o, const GlobalOptions& global) {
  view::SceneOptions scene{.sequence = o.sequence, .models = o.models, .device = global.device};
  for (const std::string& t : o.trajectories) scene.trajectories.emplace_back(t);
  if (!o.calibration.empty()) scene.calibration = camera::read_calibration(o.calibration);
  return view::ViewScene::open(scene);
}

void check_frame(const view::ViewScene& scene, const ViewOptions& o) {
  if (o.frame >= scene.frame_count()) {
    throw Error("--frame " + std::to_string(o.frame) + " is out of range: " + o.sequence + " has " +
                std::to_string(scene.frame_count()) + " frames (0 to " +
                std::to_string(scene.frame_count() - 1) + ")");
  }
}

// --- Screenshot: no window, no display -----------------------------------------------

void print_screenshot_summary(const view::ViewScene& scene, const ViewOptions& o,
                              const view::RgbaImage& image, const GlobalOptions& global) {
  if (!global.json) {
    std::printf("view: wrote %s (%dx%d): %s\n", o.screenshot.c_str(), image.width, image.height,
                scene.describe(o.frame).c_str());
    return;
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const view::ObjectState& state : scene.object_states(o.frame)) {
    nlohmann::json object{{"name", state.name}, {"has_pose", bool(state.c_T_o)}};
    if (state.c_T_o) object["distance_m"] = state.c_T_o->translation().norm();
    objects.push_back(object);
  }
  const nlohmann::json summary{{"screenshot", o.screenshot},
                               {"frame", o.frame},
                               {"timestamp_s", scene.timestamp_s(o.frame)},
                               {"width", image.width},
                               {"height", image.height},
                               {"source", scene.tracked() ? "tracked" : "ground truth"},
                               {"objects", objects}};
  std::printf("%s\n", summary.dump(2).c_str());
}

int write_screenshot(view::ViewScene& scene, const ViewOptions& o, const GlobalOptions& global) {
  const view::RgbaImage image = scene.compose(o.frame);
  io::write_color_png(
      o.screenshot,
      {.width = image.width, .height = image.height, .channels = 4, .pixels = image.pixels});
  print_screenshot_summary(scene, o, image, global);
  return 0;
}

// --- Window ----------------------------------------------------------------------------

void require_display() {
  const auto set = [](const char* name) {
    const char* value = std::getenv(name);
    return value != nullptr && *value != '\0';
  };
  if (!set("DISPLAY") && !set("WAYLAND_DISPLAY"))
    throw Error("no display: set DISPLAY or use --screenshot FILE");
}

// GLFW reports its errors through a callback; the last one explains a failed call.
std::string& last_glfw_error() {
  static std::string message;
  return message;
}

class GlfwSession {
 public:
  GlfwSession() {
    glfwSetErrorCallback([](int, const char* description) { last_glfw_error() = description; });
    if (glfwInit() != GLFW_TRUE) {
      throw Error("cannot open the display: " + last_glfw_error() +
                  "; use --screenshot FILE without a display");
    }
  }
  ~GlfwSession() { glfwTerminate(); }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
};

struct WindowDeleter {
  void operator()(GLFWwindow* window) const { glfwDestroyWindow(window); }
};
using Window = std::unique_ptr<GLFWwindow, WindowDeleter>;

// What the keys change; the loop reads it after each wait for events.
struct Playback {
  std::size_t frame = 0;
  std::size_t frame_count = 0;
  bool playing = false;
  bool changed = true;

  // Play from the start when playback had stopped on the last frame.
  void toggle_play() {
    playing = !playing;
    if (playing && frame + 1 == frame_count) frame = 0;
    changed = true;
  }

  void step(int delta) {
    const std::size_t next =
        delta < 0 ? (frame > 0 ? frame - 1 : 0) : std::min(frame + 1, frame_count - 1);
    changed = changed || next != frame;
    frame = next;
  }
};

void on_key(GLFWwindow* window, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  auto& playback = *static_cast<Playback*>(glfwGetWindowUserPointer(window));
  switch (key) {
    case GLFW_KEY_SPACE:
      if (action == GLFW_PRESS) playback.toggle_play();
      break;
    case GLFW_KEY_RIGHT:
      playback.step(+1);
      break;
    case GLFW_KEY_LEFT:
      playback.step(-1);
      break;
    case GLFW_KEY_Q:
    case GLFW_KEY_ESCAPE:
      glfwSetWindowShouldClose(window, GLFW_TRUE);
      break;
    default:
      break;
  }
}

// The composed image at its own size, or smaller where the screen's work area is.
Window open_window(const view::RgbaImage& first) {
  int area_x = 0, area_y = 0, area_width = first.width, area_height = first.height;
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor())
    glfwGetMonitorWorkarea(monitor, &area_x, &area_y, &area_width, &area_height);
  const double fit =
      std::min({1.0, double(area_width) / first.width, double(area_height) / first.height});
  Window window(glfwCreateWindow(std::max(1, int(first.width * fit)),
                                 std::max(1, int(first.height * fit)), "vkloco view", nullptr,
                                 nullptr));
  if (!window) throw Error("cannot open a window: " + last_glfw_error());
  glfwMakeContextCurrent(window.get());
  glfwSwapInterval(1);
  return window;
}

// glDrawPixels fills from the bottom row up: the image goes in flipped, scaled to fit.
void draw(GLFWwindow* window, const std::vector<std::uint8_t>& bottom_up, int width, int height) {
  int fb_width = 0, fb_height = 0;
  glfwGetFramebufferSize(window, &fb_width, &fb_height);
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0.0, fb_width, 0.0, fb_height, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const float zoom = std::min(float(fb_width) / float(width), float(fb_height) / float(height));
  glPixelZoom(zoom, zoom);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glRasterPos2f((float(fb_width) - zoom * float(width)) / 2.0f,
                (float(fb_height) - zoom * float(height)) / 2.0f);
  glDrawPixels(width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  glfwSwapBuffers(window);
}

std::vector<std::uint8_t> flipped_rows(const view::RgbaImage& image) {
  const std::size_t row = std::size_t(image.width) * 4;
  std::vector<std::uint8_t> out(image.pixels.size());
  for (std::size_t y = 0; y < std::size_t(image.height); ++y) {
    std::copy_n(image.pixels.begin() + std::ptrdiff_t((std::size_t(image.height) - 1 - y) * row),
                row, out.begin() + std::ptrdiff_t(y * row));
  }
  return out;
}

std::string window_title(const view::ViewScene& scene, const Playback& playback) {
  return "vkloco view  " + scene.describe(playback.frame) +
         (playback.playing ? "  [playing]" : "  [paused]");
}

int run_window(view::ViewScene& scene, const ViewOptions& o) {
  const GlfwSession session;
  Playback playback{.frame = o.frame, .frame_count = scene.frame_count(), .playing = o.play};
  view::RgbaImage image = scene.compose(playback.frame);
  const Window window = open_window(image);
  glfwSetWindowUserPointer(window.get(), &playback);
  glfwSetKeyCallback(window.get(), on_key);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / kPlaybackRateHz);
  auto next_frame_at = start + period;
  std::vector<std::uint8_t> bottom_up = flipped_rows(image);
  std::size_t shown = 0;
  while (glfwWindowShouldClose(window.get()) == GLFW_FALSE) {
    if (playback.changed) {
      image = scene.compose(playback.frame);
      bottom_up = flipped_rows(image);
      glfwSetWindowTitle(window.get(), window_title(scene, playback).c_str());
      playback.changed = false;
      ++shown;
    }
    draw(window.get(), bottom_up, image.width, image.height);
    const auto now = Clock::now();
    if (o.quit_after_s && now - start >= std::chrono::duration<double>(*o.quit_after_s)) break;
    if (playback.playing && now >= next_frame_at) {
      playback.step(+1);
      if (playback.frame + 1 == playback.frame_count)
        playback.playing = false;  // stops on the last frame
      playback.changed = true;
      next_frame_at = now + period;
    }
    // Paused, wake up now and then anyway so that --quit-after-s is kept.
    glfwWaitEventsTimeout(
        playback.playing ? std::chrono::duration<double>(next_frame_at - now).count() : 0.1);
  }
  std::printf("view: window closed on frame %zu of %zu after showing %zu frames\n", playback.frame,
              playback.frame_count, shown);
  return 0;
}

int run_view(const ViewOptions& o, const GlobalOptions& global) {
  if (o.screenshot.empty()) require_display();
  view::ViewScene scene = open_scene(o, global);
  check_frame(scene, o);
  return o.screenshot.empty() ? run_window(scene, o) : write_screenshot(scene, o, global);
}

}  // namespace

void add_view_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* cmd = app.add_subcommand("view",
                                     "Show a sequence's depth and RGB with ground-truth or tracked "
                                     "model silhouettes (window or PNG)");
  cmd->footer(
      "Keys: space play/pause (30 Hz), left/right step, q or Esc quit. Without a display use "
      "--screenshot.");
  auto o = std::make_shared<ViewOptions>();
  cmd->add_option("--sequence", o->sequence, "sequence folder (calibration.json, depth.txt, ...)")
      ->required();
  cmd->add_option(
      "--trajectory", o->trajectories,
      "tracked TUM trajectory of an object (c_T_o per depth timestamp), named by its file stem, "
      "e.g. "
      "out/bobbin.txt; repeat for several objects (default: the sequence's objects.txt)");
  cmd->add_option("--models", o->models,
                  "folder with each object's model, <name>.glb (or .gltf, .obj, .ply)")
      ->capture_default_str();
  cmd->add_option("--calibration", o->calibration,
                  "calibration.json to use instead of the sequence's own");
  cmd->add_option("--frame", o->frame, "depth frame to show first (0-based)")
      ->capture_default_str();
  cmd->add_option("--screenshot", o->screenshot,
                  "write that frame's view to this PNG and exit; no display needed");
  cmd->add_flag("--play", o->play, "start playing instead of paused");
  cmd->add_option("--quit-after-s", o->quit_after_s,
                  "close the window after this many seconds (for automated tests)")
      ->check(CLI::PositiveNumber);
  cmd->callback([&global, &run, o] { run = [&global, o] { return run_view(*o, global); }; });
}

}  // namespace vkloco::cli
