#pragma once
// The frames `vkloco-prof run` profiles, read or rendered before profiling starts, and the
// objects it tracks in them from their first true pose.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/mesh/mesh.hpp"

namespace vkloco::prof {

struct TrackedObject {
  std::string name;
  mesh::Model model;        // as its file (or the scenario) gives it
  mesh::Mesh mesh;          // as the tracker draws it (track::tracked_mesh)
  Eigen::Isometry3d c_T_o;  // at the first frame
};

struct ProfiledInput {
  camera::Calibration calibration;
  std::vector<io::DepthImage> depth;
  std::vector<TrackedObject> objects;
};

// `frames` frames of a scenario of the synthetic Kinect (depth only, GPU render, 30 Hz)
// through `calibration`; its objects with ground truth are tracked. vkloco::Error for an
// unknown scenario or one without such an object.
ProfiledInput scenario_input(const gpu::Context& context, const std::string& scenario,
                             const std::string& models_dir, const camera::Calibration& calibration, int frames);

// The first `frames` depth frames of a sequence folder, and the models (files named by
// their objects.txt names) from their poses at its first frame. vkloco::Error for too few
// frames or a model without such a pose.
ProfiledInput sequence_input(const std::string& folder, const std::vector<std::string>& models, int frames);

// `input` with each object tracked `copies` times (the copies named "<name>#2", ...): how
// the cost grows with the number of objects.
ProfiledInput with_object_copies(const ProfiledInput& input, int copies);

// `input` with every object's model subdivided for the lens from `nearest_m` on
// (track::tracked_mesh; <= 0: its triangles as they are): how the cost grows with the
// triangles drawn.
ProfiledInput with_subdivision(const ProfiledInput& input, double nearest_m);

}  // namespace vkloco::prof
