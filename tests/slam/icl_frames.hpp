#pragma once
// The public ICL-NUIM living room 1 cut (../shared/data/icl_livingroom1_micro) as SLAM
// frames: 211 frames of 640x480, stamps 1 + i / 30 s, and Open3D's trajectory as the
// reference. Read straight from its JPEG / PNG files, so the SLAM tests do not depend on
// the sequence-folder converter.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vkloco/io/trajectory.hpp"
#include "vkloco/slam/slam.hpp"

namespace vkloco::slam::testing {

inline std::filesystem::path icl_folder() {
  return std::filesystem::path(VKLOCO_SHARED_DATA_DIR) / "icl_livingroom1_micro";
}

inline bool icl_available() { return std::filesystem::exists(icl_folder() / "open3d_trajectory.log"); }

inline camera::Intrinsics icl_camera() {
  camera::Intrinsics c;
  c.model = camera::LensModel::pinhole;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 525.0;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

inline double icl_stamp(int index) { return 1.0 + index / 30.0; }

// Frame `index`; with `band`, the central third of the depth's columns zeroed, as the
// issue's masked variant.
inline RgbdFrame icl_frame(int index, bool band = false) {
  char name[16];
  std::snprintf(name, sizeof name, "%05d", index);
  const cv::Mat bgr = cv::imread((icl_folder() / "image" / (std::string(name) + ".jpg")).string());
  const cv::Mat depth_mm =
      cv::imread((icl_folder() / "depth" / (std::string(name) + ".png")).string(), cv::IMREAD_UNCHANGED);
  RgbdFrame frame;
  frame.timestamp_s = icl_stamp(index);
  cv::cvtColor(bgr, frame.gray, cv::COLOR_BGR2GRAY);
  depth_mm.convertTo(frame.depth_m, CV_32F, 0.001);
  if (band) frame.depth_m.colRange(640 / 3, 2 * 640 / 3).setTo(0.0f);
  return frame;
}

// Open3D's trajectory (a Redwood .log), stamped as the frames are.
inline std::vector<io::StampedPose> icl_reference() {
  std::vector<io::StampedPose> poses;
  for (const Eigen::Isometry3d& w_T_c : io::read_redwood_log(icl_folder() / "open3d_trajectory.log")) {
    poses.push_back({icl_stamp(int(poses.size())), w_T_c});
  }
  return poses;
}

inline std::vector<io::StampedPose> stamped(const std::vector<FramePose>& trajectory) {
  std::vector<io::StampedPose> out;
  for (const FramePose& p : trajectory) out.push_back({p.timestamp_s, p.w_T_c});
  return out;
}

}  // namespace vkloco::slam::testing
