// ViSP's dense depth tracker for `vkloco bench track` (built, as C++17, only where CMake
// found ViSP).
#include "bench_visp.hpp"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpPolygon3D.h>
#include <visp3/mbt/vpMbGenericTracker.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <streambuf>
#include <unistd.h>

#include "vkloco/files/files.hpp"

namespace vkloco::cli {
namespace {

double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

vpHomogeneousMatrix to_visp(const Eigen::Isometry3d& T) {
  vpHomogeneousMatrix M;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 4; ++c) M[r][c] = T(r, c);
  }
  return M;
}

Eigen::Isometry3d from_visp(const vpHomogeneousMatrix& M) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = M[unsigned(r)][unsigned(c)];
  }
  return T;
}

struct TriangleMesh {
  const std::vector<Eigen::Vector3f>& positions;
  const std::vector<std::uint32_t>& indices;
};

// Triangles without area give ViSP a face without a plane (a NaN normal); they cover no
// surface, so they are left out.
bool has_area(const TriangleMesh& mesh, std::size_t triangle) {
  const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * triangle]];
  const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * triangle + 1]];
  const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * triangle + 2]];
  return (b - a).cross(c - a).norm() > 1e-12f;
}

// ViSP's CAD format: the points, then each face as its point indices, counter-clockwise
// seen from outside (vpMbtPolygon::isVisible takes the face normal from that order); no
// lines, cylinders or circles. `faces` receives the number of faces written.
std::string cao_text(const TriangleMesh& mesh, std::size_t& faces) {
  std::string text = "V1\n# 3D points\n" + std::to_string(mesh.positions.size()) + "\n";
  char line[96];
  for (const Eigen::Vector3f& p : mesh.positions) {
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", double(p.x()), double(p.y()), double(p.z()));
    text += line;
  }
  std::string face_lines;
  faces = 0;
  for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
    if (!has_area(mesh, t)) continue;
    std::snprintf(line, sizeof line, "3 %u %u %u\n", mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
    face_lines += line;
    ++faces;
  }
  text += "# 3D lines\n0\n# Faces from 3D lines\n0\n# Faces from 3D points\n" + std::to_string(faces) + "\n";
  return text + face_lines + "# 3D cylinders\n0\n# 3D circles\n0\n";
}

// The .cao file ViSP loads, removed again when the bench is done with it.
class TemporaryCao {
 public:
  TemporaryCao(const TriangleMesh& mesh, std::size_t& faces)
      : path_(std::filesystem::temp_directory_path() / ("vkloco-bench-visp-" + std::to_string(::getpid()) + ".cao")) {
    files::write_file_atomically(path_, cao_text(mesh, faces));
  }
  ~TemporaryCao() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TemporaryCao(const TemporaryCao&) = delete;
  TemporaryCao& operator=(const TemporaryCao&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// ViSP writes its model summary to std::cout and, in Debian's build, one line to std::cerr
// for every face that projects onto fewer than three pixels (hundreds a frame here);
// stdout must carry only the bench's figures and its JSON line. Silenced while ViSP runs.
class SilencedStreams {
 public:
  SilencedStreams() : out_(std::cout.rdbuf(&discard_)), err_(std::cerr.rdbuf(&discard_)) {}
  ~SilencedStreams() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  SilencedStreams(const SilencedStreams&) = delete;
  SilencedStreams& operator=(const SilencedStreams&) = delete;

 private:
  struct Discard : std::streambuf {
    int overflow(int c) override { return traits_type::not_eof(c); }
  };
  Discard discard_;
  std::streambuf* out_;
  std::streambuf* err_;
};

void configure(vpMbGenericTracker& tracker, const PinholeCamera& camera, const VispOptions& o) {
  tracker.setCameraParameters(vpCameraParameters(camera.fx, camera.fy, camera.cx, camera.cy));
  tracker.setDepthDenseSamplingStep(o.sampling_step_px, o.sampling_step_px);
  tracker.setAngleAppear(vpMath::rad(o.angle_appear_deg));
  tracker.setAngleDisappear(vpMath::rad(o.angle_disappear_deg));
  tracker.setScanLineVisibilityTest(o.scan_line_visibility);
  tracker.setNearClippingDistance(o.near_clip_m);
  tracker.setFarClippingDistance(o.far_clip_m);
  tracker.setClipping(vpPolygon3D::NEAR_CLIPPING | vpPolygon3D::FAR_CLIPPING | vpPolygon3D::FOV_CLIPPING);
  tracker.setMaxIter(o.max_iterations);
}

// ViSP takes depth as one 3-D point per pixel in the camera frame, z = 0 for none, in maps
// keyed by its camera's name.
class PointCloudInput {
 public:
  PointCloudInput(const PinholeCamera& camera, const std::string& name, const vpImage<unsigned char>& image)
      : camera_(camera),
        points_(std::size_t(camera.width) * std::size_t(camera.height), vpColVector(3)),
        images_{{name, &image}},
        clouds_{{name, &points_}},
        widths_{{name, unsigned(camera.width)}},
        heights_{{name, unsigned(camera.height)}} {}

  void back_project(const std::vector<std::uint16_t>& depth, double depth_scale) {
    for (int v = 0; v < camera_.height; ++v) {
      for (int u = 0; u < camera_.width; ++u) {
        const std::size_t i = std::size_t(v) * std::size_t(camera_.width) + std::size_t(u);
        const double z_m = depth[i] * depth_scale;
        vpColVector& p = points_[i];
        p[0] = (u - camera_.cx) / camera_.fx * z_m;
        p[1] = (v - camera_.cy) / camera_.fy * z_m;
        p[2] = z_m;
      }
    }
  }

  void track(vpMbGenericTracker& tracker) { tracker.track(images_, clouds_, widths_, heights_); }

 private:
  PinholeCamera camera_;
  std::vector<vpColVector> points_;
  std::map<std::string, const vpImage<unsigned char>*> images_;
  std::map<std::string, const std::vector<vpColVector>*> clouds_;
  std::map<std::string, unsigned> widths_, heights_;
};

// One frame's passes; false when ViSP threw (too few features, a singular system). ViSP
// has no lost state, so such a frame counts as lost and tracking goes on from the last
// pose, as vkloco's does.
bool track_frame(vpMbGenericTracker& tracker, PointCloudInput& input, unsigned passes,
                 const vpImage<unsigned char>& image, vpHomogeneousMatrix& c_M_o) {
  try {
    for (unsigned pass = 0; pass < passes; ++pass) input.track(tracker);
    tracker.getPose(c_M_o);
    return true;
  } catch (const vpException&) {
    tracker.initFromPose(image, c_M_o);
    return false;
  }
}

}  // namespace

bool visp_built_in() { return true; }

std::string visp_version() {
  return std::to_string(VISP_VERSION_MAJOR) + "." + std::to_string(VISP_VERSION_MINOR) + "." +
         std::to_string(VISP_VERSION_PATCH);
}

struct VispDepthTracker::State {
  vpMbGenericTracker tracker{1, vpMbGenericTracker::DEPTH_DENSE_TRACKER};
  // Depth-only tracking reads no intensities, but the API takes an image of the frame's size.
  vpImage<unsigned char> image;
  std::optional<PointCloudInput> input;
  std::size_t faces = 0;
  double setup_ms = 0.0;
};

VispDepthTracker::VispDepthTracker(const PinholeCamera& camera, const std::vector<Eigen::Vector3f>& positions,
                                   const std::vector<std::uint32_t>& indices, const VispOptions& options)
    : state_(std::make_unique<State>()) {
  const SilencedStreams silenced;
  State& s = *state_;
  const auto start = std::chrono::steady_clock::now();
  const TemporaryCao cao({positions, indices}, s.faces);
  configure(s.tracker, camera, options);
  s.tracker.loadModel(cao.path().string());
  s.setup_ms = elapsed_ms(start);
  s.image.resize(unsigned(camera.height), unsigned(camera.width), 0);
  s.input.emplace(camera, s.tracker.getCameraNames().front(), s.image);
}

VispDepthTracker::~VispDepthTracker() = default;

std::size_t VispDepthTracker::faces() const { return state_->faces; }
double VispDepthTracker::setup_ms() const { return state_->setup_ms; }

VispRun VispDepthTracker::track(const std::vector<std::vector<std::uint16_t>>& depth_frames, double depth_scale,
                                const Eigen::Isometry3d& c_T_o_first, unsigned passes) {
  const SilencedStreams silenced;
  State& s = *state_;
  vpHomogeneousMatrix c_M_o = to_visp(c_T_o_first);
  s.tracker.initFromPose(s.image, c_M_o);
  VispRun run;
  for (std::size_t f = 1; f < depth_frames.size(); ++f) {
    const auto cloud_start = std::chrono::steady_clock::now();
    s.input->back_project(depth_frames[f], depth_scale);
    run.point_cloud_ms.push_back(elapsed_ms(cloud_start));
    const auto track_start = std::chrono::steady_clock::now();
    run.lost_frames += track_frame(s.tracker, *s.input, passes, s.image, c_M_o) ? 0 : 1;
    run.track_ms.push_back(elapsed_ms(track_start));
    run.c_T_o.push_back(from_visp(c_M_o));
  }
  return run;
}

}  // namespace vkloco::cli
