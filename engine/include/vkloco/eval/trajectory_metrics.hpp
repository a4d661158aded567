#pragma once
// The TUM RGB-D benchmark's trajectory metrics (Sturm et al., IROS 2012, section VI; its
// tools associate.py, evaluate_ate.py and evaluate_rpe.py): an estimated trajectory EST
// against a reference REF, both as io::read_tum_trajectory returns them (stamps increasing).
// Errors are vkloco::Error; they name the option or the count, not the files (the caller
// knows those).

#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "vkloco/io/trajectory.hpp"

namespace vkloco::eval {

// One REF pose and the EST pose associated with it, by index into each trajectory.
struct Match {
  std::size_t ref_index = 0;
  std::size_t est_index = 0;
};

// associate.py's rule: every (REF, EST) pair whose stamps differ by less than
// `max_difference_s` is a candidate; candidates are taken greedily by increasing difference
// (ties by REF stamp, then EST stamp), each stamp used at most once. Sorted by EST index.
std::vector<Match> associate(std::span<const io::StampedPose> ref, std::span<const io::StampedPose> est,
                             double max_difference_s);

// Mean, spread and extremes of non-negative errors; std is the population standard
// deviation (numpy.std, as the TUM tools print it). All zero for no errors.
struct ErrorStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};
// The statistics of `errors`; all zero for none.
ErrorStatistics error_statistics(std::span<const double> errors);

// How EST is associated with and aligned to REF for the ATE.
struct AteOptions {
  double max_difference_s = 0.02;  // association window, seconds (associate.py's default)
  bool align = true;               // rigid alignment of EST onto REF; false: identity
};

// The absolute trajectory error of EST against REF.
struct AteResult {
  std::size_t pairs = 0;                                          // associated poses
  Eigen::Isometry3d ref_T_est = Eigen::Isometry3d::Identity();    // applied to EST's positions
  ErrorStatistics translation_m;                                  // |ref_T_est * p_est - p_ref|
  std::vector<double> residuals_m;                                // per pair, in EST order
};

// Absolute trajectory error: positions of associated poses, EST aligned onto REF by the
// rotation and translation (no scale) minimizing the squared residuals (Horn 1987, here
// Umeyama 1991 through Eigen::umeyama). Throws with fewer than 3 associated pairs (1
// without alignment).
AteResult absolute_trajectory_error(std::span<const io::StampedPose> ref, std::span<const io::StampedPose> est,
                                    const AteOptions& options = {});

// How EST is associated with REF for the RPE.
struct RpeOptions {
  double max_difference_s = 0.02;  // association window, seconds
  double delta_s = 1.0;            // the interval the relative motions span, seconds
};

// The relative pose error of EST against REF over delta_s.
struct RpeResult {
  std::size_t matched = 0;   // EST poses associated with a REF pose
  std::size_t pairs = 0;     // (i, j) pose pairs compared
  ErrorStatistics translation_m;
  ErrorStatistics rotation_deg;
  ErrorStatistics translation_m_per_s;   // each pair's error over its own EST interval
  ErrorStatistics rotation_deg_per_s;
};

// Relative pose error, evaluate_rpe.py with --fixed_delta --delta_unit s: among the EST
// poses associated with REF, each pose i is paired with the pose j whose stamp is closest
// to stamp_i + delta_s, and, as in the script, pairs whose j is the last such pose are
// skipped (their interval may be cut short by the end). The error of a pair is
// (est_i^-1 est_j) (ref_i^-1 ref_j)^-1, its translation's norm and its rotation's angle,
// as the script computes them; the rates divide each by stamp_j - stamp_i (EST's). Every
// pair is used (the script samples 10,000 at random beyond that). Throws without a pair.
RpeResult relative_pose_error(std::span<const io::StampedPose> ref, std::span<const io::StampedPose> est,
                              const RpeOptions& options = {});

}  // namespace vkloco::eval
