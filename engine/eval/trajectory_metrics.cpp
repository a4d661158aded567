#include "vkloco/eval/trajectory_metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "vkloco/error.hpp"

namespace vkloco::eval {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds);
  return text;
}

void require_positive_seconds(const char* name, double seconds) {
  if (!(std::isfinite(seconds) && seconds > 0.0)) {
    throw Error(std::string(name) + " must be > 0 seconds, got " + seconds_text(seconds));
  }
}

bool increasing(std::span<const io::StampedPose> poses) {
  return std::adjacent_find(poses.begin(), poses.end(), [](const io::StampedPose& a, const io::StampedPose& b) {
           return !(a.timestamp_s < b.timestamp_s);
         }) == poses.end();
}

// The index in `stamps` (increasing) nearest to `t`, the earlier one on a tie.
std::size_t closest_index(const std::vector<double>& stamps, double t) {
  const auto after = std::lower_bound(stamps.begin(), stamps.end(), t);
  if (after == stamps.begin()) return 0;
  if (after == stamps.end()) return stamps.size() - 1;
  const auto before = after - 1;
  return std::size_t((t - *before <= *after - t ? before : after) - stamps.begin());
}

// The relative motion's error as evaluate_rpe.py forms it: ominus(ominus(est_j, est_i),
// ominus(ref_j, ref_i)) with ominus(a, b) = a^-1 b.
Eigen::Isometry3d relative_motion_error(const Eigen::Isometry3d& est_i, const Eigen::Isometry3d& est_j,
                                        const Eigen::Isometry3d& ref_i, const Eigen::Isometry3d& ref_j) {
  const Eigen::Isometry3d est_motion = est_i.inverse() * est_j;
  const Eigen::Isometry3d ref_motion = ref_i.inverse() * ref_j;
  return est_motion * ref_motion.inverse();
}

}  // namespace

std::vector<Match> associate(std::span<const io::StampedPose> ref, std::span<const io::StampedPose> est,
                             double max_difference_s) {
  require_positive_seconds("max_difference_s", max_difference_s);
  if (!increasing(ref)) throw Error("the REF trajectory's stamps must increase");
  if (!increasing(est)) throw Error("the EST trajectory's stamps must increase");
  // Candidates within the window, found by bisection instead of associate.py's all pairs;
  // the greedy pass over them is the script's.
  struct Candidate {
    double difference_s;
    std::size_t ref_index;
    std::size_t est_index;
  };
  std::vector<Candidate> candidates;
  for (std::size_t e = 0; e < est.size(); ++e) {
    const double t = est[e].timestamp_s;
    auto r = std::lower_bound(ref.begin(), ref.end(), t - max_difference_s,
                              [](const io::StampedPose& p, double s) { return p.timestamp_s < s; });
    for (; r != ref.end() && r->timestamp_s < t + max_difference_s; ++r) {
      const double difference_s = std::abs(r->timestamp_s - t);
      if (difference_s < max_difference_s) candidates.push_back({difference_s, std::size_t(r - ref.begin()), e});
    }
  }
  // Stamps increase with the indices, so (difference, REF index, EST index) orders as the
  // script's (difference, REF stamp, EST stamp) tuples.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.difference_s, a.ref_index, a.est_index) < std::tie(b.difference_s, b.ref_index, b.est_index);
  });
  std::vector<bool> ref_used(ref.size(), false);
  std::vector<bool> est_used(est.size(), false);
  std::vector<Match> matches;
  for (const Candidate& c : candidates) {
    if (ref_used[c.ref_index] || est_used[c.est_index]) continue;
    ref_used[c.ref_index] = true;
    est_used[c.est_index] = true;
    matches.push_back({c.ref_index, c.est_index});
  }
  std::sort(matches.begin(), matches.end(), [](const Match& a, const Match& b) { return a.est_index < b.est_index; });
  return matches;
}

ErrorStatistics error_statistics(std::span<const double> errors) {
  ErrorStatistics s;
  if (errors.empty()) return s;
  const double n = double(errors.size());
  double sum = 0.0;
  double sum_squares = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_squares += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_squares / n);
  double spread = 0.0;
  for (const double e : errors) spread += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(spread / n);
  std::vector<double> sorted(errors.begin(), errors.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t half = sorted.size() / 2;
  s.median = sorted.size() % 2 == 1 ? sorted[half] : 0.5 * (sorted[half - 1] + sorted[half]);
  s.min = sorted.front();
  s.max = sorted.back();
  return s;
}

AteResult absolute_trajectory_error(std::span<const io::StampedPose> ref, std::span<const io::StampedPose> est,
                                    const AteOptions& options) {
  const std::vector<Match> matches = associate(ref, est, options.max_difference_s);
  const std::size_t needed = options.align ? 3 : 1;
  if (matches.size() < needed) {
    throw Error("the absolute trajectory error needs at least " + std::to_string(needed) +
                " associated poses" + (options.align ? " to align the trajectories" : "") + ", got " +
                std::to_string(matches.size()) + " (EST stamps within " + seconds_text(options.max_difference_s) +
                " s of a REF stamp; " + std::to_string(ref.size()) + " REF and " + std::to_string(est.size()) +
                " EST poses)");
  }
  Eigen::Matrix3Xd est_positions(3, Eigen::Index(matches.size()));
  Eigen::Matrix3Xd ref_positions(3, Eigen::Index(matches.size()));
  for (std::size_t k = 0; k < matches.size(); ++k) {
    est_positions.col(Eigen::Index(k)) = est[matches[k].est_index].pose.translation();
    ref_positions.col(Eigen::Index(k)) = ref[matches[k].ref_index].pose.translation();
  }
  AteResult result;
  result.pairs = matches.size();
  if (options.align) result.ref_T_est.matrix() = Eigen::umeyama(est_positions, ref_positions, false);
  const Eigen::Matrix3Xd residuals = (result.ref_T_est * est_positions) - ref_positions;
  result.residuals_m.resize(matches.size());
  for (std::size_t k = 0; k < matches.size(); ++k) result.residuals_m[k] = residuals.col(Eigen::Index(k)).norm();
  result.translation_m = error_statistics(result.residuals_m);
  return result;
}

RpeResult relative_pose_error(std::span<const io::StampedPose> ref, std::span<const io::StampedPose> est,
                              const RpeOptions& options) {
  require_positive_seconds("delta_s", options.delta_s);
  const std::vector<Match> matches = associate(ref, est, options.max_difference_s);
  std::vector<double> stamps(matches.size());
  for (std::size_t k = 0; k < matches.size(); ++k) stamps[k] = est[matches[k].est_index].timestamp_s;

  std::vector<double> translation_m, rotation_deg, translation_m_per_s, rotation_deg_per_s;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const std::size_t j = closest_index(stamps, stamps[i] + options.delta_s);
    if (j <= i || j + 1 == matches.size()) continue;
    const Eigen::Isometry3d error = relative_motion_error(
        est[matches[i].est_index].pose, est[matches[j].est_index].pose, ref[matches[i].ref_index].pose,
        ref[matches[j].ref_index].pose);
    const double interval_s = stamps[j] - stamps[i];
    translation_m.push_back(error.translation().norm());
    rotation_deg.push_back(Eigen::AngleAxisd(error.rotation()).angle() * kDegPerRad);
    translation_m_per_s.push_back(translation_m.back() / interval_s);
    rotation_deg_per_s.push_back(rotation_deg.back() / interval_s);
  }
  if (translation_m.empty()) {
    throw Error("the relative pose error found no pose pair " + seconds_text(options.delta_s) + " s apart among " +
                std::to_string(matches.size()) + " associated poses (EST stamps within " +
                seconds_text(options.max_difference_s) + " s of a REF stamp; " + std::to_string(ref.size()) +
                " REF and " + std::to_string(est.size()) + " EST poses)");
  }
  RpeResult result;
  result.matched = matches.size();
  result.pairs = translation_m.size();
  result.translation_m = error_statistics(translation_m);
  result.rotation_deg = error_statistics(rotation_deg);
  result.translation_m_per_s = error_statistics(translation_m_per_s);
  result.rotation_deg_per_s = error_statistics(rotation_deg_per_s);
  return result;
}

}  // namespace vkloco::eval
