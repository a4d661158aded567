#pragma once
// The tracker's tuning (TrackerOptions::icp, TrackerOptions::pyramid): the ICP's gates and
// robust weights, and how the depth pyramids separate surfaces.

#include <cmath>
#include <optional>

namespace vkloco::track {

// The robust weight of an ICP residual: none (least squares), Huber or Tukey.
enum class RobustKernel { none, huber, tukey };

// The association and solve of each ICP step (DESIGN.md, tracker step 5).
struct IcpOptions {
  double delta_d_m = 0.05;                   // largest 3-D distance of a correspondence
  // Largest angle between their normals, widened to 3x the captured normal's own angular
  // noise where that is larger (from depth_sigma_at_1m_m below).
  double delta_theta_rad = 45.0 * M_PI / 180.0;
  // Weights on the point-to-plane residual. Unweighted least squares takes in every
  // surface the model lacks or has in excess (a hand on a rim, a box touching the
  // object, the floor it stands on) and biases its minimum; a robust kernel whose scale
  // follows the data's own noise does not.
  RobustKernel robust = RobustKernel::tukey;
  // Huber's k or Tukey's c, metres. Unset: from the data at every step and level, as
  // kernel_factor x 1.4826 x the median absolute residual (the noise's sigma from its
  // median absolute deviation), but at least the residual below which robust_min_kept
  // of the correspondences lie, and never below robust_min_scale_m.
  std::optional<double> robust_scale_m;
  // The median follows the surfaces that already fit: when the pose is off along thin
  // parts (which only a finer level shows) or slides along a plane, most residuals are
  // near zero and the ones that would correct the pose lie far out. Covering at least
  // this share keeps them in: the unwinder started 2 cm off stalled without it. Surfaces
  // the model lacks that hide more than the rest stay in the cost.
  double robust_min_kept = 0.8;
  // The data-driven scale's lower bound. On noise-free frames the residuals' median
  // tends to zero as the pose converges, and a scale far below the prediction's error
  // rejects the few correspondences that would correct it: ray-cast noise-free frames of
  // the blocks through the WFOV lens, a prediction 0.4 mm wrong along one face, drifted
  // 11 mm with 0.1 mm and stay within 0.22 mm with 1 mm. Surfaces the model lacks at
  // more than a few millimetres from it (a 6 mm board on it) are still rejected.
  double robust_min_scale_m = 1e-3;
  // The depth sensor's random error, sigma(z) = depth_sigma_at_1m_m x (z / 1 m)^
  // depth_sigma_exponent (the Azure Kinect's law of sensor::DepthNoiseOptions, and its
  // default). A correspondence is weighted with the data-driven scale or kernel_factor x
  // sigma at its captured depth, whichever is larger: what the sensor's noise can explain
  // is no outlier. Where the step's residuals are smaller than the noise (noise-free or
  // smoothed frames), the few surfaces that alone pin a direction would otherwise fall
  // out of the cost: on noise-free ray-cast frames the unwinder, 2.4 m away, whose height
  // only its thin top faces pin, sank 38 cm. 0: the data-driven scale alone. A fixed
  // robust_scale_m is used as given. The same law widens the normal gate (delta_theta_rad).
  double depth_sigma_at_1m_m = 0.0015;
  double depth_sigma_exponent = 2.0;
};

// How the captured and model pyramids are built (tracker steps 2 and 4).
struct PyramidOptions {
  // Depths farther apart than this belong to different surfaces: downsampling does not
  // average them and normals are not taken across them.
  double depth_jump_m = 0.05;
};

}  // namespace vkloco::track
