#include "vkloco/slam/slam.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <deque>
#include <future>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>

#include <opencv2/calib3d.hpp>

#include "features.hpp"
#include "loop_gate.hpp"
#include "optimization.hpp"
#include "vkloco/error.hpp"
#include "vkloco/slam/place_recognition.hpp"

namespace vkloco::slam {

std::string_view to_string(Mode mode) {
  switch (mode) {
    case Mode::mapping: return "mapping";
    case Mode::localization: return "localization";
    case Mode::map_localize: return "map-localize";
  }
  return "unknown";
}

Mode parse_mode(std::string_view name) {
  for (Mode m : {Mode::mapping, Mode::localization, Mode::map_localize}) {
    if (to_string(m) == name) return m;
  }
  throw Error("unknown SLAM mode '" + std::string(name) +
              "': expected mapping, localization or map-localize");
}

std::string_view to_string(TrackingState state) {
  switch (state) {
    case TrackingState::tracking: return "tracking";
    case TrackingState::relocalized: return "relocalized";
    case TrackingState::lost: return "lost";
  }
  return "unknown";
}

namespace {

// Matching: a descriptor pair is similar below this Hamming distance (of 256 bits), and a
// match is kept only if the second-best candidate is clearly worse.
constexpr int kMaxDescriptorDistance = 64;
constexpr double kBestToSecondRatio = 0.8;
// Search radii (undistorted pixels at octave 0) around a projected map point: from the
// motion guess, then again from the refined pose.
constexpr double kGuessRadiusPx = 15.0;
constexpr double kWideRadiusPx = 40.0;
constexpr double kRefinedRadiusPx = 5.0;
// A motion-model guess that moves the camera this far from its last pose is also checked
// against the last pose; the latter wins with this many times the inliers.
constexpr double kFastMotionM = 0.02;
constexpr double kFastMotionRad = 2.0 * M_PI / 180.0;
constexpr double kBetterGuessRatio = 1.25;
// A pose needs this many inlier matches to count as tracked, more when it comes from a
// search that did not start at the motion guess.
constexpr int kMinTrackedInliers = 20;
constexpr int kMinRelocalizedInliers = 40;
// The local map: the keyframes that saw most of the last frame's points, and theirs.
constexpr std::size_t kLocalKeyframes = 12;
// Local bundle adjustment: the new keyframe and its most covisible neighbours.
constexpr std::size_t kBundleKeyframes = 10;
constexpr int kMinCovisibility = 15;
// A new keyframe when the tracked points fall below this share of the reference
// keyframe's, or below an absolute count.
constexpr double kThinTrackingRatio = 0.6;
constexpr int kThinTrackingInliers = 100;
// Loop closure: candidates per keyframe, verified matches needed, keyframes between.
constexpr std::size_t kLoopCandidates = 3;
constexpr int kMinLoopInliers = 60;
constexpr std::size_t kKeyframesBetweenLoops = 10;
constexpr std::size_t kRelocalizationCandidates = 5;

struct KeyframeState {
  Keyframe keyframe;
  std::map<KeyframeId, int> covisibility;  // shared points with each other keyframe
  int tracked_points = 0;                  // points tracked in the frame it was made of
};

struct PointState {
  MapPoint point;
  std::vector<std::pair<KeyframeId, int>> observations;  // keyframe, feature index
};

// A frame's pose as recorded: relative to its reference keyframe, so that later
// optimizations of that keyframe move it too.
struct FrameRecord {
  double timestamp_s = 0.0;
  KeyframeId reference = 0;
  Eigen::Isometry3d ref_T_c = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();  // when its keyframe is gone
  TrackingState state = TrackingState::tracking;
};

// A frame's feature matched to a map point.
struct Match {
  int feature = 0;
  PointId point = 0;
};

double rotation_angle_rad(const Eigen::Matrix3d& r) {
  return Eigen::AngleAxisd(r).angle();
}

Observation observation_of(const Feature& f, double close_depth_m) {
  Observation o;
  o.xy = f.xy.cast<double>();
  o.depth_m = f.depth_m > 0.0f && f.depth_m <= close_depth_m ? f.depth_m : 0.0;
  o.sigma_px = std::pow(kOrbScaleFactor, f.octave);
  return o;
}

void check_frame(const RgbdFrame& frame, const camera::Intrinsics& camera) {
  const auto describe = [](const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " of type " +
           std::to_string(m.type());
  };
  const std::string expected = std::to_string(camera.width) + "x" + std::to_string(camera.height);
  if (frame.gray.type() != CV_8UC1 || frame.gray.cols != camera.width ||
      frame.gray.rows != camera.height) {
    throw Error("SLAM frame at t = " + std::to_string(frame.timestamp_s) + ": the grey image is " +
                describe(frame.gray) + ", expected " + expected + " CV_8UC1");
  }
  if (frame.depth_m.type() != CV_32FC1 || frame.depth_m.cols != camera.width ||
      frame.depth_m.rows != camera.height) {
    throw Error("SLAM frame at t = " + std::to_string(frame.timestamp_s) + ": the depth image is " +
                describe(frame.depth_m) + ", expected " + expected + " CV_32FC1");
  }
}

}  // namespace

struct Slam::Impl {
  camera::Intrinsics camera;
  SlamOptions options;
  FeatureExtractor extractor;
  ResidualScale scale;
  int threads = 1;

  std::map<KeyframeId, KeyframeState> keyframes;
  std::map<PointId, PointState> points;
  std::vector<Link> links;
  std::map<std::string, std::string> metadata;
  Enrichment enrichment;  // the prior map's, carried through unchanged (map.hpp)
  PlaceIndex places;
  KeyframeId next_keyframe = 0;
  PointId next_point = 0;

  // Tracking state.
  bool has_pose = false;
  Eigen::Isometry3d last_w_T_c = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d velocity = Eigen::Isometry3d::Identity();  // last motion, c_prev_T_c
  double velocity_s = 0.0;  // the time that motion took; 0: no motion known
  double last_timestamp_s = 0.0;
  std::optional<Eigen::Isometry3d> last_odom_T_c;
  KeyframeId reference = 0;
  KeyframeId last_keyframe = -1;
  std::vector<PointId> last_points;  // inlier points of the last tracked frame
  std::size_t keyframes_since_loop = 0;

  std::deque<FrameRecord> records;  // the most recent SlamOptions::trajectory_frames, or all
  SlamStats counts;

  // The background local bundle adjustment (not in deterministic mode): a copy of its
  // problem is solved on a worker thread and written back by the tracking thread.
  std::future<std::pair<BundleProblem, BundleResult>> background;
  KeyframeId waiting_keyframe = -1;

  Impl(const camera::Intrinsics& camera_in, const SlamOptions& options_in)
      : camera(camera_in),
        options(options_in),
        extractor(camera_in, FeatureOptions{options_in.orb_features, options_in.min_depth_m,
                                            options_in.max_depth_m}) {
    scale = ResidualScale{camera.fx, camera.fy, camera.fx * kVirtualBaselineM};
    threads = options.deterministic ? 1 : 2;
  }

  // ---- Map bookkeeping -------------------------------------------------------------

  void add_observation(KeyframeState& kf, int feature, PointId point_id) {
    PointState& point = points.at(point_id);
    for (const auto& [other, index] : point.observations) {
      if (other == kf.keyframe.id) return;  // one observation per keyframe
    }
    for (const auto& [other, index] : point.observations) {
      kf.covisibility[other] += 1;
      keyframes.at(other).covisibility[kf.keyframe.id] += 1;
    }
    point.observations.emplace_back(kf.keyframe.id, feature);
    kf.keyframe.features[static_cast<std::size_t>(feature)].point = point_id;
  }

  void remove_observation(KeyframeId kf_id, int feature) {
    KeyframeState& kf = keyframes.at(kf_id);
    Feature& f = kf.keyframe.features[static_cast<std::size_t>(feature)];
    if (f.point == kNoPoint) return;
    PointState& point = points.at(f.point);
    const PointId point_id = f.point;
    f.point = kNoPoint;
    std::erase_if(point.observations, [&](const auto& o) { return o.first == kf_id; });
    for (const auto& [other, index] : point.observations) {
      if (--kf.covisibility[other] <= 0) kf.covisibility.erase(other);
      auto& back = keyframes.at(other).covisibility;
      if (--back[kf_id] <= 0) back.erase(kf_id);
    }
    if (point.observations.empty()) points.erase(point_id);
  }

  bool is_fixed_keyframe(KeyframeId id) const {
    return options.mode == Mode::map_localize &&
           keyframes.at(id).keyframe.layer == Layer::prior;
  }

  Layer new_layer() const {
    return options.mode == Mode::map_localize ? Layer::temporary : Layer::prior;
  }

  // ---- Matching ----------------------------------------------------------------------

  // The local map: points of the keyframes that saw most of the last frame's points,
  // or of the reference keyframe and its covisible ones.
  std::vector<KeyframeId> local_keyframes() const {
    std::map<KeyframeId, int> votes;
    for (PointId id : last_points) {
      auto it = points.find(id);
      if (it == points.end()) continue;
      for (const auto& [kf, index] : it->second.observations) votes[kf] += 1;
    }
    if (keyframes.contains(reference)) {
      votes[reference] += 1 << 20;
      for (const auto& [kf, weight] : keyframes.at(reference).covisibility) votes[kf] += weight;
    }
    std::vector<std::pair<int, KeyframeId>> ranked;
    for (const auto& [kf, v] : votes) ranked.emplace_back(-v, kf);
    std::sort(ranked.begin(), ranked.end());
    std::vector<KeyframeId> local;
    for (std::size_t i = 0; i < ranked.size() && i < kLocalKeyframes; ++i) {
      local.push_back(ranked[i].second);
    }
    return local;
  }

  std::vector<PointId> points_of(const std::vector<KeyframeId>& kfs) const {
    std::set<PointId> ids;
    for (KeyframeId kf : kfs) {
      for (const Feature& f : keyframes.at(kf).keyframe.features) {
        if (f.point != kNoPoint) ids.insert(f.point);
      }
    }
    return {ids.begin(), ids.end()};
  }

  // Each point projected with the pose, matched to the most similar feature near it.
  std::vector<Match> search_by_projection(const std::vector<Feature>& features,
                                          const FeatureGrid& grid,
                                          const std::vector<PointId>& candidates,
                                          const Eigen::Isometry3d& w_T_c, double radius_px) const {
    const Eigen::Isometry3d c_T_w = w_T_c.inverse();
    std::vector<int> best_point_distance(features.size(), 256);
    std::vector<PointId> best_point(features.size(), kNoPoint);
    std::vector<int> nearby;
    for (PointId id : candidates) {
      const PointState& ps = points.at(id);
      const Eigen::Vector3d p_c = c_T_w * ps.point.position_w;
      if (p_c.z() < options.min_depth_m) continue;
      const auto px = extractor.model().project(p_c);
      if (!px || px->x() < -0.5 || px->y() < -0.5 || px->x() > camera.width - 0.5 ||
          px->y() > camera.height - 0.5) {
        continue;
      }
      const Eigen::Vector2d uv(camera.fx * p_c.x() / p_c.z() + camera.cx,
                               camera.fy * p_c.y() / p_c.z() + camera.cy);
      grid.candidates(uv, radius_px, 0, kOrbLevels - 1, nearby);
      int best = 256, second = 256, best_index = -1;
      for (int i : nearby) {
        const int d = descriptor_distance(ps.point.descriptor, features[static_cast<std::size_t>(i)].descriptor);
        if (d < best) {
          second = best;
          best = d;
          best_index = i;
        } else if (d < second) {
          second = d;
        }
      }
      if (best_index < 0 || best > kMaxDescriptorDistance) continue;
      if (second < 256 && best > kBestToSecondRatio * second) continue;
      const auto fi = static_cast<std::size_t>(best_index);
      if (best < best_point_distance[fi]) {
        best_point_distance[fi] = best;
        best_point[fi] = id;
      }
    }
    std::vector<Match> matches;
    for (std::size_t i = 0; i < features.size(); ++i) {
      if (best_point[i] != kNoPoint) matches.push_back({static_cast<int>(i), best_point[i]});
    }
    return matches;
  }

  // Every feature against every candidate point by descriptor alone, for poses without
  // a usable guess (relocalization, a loop, a lost motion model).
  std::vector<Match> match_by_descriptor(const std::vector<Feature>& features,
                                         const std::vector<PointId>& candidates) const {
    std::vector<Match> matches;
    std::set<PointId> used;
    // The candidates' descriptors side by side: the inner loop runs features x points times.
    std::vector<Descriptor> descriptors;
    descriptors.reserve(candidates.size());
    for (PointId id : candidates) descriptors.push_back(points.at(id).point.descriptor);
    for (std::size_t i = 0; i < features.size(); ++i) {
      int best = 256, second = 256;
      PointId best_id = kNoPoint;
      for (std::size_t j = 0; j < descriptors.size(); ++j) {
        const int d = descriptor_distance(descriptors[j], features[i].descriptor);
        if (d < best) {
          second = best;
          best = d;
          best_id = candidates[j];
        } else if (d < second) {
          second = d;
        }
      }
      if (best_id == kNoPoint || best > kMaxDescriptorDistance) continue;
      if (second < 256 && best > 0.75 * second) continue;
      if (!used.insert(best_id).second) continue;
      matches.push_back({static_cast<int>(i), best_id});
    }
    return matches;
  }

  std::vector<PointMatch> point_matches(const std::vector<Feature>& features,
                                        const std::vector<Match>& matches) const {
    std::vector<PointMatch> out;
    out.reserve(matches.size());
    for (const Match& m : matches) {
      out.push_back({points.at(m.point).point.position_w,
                     observation_of(features[static_cast<std::size_t>(m.feature)], options.close_depth_m)});
    }
    return out;
  }

  // The pose from matches without a guess: PnP RANSAC on the rays, then refinement.
  // A pose from PnP, and the RANSAC inliers it was refined on (its `inlier` flags are
  // per entry of `matches`).
  struct PnpEstimate : PoseEstimate {
    std::vector<Match> matches;
  };

  std::optional<PnpEstimate> solve_pnp(const std::vector<Feature>& features,
                                        const std::vector<Match>& matches) const {
    if (matches.size() < 10) return std::nullopt;
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const Match& m : matches) {
      const Eigen::Vector3d& p = points.at(m.point).point.position_w;
      const Feature& f = features[static_cast<std::size_t>(m.feature)];
      object.emplace_back(p.x(), p.y(), p.z());
      image.emplace_back(f.xy.x(), f.xy.y());
    }
    cv::Mat rvec, tvec;
    std::vector<int> inliers;
    const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
    // Rays are normalized, so the reprojection bound is in units of 1 / fx.
    const bool ok = cv::solvePnPRansac(object, image, identity, cv::noArray(), rvec, tvec, false,
                                       200, static_cast<float>(4.0 / camera.fx), 0.99, inliers,
                                       cv::SOLVEPNP_EPNP);
    if (!ok || static_cast<int>(inliers.size()) < 10) return std::nullopt;
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    Eigen::Isometry3d c_T_w = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) c_T_w.linear()(i, j) = r.at<double>(i, j);
      c_T_w.translation()(i) = tvec.at<double>(i);
    }
    std::vector<Match> kept;
    for (int i : inliers) kept.push_back(matches[static_cast<std::size_t>(i)]);
    PnpEstimate estimate{refine_pose(c_T_w.inverse(), point_matches(features, kept), scale), {}};
    estimate.matches = std::move(kept);
    return estimate;
  }

  // ---- Tracking ----------------------------------------------------------------------

  struct Tracked {
    Eigen::Isometry3d w_T_c;
    std::vector<Match> inliers;
    int matches = 0;
  };

  // Matches by projection from `guess` in the local map, refines, then searches again
  // from the refined pose with a tight radius for the final estimate.
  std::optional<Tracked> track_local_map(const std::vector<Feature>& features, const FeatureGrid& grid,
                                         const Eigen::Isometry3d& guess, double radius_px,
                                         int min_inliers) const {
    const std::vector<PointId> local = points_of(local_keyframes());
    std::vector<Match> matches = search_by_projection(features, grid, local, guess, radius_px);
    if (static_cast<int>(matches.size()) < min_inliers) return std::nullopt;
    PoseEstimate estimate = refine_pose(guess, point_matches(features, matches), scale);
    if (estimate.inliers < min_inliers) return std::nullopt;
    matches = search_by_projection(features, grid, local, estimate.w_T_c, kRefinedRadiusPx);
    estimate = refine_pose(estimate.w_T_c, point_matches(features, matches), scale);
    if (estimate.inliers < min_inliers) return std::nullopt;
    Tracked tracked{estimate.w_T_c, {}, static_cast<int>(matches.size())};
    for (std::size_t i = 0; i < matches.size(); ++i) {
      if (estimate.inlier[i]) tracked.inliers.push_back(matches[i]);
    }
    return tracked;
  }

  // Candidates from place recognition, each verified by PnP and then by the local map
  // around it; the best-supported pose wins.
  // Candidates from place recognition, best first, each given a first pose by PnP on its
  // own points (matching every feature against a wider neighbourhood costs more than the
  // budget in a large map) and confirmed by the local-map search around that pose; the
  // first confirmed wins.
  std::optional<Tracked> relocalize(const std::vector<Feature>& features, const FeatureGrid& grid) {
    std::vector<Descriptor> descriptors;
    for (const Feature& f : features) descriptors.push_back(f.descriptor);
    const KeyframeId saved_reference = reference;
    const std::vector<PointId> saved_points = last_points;
    for (const PlaceCandidate& c : places.query(descriptors, kRelocalizationCandidates)) {
      const auto pnp = solve_pnp(features, match_by_descriptor(features, points_of({c.keyframe})));
      if (!pnp || pnp->inliers < kMinRelocalizedInliers / 2) continue;
      reference = c.keyframe;
      last_points.clear();
      auto tracked = track_local_map(features, grid, pnp->w_T_c, kGuessRadiusPx, kMinRelocalizedInliers);
      last_points = saved_points;
      if (tracked) {
        relocalized_reference = c.keyframe;
        return tracked;
      }
    }
    reference = saved_reference;
    return std::nullopt;
  }
  KeyframeId relocalized_reference = 0;

  static bool moves_fast(const Eigen::Isometry3d& motion) {
    return motion.translation().norm() > kFastMotionM || Eigen::AngleAxisd(motion.linear()).angle() > kFastMotionRad;
  }

  // depth_T_gray of the extractor: the camera's motion over the frame's depth_offset_s, a
  // part of the last motion (the rotation by its angle, the translation linearly).
  Eigen::Isometry3d depth_T_gray(const RgbdFrame& frame) const {
    if (frame.depth_offset_s == 0.0 || !has_pose || velocity_s <= 0.0) return Eigen::Isometry3d::Identity();
    const double part = frame.depth_offset_s / velocity_s;
    const Eigen::AngleAxisd turn(velocity.linear());
    Eigen::Isometry3d gray_T_depth = Eigen::Isometry3d::Identity();
    gray_T_depth.linear() = Eigen::AngleAxisd(part * turn.angle(), turn.axis()).toRotationMatrix();
    gray_T_depth.translation() = part * velocity.translation();
    return gray_T_depth.inverse();
  }

  Eigen::Isometry3d motion_guess(const RgbdFrame& frame) const {
    if (frame.odom_T_c && last_odom_T_c) {
      return last_w_T_c * (last_odom_T_c->inverse() * *frame.odom_T_c);
    }
    return last_w_T_c * velocity;
  }

  // ---- Keyframes ---------------------------------------------------------------------

  bool needs_keyframe(const Eigen::Isometry3d& w_T_c, int inliers) const {
    if (options.mode == Mode::localization) return false;
    const KeyframeState& ref = keyframes.at(last_keyframe >= 0 && keyframes.contains(last_keyframe)
                                                ? last_keyframe
                                                : reference);
    const Eigen::Isometry3d moved = ref.keyframe.w_T_c.inverse() * w_T_c;
    if (moved.translation().norm() > options.keyframe_translation_m) return true;
    if (rotation_angle_rad(moved.linear()) > options.keyframe_rotation_rad) return true;
    const KeyframeState& tracked_ref = keyframes.at(reference);
    return inliers < kThinTrackingInliers ||
           inliers < kThinTrackingRatio * tracked_ref.tracked_points;
  }

  KeyframeId insert_keyframe(double timestamp_s, std::vector<Feature> features,
                             const std::vector<Match>& inliers, const Eigen::Isometry3d& w_T_c) {
    const KeyframeId id = next_keyframe++;
    KeyframeState& kf = keyframes[id];
    kf.keyframe.id = id;
    kf.keyframe.timestamp_s = timestamp_s;
    kf.keyframe.w_T_c = w_T_c;
    kf.keyframe.layer = new_layer();
    kf.keyframe.features = std::move(features);
    kf.tracked_points = static_cast<int>(inliers.size());
    for (Feature& f : kf.keyframe.features) f.point = kNoPoint;
    for (const Match& m : inliers) {
      if (points.contains(m.point)) add_observation(kf, m.feature, m.point);
    }
    for (std::size_t i = 0; i < kf.keyframe.features.size(); ++i) {
      const Feature& f = kf.keyframe.features[i];
      if (f.point != kNoPoint || f.depth_m <= 0.0f) continue;
      const PointId pid = next_point++;
      PointState& ps = points[pid];
      ps.point.id = pid;
      ps.point.position_w = w_T_c * (Eigen::Vector3d(f.xy.x(), f.xy.y(), 1.0) * f.depth_m);
      ps.point.descriptor = f.descriptor;
      ps.point.layer = kf.keyframe.layer;
      ps.point.reference_keyframe = id;
      add_observation(kf, static_cast<int>(i), pid);
    }
    if (last_keyframe >= 0 && keyframes.contains(last_keyframe)) {
      add_link(last_keyframe, id, keyframes.at(last_keyframe).keyframe.layer == kf.keyframe.layer
                                      ? LinkKind::neighbour
                                      : LinkKind::layer);
    }
    if (kf.keyframe.layer == Layer::temporary && keyframes.contains(reference) &&
        keyframes.at(reference).keyframe.layer == Layer::prior && reference != last_keyframe) {
      add_link(reference, id, LinkKind::layer);
    }
    std::vector<Descriptor> descriptors;
    for (const Feature& f : kf.keyframe.features) descriptors.push_back(f.descriptor);
    places.add(id, descriptors);
    last_keyframe = id;
    ++keyframes_since_loop;
    return id;
  }

  void add_link(KeyframeId from, KeyframeId to, LinkKind kind) {
    Link link;
    link.from = from;
    link.to = to;
    link.kind = kind;
    link.from_T_to = keyframes.at(from).keyframe.w_T_c.inverse() * keyframes.at(to).keyframe.w_T_c;
    links.push_back(link);
  }

  // Links store the relative pose of their keyframes as optimized now.
  void refresh_links() {
    for (Link& link : links) {
      if (link.kind == LinkKind::loop) continue;
      link.from_T_to =
          keyframes.at(link.from).keyframe.w_T_c.inverse() * keyframes.at(link.to).keyframe.w_T_c;
    }
  }

  std::vector<KeyframeId> most_covisible(KeyframeId id, std::size_t count, int min_weight) const {
    std::vector<std::pair<int, KeyframeId>> ranked;
    for (const auto& [kf, w] : keyframes.at(id).covisibility) {
      if (w >= min_weight) ranked.emplace_back(-w, kf);
    }
    std::sort(ranked.begin(), ranked.end());
    std::vector<KeyframeId> out;
    for (std::size_t i = 0; i < ranked.size() && i < count; ++i) out.push_back(ranked[i].second);
    return out;
  }

  // The local bundle adjustment of a new keyframe: at once in deterministic mode, else on
  // a worker thread while tracking goes on (one at a time; a keyframe made meanwhile
  // waits for the next turn).
  void local_bundle_adjustment(KeyframeId id) {
    if (options.deterministic) {
      bundle_adjustment(local_bundle_keyframes(id));
      return;
    }
    waiting_keyframe = id;
    poll_background();
  }

  std::vector<KeyframeId> local_bundle_keyframes(KeyframeId id) const {
    std::vector<KeyframeId> local = most_covisible(id, kBundleKeyframes, kMinCovisibility);
    local.push_back(id);
    return local;
  }

  // Applies a finished background adjustment and starts the waiting one.
  void poll_background() {
    using namespace std::chrono_literals;
    if (background.valid() && background.wait_for(0s) == std::future_status::ready) {
      auto [problem, result] = background.get();
      apply_bundle(problem, result);
    }
    if (!background.valid() && waiting_keyframe >= 0 && keyframes.contains(waiting_keyframe)) {
      BundleProblem problem = bundle_problem(local_bundle_keyframes(waiting_keyframe));
      waiting_keyframe = -1;
      if (problem.observations.empty()) return;
      const ResidualScale s = scale;
      background = std::async(std::launch::async, [problem = std::move(problem), s]() mutable {
        BundleResult result = bundle_adjust(problem, s, 1);
        return std::make_pair(std::move(problem), std::move(result));
      });
    }
  }

  // Waits for the background adjustment, if any, and applies it.
  void finish_background() {
    if (background.valid()) {
      auto [problem, result] = background.get();
      apply_bundle(problem, result);
    }
  }

  // Every keyframe the mode lets move, and their points.
  void global_bundle_adjustment() {
    finish_background();
    std::vector<KeyframeId> all;
    for (const auto& [id, state] : keyframes) {
      if (!is_fixed_keyframe(id)) all.push_back(id);
    }
    if (all.size() > 1) bundle_adjustment(all);
  }

  void bundle_adjustment(const std::vector<KeyframeId>& local) {
    BundleProblem problem = bundle_problem(local);
    if (problem.observations.empty()) return;
    const BundleResult result = bundle_adjust(problem, scale, threads);
    apply_bundle(problem, result);
  }

  // Bundle adjustment of the `local` keyframes and every point they see; the other
  // keyframes that see those points hold them in place.
  BundleProblem bundle_problem(const std::vector<KeyframeId>& local) const {
    BundleProblem problem;
    std::set<KeyframeId> local_set(local.begin(), local.end());
    for (KeyframeId kf : local) {
      for (const Feature& f : keyframes.at(kf).keyframe.features) {
        if (f.point == kNoPoint || problem.points_w.contains(f.point)) continue;
        const PointState& ps = points.at(f.point);
        problem.points_w[f.point] = ps.point.position_w;
        if (ps.point.layer == Layer::prior && options.mode == Mode::map_localize) {
          problem.fixed_points.insert(f.point);
        }
        for (const auto& [observer, index] : ps.observations) {
          problem.w_T_c[observer] = keyframes.at(observer).keyframe.w_T_c;
          problem.observations.push_back(
              {observer, f.point,
               observation_of(keyframes.at(observer).keyframe.features[static_cast<std::size_t>(index)],
                              options.close_depth_m)});
        }
      }
    }
    bool any_fixed = false;
    for (const auto& [kf, pose] : problem.w_T_c) {
      if (!local_set.contains(kf) || is_fixed_keyframe(kf) || kf == 0) {
        problem.fixed_keyframes.insert(kf);
        any_fixed = true;
      }
    }
    // The gauge: with no keyframe held, the whole local map could drift freely.
    if (!any_fixed && !problem.w_T_c.empty()) problem.fixed_keyframes.insert(problem.w_T_c.begin()->first);
    return problem;
  }

  // Writes an adjustment back to what still exists: in the background case, tracking may
  // have removed observations or points meanwhile.
  void apply_bundle(const BundleProblem& problem, const BundleResult& result) {
    for (const auto& [kf, pose] : problem.w_T_c) {
      auto it = keyframes.find(kf);
      if (it != keyframes.end() && !problem.fixed_keyframes.contains(kf)) it->second.keyframe.w_T_c = pose;
    }
    for (const auto& [pid, p] : problem.points_w) {
      auto it = points.find(pid);
      if (it != points.end() && !problem.fixed_points.contains(pid)) it->second.point.position_w = p;
    }
    for (std::size_t i = 0; i < problem.observations.size(); ++i) {
      if (!result.outlier[i]) continue;
      const BundleObservation& o = problem.observations[i];
      auto it = points.find(o.point);
      if (it == points.end()) continue;
      for (const auto& [observer, index] : it->second.observations) {
        if (observer == o.keyframe) {
          remove_observation(observer, index);
          break;
        }
      }
    }
  }

  // ---- Loop closure ------------------------------------------------------------------

  bool close_loop(KeyframeId id) {
    if (!options.loop_closure || keyframes_since_loop < kKeyframesBetweenLoops) return false;
    const KeyframeState& kf = keyframes.at(id);
    std::vector<KeyframeId> excluded{id};
    for (const auto& [other, w] : kf.covisibility) excluded.push_back(other);
    // Recent keyframes are the neighbours of tracking, not a loop.
    for (KeyframeId recent = std::max<KeyframeId>(0, id - static_cast<KeyframeId>(kKeyframesBetweenLoops));
         recent < id; ++recent) {
      excluded.push_back(recent);
    }
    const std::set<KeyframeId> excluded_set(excluded.begin(), excluded.end());
    std::vector<Descriptor> descriptors;
    for (const Feature& f : kf.keyframe.features) descriptors.push_back(f.descriptor);
    for (const PlaceCandidate& c : places.query(descriptors, kLoopCandidates, excluded)) {
      if (!keyframes.contains(c.keyframe)) continue;
      std::vector<KeyframeId> around{c.keyframe};
      for (KeyframeId n : most_covisible(c.keyframe, 2, kMinCovisibility)) around.push_back(n);
      std::erase_if(around, [&](KeyframeId k) { return excluded_set.contains(k); });
      const auto pnp = solve_pnp(kf.keyframe.features, match_by_descriptor(kf.keyframe.features, points_of(around)));
      if (!pnp || pnp->inliers < kMinLoopInliers) continue;
      if (!within_drift(id, c.keyframe, pnp->w_T_c)) {
        ++counts.refused_loops;
        continue;
      }
      finish_background();
      apply_loop(id, c.keyframe, pnp->w_T_c, pnp->matches, pnp->inlier);
      return true;
    }
    return false;
  }

  // A loop moves keyframe `id` to `corrected_w_T_c`: by no more than the drift of the walk
  // since `candidate` (loop_gate.hpp), the keyframes between them in the order they were made.
  bool within_drift(KeyframeId id, KeyframeId candidate, const Eigen::Isometry3d& corrected_w_T_c) const {
    double path_m = 0.0;
    const Eigen::Isometry3d* previous = nullptr;
    for (auto it = keyframes.lower_bound(candidate); it != keyframes.end() && it->first <= id; ++it) {
      if (previous != nullptr) path_m += (it->second.keyframe.w_T_c.translation() - previous->translation()).norm();
      previous = &it->second.keyframe.w_T_c;
    }
    const Eigen::Isometry3d& now_w_T_c = keyframes.at(id).keyframe.w_T_c;
    const double shift_m = (corrected_w_T_c.translation() - now_w_T_c.translation()).norm();
    const double turn_rad = Eigen::AngleAxisd(now_w_T_c.linear().transpose() * corrected_w_T_c.linear()).angle();
    return plausible_loop(shift_m, turn_rad, path_m);
  }

  void apply_loop(KeyframeId id, KeyframeId candidate, const Eigen::Isometry3d& corrected_w_T_c,
                  const std::vector<Match>& matches, const std::vector<bool>& inlier) {
    std::map<KeyframeId, Eigen::Isometry3d> before;
    for (const auto& [kid, state] : keyframes) before[kid] = state.keyframe.w_T_c;
    std::vector<PoseGraphEdge> edges;
    constexpr double kLoopWeight = 10.0;
    for (const auto& [kid, state] : keyframes) {
      for (const auto& [other, w] : state.covisibility) {
        if (other <= kid || w < 100) continue;
        edges.push_back({kid, other, before[kid].inverse() * before[other], 1.0});
      }
    }
    for (const Link& link : links) {
      edges.push_back({link.from, link.to, before[link.from].inverse() * before[link.to], 1.0});
    }
    Link loop;
    loop.from = candidate;
    loop.to = id;
    loop.kind = LinkKind::loop;
    loop.from_T_to = before[candidate].inverse() * corrected_w_T_c;
    links.push_back(loop);
    for (const Link& link : links) {
      if (link.kind == LinkKind::loop) edges.push_back({link.from, link.to, link.from_T_to, kLoopWeight});
    }
    std::set<KeyframeId> fixed;
    for (const auto& [kid, state] : keyframes) {
      if (is_fixed_keyframe(kid)) fixed.insert(kid);
    }
    if (fixed.empty()) fixed.insert(keyframes.begin()->first);
    std::map<KeyframeId, Eigen::Isometry3d> after = before;
    optimize_pose_graph(after, fixed, edges, threads);
    for (auto& [kid, state] : keyframes) state.keyframe.w_T_c = after[kid];
    // Points move with the keyframe that made them.
    for (auto& [pid, ps] : points) {
      if (ps.point.layer == Layer::prior && options.mode == Mode::map_localize) continue;
      const KeyframeId r = ps.point.reference_keyframe;
      if (!after.contains(r)) continue;
      ps.point.position_w = after[r] * (before[r].inverse() * ps.point.position_w);
    }
    // The loop's matched points replace the new keyframe's duplicates of them.
    KeyframeState& kf = keyframes.at(id);
    for (std::size_t i = 0; i < matches.size(); ++i) {
      if (!inlier[i] || !points.contains(matches[i].point)) continue;
      const int feature = matches[i].feature;
      if (kf.keyframe.features[static_cast<std::size_t>(feature)].point == matches[i].point) continue;
      merge_point_into(kf.keyframe.features[static_cast<std::size_t>(feature)].point, matches[i].point,
                       id, feature);
    }
    last_w_T_c = after[id] * (before[id].inverse() * last_w_T_c);
    keyframes_since_loop = 0;
    ++counts.loop_closures;
    local_bundle_adjustment(id);
  }

  // Moves every observation of `from` (if any) to `into`, and observes `into` in
  // keyframe `kf_id` at `feature`.
  void merge_point_into(PointId from, PointId into, KeyframeId kf_id, int feature) {
    if (from != kNoPoint && points.contains(from)) {
      const auto observations = points.at(from).observations;
      for (const auto& [observer, index] : observations) {
        remove_observation(observer, index);
        if (observer != kf_id) add_observation(keyframes.at(observer), index, into);
      }
    }
    KeyframeState& kf = keyframes.at(kf_id);
    remove_observation(kf_id, feature);
    add_observation(kf, feature, into);
  }

  // ---- One frame ---------------------------------------------------------------------

  TrackResult track(const RgbdFrame& frame) {
    check_frame(frame, camera);
    ++counts.frames;
    poll_background();
    std::vector<Feature> features = extractor.extract(frame.gray, frame.depth_m, depth_T_gray(frame));
    const FeatureGrid grid(features, camera.fx, camera.fy, camera.cx, camera.cy);
    TrackResult result;

    if (keyframes.empty()) {
      int with_depth = 0;
      for (const Feature& f : features) with_depth += f.depth_m > 0.0f ? 1 : 0;
      if (with_depth < kThinTrackingInliers) return lost(frame, result);
      const KeyframeId id = insert_keyframe(frame.timestamp_s, std::move(features), {},
                                            Eigen::Isometry3d::Identity());
      reference = id;
      result.new_keyframe = true;
      return tracked(frame, result, Eigen::Isometry3d::Identity(), {}, TrackingState::tracking);
    }

    std::optional<Tracked> pose;
    TrackingState state = TrackingState::tracking;
    if (has_pose) {
      const Eigen::Isometry3d guess = motion_guess(frame);
      pose = track_local_map(features, grid, guess, kGuessRadiusPx, kMinTrackedInliers);
      // A camera that stops or turns back puts the motion model's guess far from the
      // truth, where a search can still match enough repeated texture to converge to a
      // confident wrong pose (ICL-NUIM every 12th frame: 46 cm off with 96 inliers). When
      // the guess moves far, the last pose is tried too and wins if clearly better.
      if (!pose || moves_fast(last_w_T_c.inverse() * guess)) {
        std::optional<Tracked> still = track_local_map(features, grid, last_w_T_c, kWideRadiusPx, kMinTrackedInliers);
        if (still && (!pose || double(still->inliers.size()) > kBetterGuessRatio * double(pose->inliers.size()))) {
          pose = std::move(still);
        }
      }
      if (!pose) {
        const auto pnp = solve_pnp(features, match_by_descriptor(features, points_of(local_keyframes())));
        if (pnp && pnp->inliers >= kMinTrackedInliers) {
          pose = track_local_map(features, grid, pnp->w_T_c, kGuessRadiusPx, kMinTrackedInliers);
        }
      }
    }
    if (!pose) {
      pose = relocalize(features, grid);
      if (pose) {
        state = TrackingState::relocalized;
        reference = relocalized_reference;
        ++counts.relocalizations;
      }
    }
    if (!pose) return lost(frame, result);

    result.matches = pose->matches;
    result.inliers = static_cast<int>(pose->inliers.size());
    update_reference(pose->inliers);
    if (needs_keyframe(pose->w_T_c, result.inliers)) {
      const KeyframeId id = insert_keyframe(frame.timestamp_s, std::move(features), pose->inliers,
                                            pose->w_T_c);
      result.new_keyframe = true;
      local_bundle_adjustment(id);
      result.loop_closed = close_loop(id);
      reference = id;
      const Eigen::Isometry3d w_T_c = keyframes.at(id).keyframe.w_T_c;
      return tracked(frame, result, w_T_c, pose->inliers, state);
    }
    return tracked(frame, result, pose->w_T_c, pose->inliers, state);
  }

  // The reference keyframe: the one that shares most of the frame's tracked points.
  void update_reference(const std::vector<Match>& inliers) {
    std::map<KeyframeId, int> votes;
    for (const Match& m : inliers) {
      for (const auto& [kf, index] : points.at(m.point).observations) votes[kf] += 1;
    }
    int best = 0;
    for (const auto& [kf, v] : votes) {
      if (v > best) {
        best = v;
        reference = kf;
      }
    }
  }

  TrackResult tracked(const RgbdFrame& frame, TrackResult result, const Eigen::Isometry3d& w_T_c,
                      const std::vector<Match>& inliers, TrackingState state) {
    velocity = has_pose ? last_w_T_c.inverse() * w_T_c : Eigen::Isometry3d::Identity();
    velocity_s = has_pose ? frame.timestamp_s - last_timestamp_s : 0.0;
    if (state == TrackingState::relocalized) {
      velocity = Eigen::Isometry3d::Identity();
      velocity_s = 0.0;
    }
    last_timestamp_s = frame.timestamp_s;
    last_w_T_c = w_T_c;
    has_pose = true;
    last_odom_T_c = frame.odom_T_c;
    last_points.clear();
    for (const Match& m : inliers) last_points.push_back(m.point);
    result.state = state;
    result.w_T_c = w_T_c;
    FrameRecord record;
    record.timestamp_s = frame.timestamp_s;
    record.reference = reference;
    record.ref_T_c = keyframes.at(reference).keyframe.w_T_c.inverse() * w_T_c;
    record.w_T_c = w_T_c;
    record.state = state;
    records.push_back(record);
    if (options.trajectory_frames > 0 && records.size() > options.trajectory_frames) records.pop_front();
    ++counts.tracked_frames;
    return result;
  }

  TrackResult lost(const RgbdFrame& frame, TrackResult result) {
    has_pose = false;
    last_odom_T_c = frame.odom_T_c;
    ++counts.lost_frames;
    result.state = TrackingState::lost;
    return result;
  }

  // ---- Layers and export -------------------------------------------------------------

  // The camera is about at `w_T_c`: the next frame is tracked from there against the
  // keyframes nearest it, as from the last pose of a frame tracked there.
  void set_pose_prior(const Eigen::Isometry3d& w_T_c) {
    finish_background();
    if (keyframes.empty()) return;
    KeyframeId nearest = keyframes.begin()->first;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [id, entry] : keyframes) {
      const Eigen::Isometry3d& kf = entry.keyframe.w_T_c;
      // Nearness in place and in view: a metre counts as much as 60 deg of view.
      const double view_rad = std::acos(std::clamp(kf.linear().col(2).dot(w_T_c.linear().col(2)), -1.0, 1.0));
      const double score = (kf.translation() - w_T_c.translation()).norm() + view_rad;
      if (score < best) best = score, nearest = id;
    }
    reference = nearest;
    last_points.clear();
    last_w_T_c = w_T_c;
    velocity = Eigen::Isometry3d::Identity();
    velocity_s = 0.0;
    has_pose = true;
  }

  void forget_temporary() {
    finish_background();
    waiting_keyframe = -1;
    // Frames keep the pose they had; their keyframes go.
    for (FrameRecord& r : records) {
      auto it = keyframes.find(r.reference);
      if (it != keyframes.end() && it->second.keyframe.layer == Layer::temporary) {
        r.w_T_c = it->second.keyframe.w_T_c * r.ref_T_c;
        r.reference = -1;
      }
    }
    std::vector<KeyframeId> dropped;
    for (const auto& [id, state] : keyframes) {
      if (state.keyframe.layer == Layer::temporary) dropped.push_back(id);
    }
    for (KeyframeId id : dropped) {
      const auto features = keyframes.at(id).keyframe.features;
      for (std::size_t i = 0; i < features.size(); ++i) remove_observation(id, static_cast<int>(i));
    }
    for (KeyframeId id : dropped) {
      for (auto& [other, state] : keyframes) state.covisibility.erase(id);
      keyframes.erase(id);
    }
    std::erase_if(points, [](const auto& p) { return p.second.point.layer == Layer::temporary; });
    std::set<KeyframeId> gone(dropped.begin(), dropped.end());
    std::erase_if(links, [&](const Link& l) { return gone.contains(l.from) || gone.contains(l.to); });
    places.remove(dropped);
    std::erase_if(last_points, [&](PointId p) { return !points.contains(p); });
    if (gone.contains(last_keyframe)) last_keyframe = -1;
    if (gone.contains(reference)) reference = nearest_keyframe(last_w_T_c);
  }

  KeyframeId nearest_keyframe(const Eigen::Isometry3d& w_T_c) const {
    KeyframeId best = keyframes.empty() ? 0 : keyframes.begin()->first;
    double best_distance = 1e300;
    for (const auto& [id, state] : keyframes) {
      const double d = (state.keyframe.w_T_c.translation() - w_T_c.translation()).norm();
      if (d < best_distance) {
        best_distance = d;
        best = id;
      }
    }
    return best;
  }

  Map export_map() {
    finish_background();
    refresh_links();
    Map map;
    map.camera = camera;
    map.metadata = metadata;
    map.enrichment = enrichment;
    for (const auto& [id, state] : keyframes) map.keyframes.push_back(state.keyframe);
    for (const auto& [id, ps] : points) map.points.push_back(ps.point);
    map.links = links;
    return map;
  }

  void import_map(const Map& map) {
    if (map.camera != camera) {
      throw Error("SLAM: the prior map's camera differs from the sequence's camera (" +
                  std::to_string(map.camera.width) + "x" + std::to_string(map.camera.height) +
                  " fx " + std::to_string(map.camera.fx) + " against " + std::to_string(camera.width) +
                  "x" + std::to_string(camera.height) + " fx " + std::to_string(camera.fx) + ")");
    }
    if (map.keyframes.empty()) throw Error("SLAM: the prior map has no keyframes");
    metadata = map.metadata;
    enrichment = map.enrichment;
    for (const MapPoint& p : map.points) {
      PointState& ps = points[p.id];
      ps.point = p;
      next_point = std::max(next_point, p.id + 1);
    }
    for (const Keyframe& k : map.keyframes) {
      KeyframeState& kf = keyframes[k.id];
      kf.keyframe = k;
      next_keyframe = std::max(next_keyframe, k.id + 1);
      for (std::size_t i = 0; i < k.features.size(); ++i) {
        kf.keyframe.features[i].point = kNoPoint;
        if (k.features[i].point != kNoPoint && points.contains(k.features[i].point)) {
          add_observation(kf, static_cast<int>(i), k.features[i].point);
        }
      }
      kf.tracked_points = static_cast<int>(std::count_if(
          kf.keyframe.features.begin(), kf.keyframe.features.end(),
          [](const Feature& f) { return f.point != kNoPoint; }));
      std::vector<Descriptor> descriptors;
      for (const Feature& f : k.features) descriptors.push_back(f.descriptor);
      places.add(k.id, descriptors);
    }
    std::erase_if(points, [](const auto& p) { return p.second.observations.empty(); });
    links = map.links;
  }

  std::vector<FramePose> trajectory() {
    finish_background();
    std::vector<FramePose> out;
    out.reserve(records.size());
    for (const FrameRecord& r : records) {
      auto it = keyframes.find(r.reference);
      const Eigen::Isometry3d w_T_c =
          it != keyframes.end() ? it->second.keyframe.w_T_c * r.ref_T_c : r.w_T_c;
      out.push_back({r.timestamp_s, w_T_c, r.state});
    }
    return out;
  }
};

Slam Slam::create(const camera::Intrinsics& camera, const SlamOptions& options,
                  std::optional<Map> prior) {
  camera::validate(camera, "SLAM camera");
  if (!(options.keyframe_translation_m > 0.0) || !(options.keyframe_rotation_rad > 0.0)) {
    throw Error("SLAM: the keyframe distances must be positive");
  }
  if (!(options.min_depth_m > 0.0) || !(options.max_depth_m > options.min_depth_m) ||
      !(options.close_depth_m > 0.0)) {
    throw Error("SLAM: expected 0 < min_depth_m < max_depth_m and close_depth_m > 0");
  }
  if (options.mode != Mode::mapping && !prior) {
    throw Error(std::string("SLAM: mode ") + std::string(to_string(options.mode)) +
                " needs a prior map");
  }
  auto impl = std::make_unique<Impl>(camera, options);
  if (prior) impl->import_map(*prior);
  return Slam(std::move(impl));
}

Slam::Slam(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Slam::~Slam() = default;
Slam::Slam(Slam&&) noexcept = default;
Slam& Slam::operator=(Slam&&) noexcept = default;

TrackResult Slam::track(const RgbdFrame& frame) { return impl_->track(frame); }
void Slam::forget_temporary() { impl_->forget_temporary(); }
void Slam::set_pose_prior(const Eigen::Isometry3d& w_T_c) { impl_->set_pose_prior(w_T_c); }
void Slam::optimize() {
  if (impl_->options.mode != Mode::localization) impl_->global_bundle_adjustment();
}
Map Slam::map() const { return impl_->export_map(); }
std::vector<FramePose> Slam::trajectory() const { return impl_->trajectory(); }

SlamStats Slam::stats() const {
  SlamStats s = impl_->counts;
  s.keyframes = impl_->keyframes.size();
  return s;
}

}  // namespace vkloco::slam
