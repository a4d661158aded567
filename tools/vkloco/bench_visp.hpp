#pragma once
// ViSP's dense depth model-based tracker (vpMbGenericTracker with DEPTH_DENSE_TRACKER) as
// the same-problem peer of `vkloco bench track`: it aligns the visible faces of a CAD model
// to a depth frame's points (point-to-plane, Tukey weights), as vkloco does, but on the CPU
// and through a pinhole camera only. Optional at build time: without ViSP,
// visp_built_in() is false and VispDepthTracker cannot be made.
//
// This header is C++17 and takes plain types, not the engine's: ViSP 3.5's headers do not
// compile as C++20 (they name constructors as template-ids, `vpArray2D<Type>()`), so its
// side is a C++17 library of its own.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vkloco::cli {

// A pinhole depth camera; pixel centres at integer coordinates (as OpenCV and ViSP).
struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // pixels
};

// The settings the bench gives ViSP: ViSP 3.5's defaults unless said otherwise. Figures are
// from the bench's 60 noisy pinhole frames (2026-12-16, 2-core machine).
struct VispOptions {
  // Every n-th pixel along x and y is matched to a face. 4, as in ViSP's regression test on
  // its castle sequence; its default 2 took twice the time for about the same accuracy
  // (4.9 against 4.4 mm RMSE in one pass, 0.12 against 0.15 mm in three).
  unsigned sampling_step_px = 4;
  // A face counts as visible while its normal is within this angle of the line of sight.
  double angle_appear_deg = 89.0;
  double angle_disappear_deg = 89.0;
  // Off, as by default: ViSP's CPU scan-line renderer, which leaves out faces hidden behind
  // nearer faces of the model, cost 8 times the time here (0.49 against 0.06 s a frame)
  // and was less accurate in one pass (8.4 against 4.4 mm RMSE).
  bool scan_line_visibility = false;
  // Not ViSP's default (no clipping): faces are clipped to the sensor's working range and
  // to the image's field of view. Without the field of view (near and far alone, or no
  // clipping) ViSP 3.5 failed on these frames, where parts of the bobbin lie outside the
  // image, with std::length_error (vector::reserve) in its face sampling.
  double near_clip_m = 0.25;
  double far_clip_m = 2.88;
  // Gauss-Newton steps per track() call; it stops earlier once the residual settles (200
  // changed nothing).
  unsigned max_iterations = 30;
};

// What ViSP made of a sequence.
struct VispRun {
  std::vector<Eigen::Isometry3d> c_T_o;  // per tracked frame (the frames after the first)
  std::vector<double> track_ms;          // vpMbGenericTracker::track(), all passes of a frame, wall clock
  std::vector<double> point_cloud_ms;    // the depth image back-projected into its point cloud
  int lost_frames = 0;                   // frames where track() threw; the last pose stays
};

// Whether this build has ViSP (CMake's find_package(VISP) found it).
bool visp_built_in();

// ViSP's version, e.g. "3.5.0"; empty without ViSP.
std::string visp_version();

// One vpMbGenericTracker with its model loaded, for any number of runs.
class VispDepthTracker {
 public:
  // Loads a model (a closed triangle mesh in metres: positions, and index triples
  // counter-clockwise seen from outside), which reaches ViSP as a temporary .cao file, one
  // face per triangle. ViSP's loading time grows with the square of the faces (0.3, 2.0,
  // 13.5 and 56 s for 512, 1058, 2048 and 4050 triangles here): the bobbin subdivided for
  // the wide-angle lens, 20,444 triangles, would take about 24 minutes. Throws vkloco::Error
  // when the file cannot be written or this build has no ViSP.
  VispDepthTracker(const PinholeCamera& camera, const std::vector<Eigen::Vector3f>& positions,
                   const std::vector<std::uint32_t>& indices, const VispOptions& options);

  // Tracks the model through `depth_frames` after the first, starting from `c_T_o_first`,
  // its pose in the first frame. Frames are row-major, the camera's size, `depth_scale`
  // metres per unit, 0 = no measurement. Each frame gets `passes` track() calls: each
  // matches points to faces once, at the pose it starts from (the first at the last
  // frame's: ViSP predicts no motion), and ViSP then solves for the pose with them fixed.
  VispRun track(const std::vector<std::vector<std::uint16_t>>& depth_frames, double depth_scale,
                const Eigen::Isometry3d& c_T_o_first, unsigned passes);

  std::size_t faces() const;  // in the .cao model
  double setup_ms() const;    // writing and loading the .cao

  ~VispDepthTracker();
  VispDepthTracker(const VispDepthTracker&) = delete;
  VispDepthTracker& operator=(const VispDepthTracker&) = delete;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::cli
