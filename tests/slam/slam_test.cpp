// The SLAM on public data it did not make (ICL-NUIM living room 1, Open3D's trajectory as
// the reference), in its three modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "icl_frames.hpp"
#include "vkloco/error.hpp"
#include "vkloco/eval/trajectory_metrics.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/slam/map_file.hpp"
#include "vkloco/slam/slam.hpp"

namespace vkloco::slam {
namespace {

using testing::icl_available;
using testing::icl_camera;
using testing::icl_frame;
using testing::stamped;

SlamOptions deterministic(Mode mode = Mode::mapping) {
  SlamOptions options;
  options.mode = mode;
  options.deterministic = true;
  return options;
}

struct SlamRun {
  Slam slam;
  std::vector<TrackResult> results;
};

SlamRun run(Slam slam, int first, int last, int step = 1, bool band = false) {
  SlamRun r{std::move(slam), {}};
  for (int i = first; i <= last; i += step) r.results.push_back(r.slam.track(icl_frame(i, band)));
  return r;
}

std::size_t count_state(const std::vector<TrackResult>& results, TrackingState state) {
  return static_cast<std::size_t>(std::count_if(results.begin(), results.end(),
                                                [&](const TrackResult& r) { return r.state == state; }));
}

std::string map_bytes(const Map& map, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("vkloco_slam_test_" + name + ".vklm");
  save_map(map, path);
  std::string bytes = files::read_file_bytes(path);
  std::filesystem::remove(path);
  return bytes;
}

// An enriched map's layers (a ring of wall, the floor, a machine and a waypoint on it):
// values the SLAM has no reason to touch, with bits (-0.0, a subnormal) that a copy
// through arithmetic would change.
Enrichment room_enrichment() {
  Enrichment e;
  e.cloud.voxel_m = 0.02;
  for (int i = 0; i < 1000; ++i) {
    const float angle_rad = 0.00628f * static_cast<float>(i);
    e.cloud.points_w.emplace_back(2.0f * std::cos(angle_rad), 2.0f * std::sin(angle_rad), i % 2 ? -0.0f : 1e-40f);
    e.cloud.normals_w.emplace_back(-std::cos(angle_rad), -std::sin(angle_rad), 0.0f);
  }
  e.ground = GroundPlane{Eigen::Vector3d(0.0, -0.0, 1.0), -0.0, 0.004, 1000, 0.012};
  Eigen::Isometry3d map_T_machine = Eigen::Isometry3d::Identity();
  map_T_machine.translation() = Eigen::Vector3d(1.5, -0.5, 0.0);
  e.machines.push_back({"unwinder", "unwinder.glb", map_T_machine, 0.9, 0.003,
                        Eigen::Matrix<double, 6, 6>::Identity() * 1e-6});
  Eigen::Isometry3d machine_T_waypoint = Eigen::Isometry3d::Identity();
  machine_T_waypoint.translation() = Eigen::Vector3d(0.0, 0.0, 0.8);
  e.waypoints.push_back({"unwinder", "on the shaft", WaypointKind::insertion, machine_T_waypoint,
                         map_T_machine * machine_T_waypoint, 0.005, 0.02});
  return e;
}

// The bytes of a map that holds `enrichment` alone: equal exactly when the enrichments are.
std::string enrichment_bytes(const Enrichment& enrichment, const std::string& name) {
  Map map;
  map.camera = testing::icl_camera();
  map.enrichment = enrichment;
  return map_bytes(map, name);
}

double ate_m(const std::vector<FramePose>& trajectory) {
  return eval::absolute_trajectory_error(testing::icl_reference(), stamped(trajectory)).translation_m.rmse;
}

class SlamOnIcl : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!icl_available()) GTEST_SKIP() << "no " << testing::icl_folder() << " (public data beside the repository)";
  }
};

// Measured 1.17 cm (2026-12-16); RTAB-Map 0.23.8 reached 1.23 cm on these frames.
TEST_F(SlamOnIcl, MapsEveryFrameWithinACentimetreAndAHalfOfOpen3ds) {
  SlamRun r = run(Slam::create(icl_camera(), deterministic()), 0, 210);
  EXPECT_EQ(count_state(r.results, TrackingState::lost), 0u);
  EXPECT_EQ(r.slam.trajectory().size(), 211u);
  EXPECT_LT(ate_m(r.slam.trajectory()), 0.015);
  const SlamStats stats = r.slam.stats();
  EXPECT_EQ(stats.frames, 211u);
  EXPECT_EQ(stats.tracked_frames, 211u);
  EXPECT_GT(stats.keyframes, 10u);
}

// The central third of every depth image zeroed, as a tracked object would be: those
// features get no 3-D point, and the rest must carry the pose. Measured 1.25 cm.
TEST_F(SlamOnIcl, MapsEveryFrameWithTheCentralThirdOfTheDepthMasked) {
  SlamRun r = run(Slam::create(icl_camera(), deterministic()), 0, 210, 1, /*band=*/true);
  EXPECT_EQ(count_state(r.results, TrackingState::lost), 0u);
  EXPECT_LT(ate_m(r.slam.trajectory()), 0.015);
}

// Every 12th frame (0.4 s apart, 2.5 frames/s of the same walk): steps of 6-41 cm (median
// 21 cm) in which the camera also stops and turns back, where the motion model's guess is
// far off.
// Measured 1.14 cm; with the motion model alone, 11.9 cm (the last frame 46 cm off with
// 96 inliers).
TEST_F(SlamOnIcl, MapsEveryTwelfthFrameWhereTheMotionModelGuessesWrong) {
  SlamRun r = run(Slam::create(icl_camera(), deterministic()), 0, 210, 12);
  EXPECT_EQ(count_state(r.results, TrackingState::lost), 0u);
  EXPECT_EQ(r.slam.trajectory().size(), 18u);
  EXPECT_LT(ate_m(r.slam.trajectory()), 0.02);
}

// A robot's odometry as the motion guess (RgbdFrame::odom_T_c): every 24th frame (0.8 s,
// steps of up to 0.5 m), odometry that overestimates each step by 10 % and turns 1.1 deg
// too far about the camera's y. Measured: every frame tracked, 1.46 cm; with the motion
// model instead, 2 of the 9 frames are lost (at every 20th frame 5.6 cm, 1.4 cm with it).
TEST_F(SlamOnIcl, AnOdometryGuessCarriesStepsTheMotionModelCannot) {
  const std::vector<io::StampedPose> reference = testing::icl_reference();
  Slam slam = Slam::create(icl_camera(), deterministic());
  Eigen::Isometry3d odom_T_c = Eigen::Isometry3d::Identity();
  std::vector<TrackResult> results;
  for (int i = 0; i <= 210; i += 24) {
    if (i > 0) {
      Eigen::Isometry3d step = reference[std::size_t(i - 24)].pose.inverse() * reference[std::size_t(i)].pose;
      const Eigen::AngleAxisd turn(step.linear());
      step.linear() = (Eigen::AngleAxisd(1.1 * turn.angle(), turn.axis()) *
                       Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()))
                          .toRotationMatrix();
      step.translation() *= 1.1;
      odom_T_c = odom_T_c * step;
    }
    RgbdFrame frame = icl_frame(i);
    frame.odom_T_c = odom_T_c;
    results.push_back(slam.track(frame));
  }
  EXPECT_EQ(count_state(results, TrackingState::lost), 0u);
  EXPECT_EQ(slam.trajectory().size(), 9u);
  EXPECT_LT(ate_m(slam.trajectory()), 0.02);
}

TEST_F(SlamOnIcl, TwoDeterministicRunsGiveIdenticalPosesAndMaps) {
  SlamRun a = run(Slam::create(icl_camera(), deterministic()), 0, 45);
  SlamRun b = run(Slam::create(icl_camera(), deterministic()), 0, 45);
  const auto ta = a.slam.trajectory();
  const auto tb = b.slam.trajectory();
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].w_T_c.matrix(), tb[i].w_T_c.matrix()) << "frame " << i;
  }
  EXPECT_EQ(map_bytes(a.slam.map(), "a"), map_bytes(b.slam.map(), "b"));
}

// Localization in a prior map from a start far from the map's first keyframe: the first
// frame is relocalized, the rest tracked, each within a centimetre of where mapping put
// it, and the map, its enrichment included, stays exactly as it was.
TEST_F(SlamOnIcl, LocalizesFromAnyStartWithoutChangingTheMap) {
  SlamRun mapping = run(Slam::create(icl_camera(), deterministic()), 0, 210);
  Map prior = mapping.slam.map();
  EXPECT_EQ(enrichment_bytes(prior.enrichment, "mapped"), enrichment_bytes({}, "none"));
  prior.enrichment = room_enrichment();
  const std::vector<FramePose> mapped = mapping.slam.trajectory();

  SlamRun local = run(Slam::create(icl_camera(), deterministic(Mode::localization), prior), 150, 210, 3);
  ASSERT_FALSE(local.results.empty());
  EXPECT_EQ(local.results.front().state, TrackingState::relocalized);
  EXPECT_EQ(count_state(local.results, TrackingState::lost), 0u);
  for (const FramePose& p : local.slam.trajectory()) {
    const auto same = std::find_if(mapped.begin(), mapped.end(),
                                   [&](const FramePose& m) { return m.timestamp_s == p.timestamp_s; });
    ASSERT_NE(same, mapped.end());
    EXPECT_LT((same->w_T_c.translation() - p.w_T_c.translation()).norm(), 0.01) << "t = " << p.timestamp_s;
  }
  local.slam.optimize();
  EXPECT_EQ(map_bytes(local.slam.map(), "local"), map_bytes(prior, "prior"));
}

// A pose prior (a robot's start from its mission): the first frame is tracked from it, not
// relocalized, within a centimetre of where mapping put it; a prior 3.6 m off misleads
// nothing (the PnP against its keyframes' points, or relocalization, finds the camera).
TEST_F(SlamOnIcl, TracksTheFirstFrameFromAPosePrior) {
  SlamRun mapping = run(Slam::create(icl_camera(), deterministic()), 0, 210);
  const Map prior = mapping.slam.map();
  const std::vector<FramePose> mapped = mapping.slam.trajectory();
  const auto pose_at = [&](double timestamp_s) {
    return std::find_if(mapped.begin(), mapped.end(), [&](const FramePose& m) { return m.timestamp_s == timestamp_s; });
  };
  const double first_s = icl_frame(150, false).timestamp_s;
  ASSERT_NE(pose_at(first_s), mapped.end());
  Eigen::Isometry3d near = pose_at(first_s)->w_T_c;
  near.translate(Eigen::Vector3d(0.05, -0.03, 0.04));
  near.rotate(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()));
  Eigen::Isometry3d far = near;
  far.pretranslate(Eigen::Vector3d(3.0, 0.0, 2.0));
  for (const Eigen::Isometry3d& prior_pose : {near, far}) {
    Slam slam = Slam::create(icl_camera(), deterministic(Mode::localization), prior);
    slam.set_pose_prior(prior_pose);
    SlamRun local = run(std::move(slam), 150, 180, 3);
    if (prior_pose.isApprox(near)) {
      EXPECT_EQ(local.results.front().state, TrackingState::tracking);
    }
    EXPECT_EQ(count_state(local.results, TrackingState::lost), 0u);
    for (const FramePose& p : local.slam.trajectory()) {
      ASSERT_NE(pose_at(p.timestamp_s), mapped.end());
      EXPECT_LT((pose_at(p.timestamp_s)->w_T_c.translation() - p.w_T_c.translation()).norm(), 0.01)
          << "t = " << p.timestamp_s;
    }
  }
}

// Mapping while localizing: frames beyond the prior map add temporary keyframes, the
// prior's keyframes never move, not even in a whole-map optimization, its enrichment
// stays as it was, and forget_temporary() gives the prior back exactly.
TEST_F(SlamOnIcl, MapLocalizeKeepsThePriorFixedAndForgetsItsTemporaryLayer) {
  Map prior = run(Slam::create(icl_camera(), deterministic()), 0, 110).slam.map();
  prior.enrichment = room_enrichment();
  SlamRun live = run(Slam::create(icl_camera(), deterministic(Mode::map_localize), prior), 90, 210);
  EXPECT_EQ(count_state(live.results, TrackingState::lost), 0u);
  live.slam.optimize();
  const Map during = live.slam.map();
  EXPECT_EQ(enrichment_bytes(during.enrichment, "during"), enrichment_bytes(prior.enrichment, "enrichment"));
  std::size_t temporary = 0;
  for (const Keyframe& k : during.keyframes) {
    if (k.layer == Layer::temporary) {
      ++temporary;
      continue;
    }
    const auto same = std::find_if(prior.keyframes.begin(), prior.keyframes.end(),
                                   [&](const Keyframe& p) { return p.id == k.id; });
    ASSERT_NE(same, prior.keyframes.end());
    EXPECT_EQ(same->w_T_c.matrix(), k.w_T_c.matrix()) << "prior keyframe " << k.id << " moved";
  }
  EXPECT_GT(temporary, 0u);
  EXPECT_TRUE(std::any_of(during.links.begin(), during.links.end(),
                          [](const Link& l) { return l.kind == LinkKind::layer; }));
  live.slam.forget_temporary();
  EXPECT_EQ(map_bytes(live.slam.map(), "forgotten"), map_bytes(prior, "prior2"));
  // Tracking goes on in the prior alone.
  EXPECT_NE(live.slam.track(icl_frame(100)).state, TrackingState::lost);
}

// A blank frame loses tracking; a view of a mapped place relocalizes where mapping had it.
TEST_F(SlamOnIcl, RelocalizesAfterALoss) {
  SlamRun r = run(Slam::create(icl_camera(), deterministic()), 0, 60);
  const std::vector<FramePose> before = r.slam.trajectory();
  RgbdFrame blank = icl_frame(61);
  blank.gray.setTo(0);
  blank.depth_m.setTo(0.0f);
  EXPECT_EQ(r.slam.track(blank).state, TrackingState::lost);
  RgbdFrame again = icl_frame(20);
  again.timestamp_s = testing::icl_stamp(62);
  const TrackResult back = r.slam.track(again);
  ASSERT_EQ(back.state, TrackingState::relocalized);
  EXPECT_LT((back.w_T_c->translation() - before[20].w_T_c.translation()).norm(), 0.02);
  EXPECT_EQ(r.slam.stats().relocalizations, 1u);
  EXPECT_EQ(r.slam.stats().lost_frames, 1u);
}

TEST(Slam, RejectsFramesOfAnotherSizeOrType) {
  Slam slam = Slam::create(testing::icl_camera(), deterministic());
  RgbdFrame frame;
  frame.gray = cv::Mat(240, 320, CV_8UC1, cv::Scalar(0));
  frame.depth_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0));
  EXPECT_THROW(slam.track(frame), Error);
  frame.gray = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0));
  frame.depth_m = cv::Mat(480, 640, CV_16UC1, cv::Scalar(0));
  EXPECT_THROW(slam.track(frame), Error);
}

TEST(Slam, LocalizationNeedsAPriorMapOfTheSameCamera) {
  EXPECT_THROW(Slam::create(testing::icl_camera(), deterministic(Mode::localization)), Error);
  Map prior;
  prior.camera = testing::icl_camera();
  prior.camera.fx = 500.0;
  prior.keyframes.emplace_back();
  EXPECT_THROW(Slam::create(testing::icl_camera(), deterministic(Mode::map_localize), prior), Error);
}

// The prior's enrichment comes back bit for bit, whatever the run did: here a lost frame,
// a whole-map optimization and a forgotten temporary layer (the runs on ICL-NUIM above
// track for real). A mapping run starts without one.
TEST(Slam, ExportsThePriorMapsEnrichmentUnchanged) {
  Map prior;
  prior.camera = testing::icl_camera();
  prior.keyframes.emplace_back();
  prior.enrichment = room_enrichment();
  RgbdFrame blank;
  blank.gray = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0));
  blank.depth_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0));
  for (const Mode mode : {Mode::localization, Mode::map_localize}) {
    Slam slam = Slam::create(testing::icl_camera(), deterministic(mode), prior);
    slam.track(blank);
    slam.optimize();
    slam.forget_temporary();
    EXPECT_EQ(map_bytes(slam.map(), "enriched"), map_bytes(prior, "enriched_prior")) << to_string(mode);
  }
  Slam mapping = Slam::create(testing::icl_camera(), deterministic());
  mapping.track(blank);
  const Enrichment none = mapping.map().enrichment;
  EXPECT_TRUE(none.cloud.points_w.empty() && !none.ground && none.machines.empty() && none.waypoints.empty());
}

TEST(Slam, ModesHaveTheirCommandLineNames) {
  EXPECT_EQ(parse_mode("map-localize"), Mode::map_localize);
  EXPECT_EQ(to_string(Mode::localization), "localization");
  EXPECT_THROW(parse_mode("odometry"), Error);
}

}  // namespace
}  // namespace vkloco::slam
