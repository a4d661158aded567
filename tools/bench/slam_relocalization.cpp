// Relocalization in a 1000-keyframe map (issue 8's target: <= 50 ms): a map of the public
// ICL-NUIM living room is built with dense keyframes, then copied side by side (each copy
// shifted by 20 m, new ids) until it holds at least --keyframes keyframes; a SLAM in
// localization mode is lost on a blank frame and then given a mapped view, and the call
// that relocalizes it is timed. Prints a table and one JSON line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vkloco/error.hpp"
#include "vkloco/slam/slam.hpp"

namespace {

using namespace vkloco;

std::filesystem::path g_folder;

camera::Intrinsics icl_camera() {
  camera::Intrinsics c;
  c.model = camera::LensModel::pinhole;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 525.0;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

slam::RgbdFrame frame(int index, double stamp_s) {
  char name[16];
  std::snprintf(name, sizeof name, "%05d", index);
  const cv::Mat bgr = cv::imread((g_folder / "image" / (std::string(name) + ".jpg")).string());
  const cv::Mat depth_mm = cv::imread((g_folder / "depth" / (std::string(name) + ".png")).string(),
                                      cv::IMREAD_UNCHANGED);
  if (bgr.empty() || depth_mm.empty()) throw Error("cannot read frame " + std::string(name) + " of " + g_folder.string());
  slam::RgbdFrame f;
  f.timestamp_s = stamp_s;
  cv::cvtColor(bgr, f.gray, cv::COLOR_BGR2GRAY);
  depth_mm.convertTo(f.depth_m, CV_32F, 0.001);
  return f;
}

// The map copied side by side until it has `keyframes` keyframes.
slam::Map replicate(const slam::Map& map, std::size_t keyframes) {
  slam::Map out = map;
  const slam::KeyframeId kf_stride = map.keyframes.back().id + 1;
  const slam::PointId point_stride = map.points.empty() ? 0 : map.points.back().id + 1;
  for (int copy = 1; out.keyframes.size() < keyframes; ++copy) {
    const Eigen::Vector3d shift(20.0 * copy, 0.0, 0.0);
    for (slam::Keyframe k : map.keyframes) {
      k.id += kf_stride * copy;
      k.w_T_c.pretranslate(shift);
      for (slam::Feature& f : k.features) {
        if (f.point != slam::kNoPoint) f.point += point_stride * copy;
      }
      out.keyframes.push_back(std::move(k));
    }
    for (slam::MapPoint p : map.points) {
      p.id += point_stride * copy;
      p.reference_keyframe += kf_stride * copy;
      p.position_w += shift;
      out.points.push_back(p);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    g_folder = argc > 1 ? argv[1] : "../shared/data/icl_livingroom1_micro";
    const std::size_t target = argc > 2 ? std::stoul(argv[2]) : 1000;
    slam::SlamOptions mapping;
    mapping.deterministic = true;
    mapping.keyframe_translation_m = 0.02;
    mapping.keyframe_rotation_rad = 0.02;
    slam::Slam builder = slam::Slam::create(icl_camera(), mapping);
    for (int i = 0; i < 211; ++i) builder.track(frame(i, 1.0 + i / 30.0));
    const slam::Map base = builder.map();
    const slam::Map map = replicate(base, target);

    slam::SlamOptions localization;
    localization.mode = slam::Mode::localization;
    slam::Slam slam = slam::Slam::create(icl_camera(), localization, map);
    slam::RgbdFrame blank = frame(0, 0.0);
    blank.gray.setTo(0);
    blank.depth_m.setTo(0.0f);
    std::vector<double> ms;
    int relocalized = 0;
    double stamp = 100.0;
    for (int i = 3; i < 211; i += 8) {
      blank.timestamp_s = stamp++;
      slam.track(blank);
      const slam::RgbdFrame view = frame(i, stamp++);
      const auto start = std::chrono::steady_clock::now();
      const slam::TrackResult r = slam.track(view);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      relocalized += r.state == slam::TrackingState::relocalized ? 1 : 0;
    }
    std::sort(ms.begin(), ms.end());
    const double median = ms[ms.size() / 2];
    const double p95 = ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
    std::printf("map: %zu keyframes (%zu copies of %zu), %zu points\n", map.keyframes.size(),
                map.keyframes.size() / base.keyframes.size(), base.keyframes.size(), map.points.size());
    std::printf("relocalization (frame features, place query, verification): median %.1f ms, p95 %.1f ms, max %.1f ms; %d of %zu relocalized\n",
                median, p95, ms.back(), relocalized, ms.size());
    std::printf("{\"keyframes\": %zu, \"queries\": %zu, \"relocalized\": %d, \"ms_median\": %.2f, \"ms_p95\": %.2f, \"ms_max\": %.2f}\n",
                map.keyframes.size(), ms.size(), relocalized, median, p95, ms.back());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkloco-bench-slam-relocalization: %s\n", e.what());
    return 1;
  }
}
