// The TUM trajectory metrics on trajectories small enough that every expected number is
// worked out by hand in the comment beside it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/error_of.hpp"
#include "vkloco/error.hpp"
#include "vkloco/eval/trajectory_metrics.hpp"

namespace vkloco::eval {
namespace {

using ::testing::HasSubstr;
using io::StampedPose;
using test::error_of;

constexpr double kRadPerDeg = M_PI / 180.0;

Eigen::Isometry3d pose_at(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = position;
  return pose;
}

Eigen::Matrix3d rotation_z_deg(double angle_deg) {
  return Eigen::AngleAxisd(angle_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::vector<StampedPose> at_stamps(const std::vector<double>& stamps_s) {
  std::vector<StampedPose> poses;
  for (const double t : stamps_s) poses.push_back({t, Eigen::Isometry3d::Identity()});
  return poses;
}

// A unit square in the z = 0 plane, one corner a second from 0 s.
std::vector<StampedPose> square() {
  return {{0.0, pose_at({0, 0, 0})}, {1.0, pose_at({1, 0, 0})}, {2.0, pose_at({1, 1, 0})}, {3.0, pose_at({0, 1, 0})}};
}

TEST(Associate, TakesTheNearestStampWithinTheWindowAndLeavesTheRestUnmatched) {
  // REF at 30 Hz; EST jittered by a few ms, with one stamp 50 ms from any REF stamp.
  const std::vector<StampedPose> ref = at_stamps({0.0, 0.0333, 0.0667, 0.1, 0.1333});
  const std::vector<StampedPose> est = at_stamps({0.004, 0.0301, 0.0717, 0.183});
  const std::vector<Match> matches = associate(ref, est, 0.02);
  ASSERT_EQ(matches.size(), 3u);
  EXPECT_EQ(matches[0].ref_index, 0u);  // |0.004 - 0| = 4 ms
  EXPECT_EQ(matches[1].ref_index, 1u);  // |0.0301 - 0.0333| = 3.2 ms
  EXPECT_EQ(matches[2].ref_index, 2u);  // |0.0717 - 0.0667| = 5 ms; 0.183 is 49.7 ms from 0.1333
  EXPECT_EQ(matches[2].est_index, 2u);
}

TEST(Associate, EachStampIsUsedOnceGreedilyBySmallestDifference) {
  // EST 1.014 is 1 ms from REF 1.015 and takes it; EST 1.010, nearer to 1.015 (5 ms) than
  // to 1.000 (10 ms), gets 1.000. EST 2.003 and 2.009 want REF 2.0: the 3 ms one wins and
  // 2.009 stays unmatched (the next REF stamp is 1 s away).
  const std::vector<StampedPose> ref = at_stamps({1.0, 1.015, 2.0, 3.0});
  const std::vector<StampedPose> est = at_stamps({1.010, 1.014, 2.003, 2.009});
  const std::vector<Match> matches = associate(ref, est, 0.02);
  ASSERT_EQ(matches.size(), 3u);
  EXPECT_EQ(matches[0].est_index, 0u);
  EXPECT_EQ(matches[0].ref_index, 0u);
  EXPECT_EQ(matches[1].est_index, 1u);
  EXPECT_EQ(matches[1].ref_index, 1u);
  EXPECT_EQ(matches[2].est_index, 2u);
  EXPECT_EQ(matches[2].ref_index, 2u);
}

TEST(Associate, TheWindowIsOpenAsInAssociatePy) {
  // 2^-6 s apart exactly: associate.py keeps a difference strictly below max_difference.
  const std::vector<StampedPose> ref = at_stamps({1.0});
  const std::vector<StampedPose> est = at_stamps({1.015625});
  EXPECT_TRUE(associate(ref, est, 0.015625).empty());
  EXPECT_EQ(associate(ref, est, 0.0157).size(), 1u);
}

TEST(Associate, RejectsANonPositiveWindow) {
  EXPECT_THAT(error_of([] { associate(square(), square(), 0.0); }),
              HasSubstr("max_difference_s must be > 0 seconds, got 0"));
}

TEST(ErrorStatistics, MatchNumpyOnFourValues) {
  // {0, 0, 0, 0.01}: mean 0.0025, rmse sqrt(1e-4 / 4) = 0.005, median (0 + 0) / 2 = 0,
  // population std sqrt(mean of squares - mean^2) = sqrt(2.5e-5 - 6.25e-6) = 0.0043301270.
  const std::vector<double> errors{0.0, 0.01, 0.0, 0.0};
  const ErrorStatistics s = error_statistics(errors);
  EXPECT_DOUBLE_EQ(s.rmse, 0.005);
  EXPECT_DOUBLE_EQ(s.mean, 0.0025);
  EXPECT_DOUBLE_EQ(s.median, 0.0);
  EXPECT_NEAR(s.std, 0.0043301270189, 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 0.0);
  EXPECT_DOUBLE_EQ(s.max, 0.01);
  const std::vector<double> odd{3.0, 1.0, 2.0};
  EXPECT_DOUBLE_EQ(error_statistics(odd).median, 2.0);
}

TEST(Ate, ASquareMovedRigidlyHasNoErrorOnceAligned) {
  // EST = T * REF with T a 90 deg turn about z and a (2, 3, 4) m shift; the alignment
  // must find T^-1 and leave nothing.
  const Eigen::Isometry3d T = pose_at({2, 3, 4}, rotation_z_deg(90));
  std::vector<StampedPose> est = square();
  for (StampedPose& p : est) p.pose = T * p.pose;
  const AteResult ate = absolute_trajectory_error(square(), est);
  EXPECT_EQ(ate.pairs, 4u);
  EXPECT_LT(ate.translation_m.rmse, 1e-12);
  EXPECT_LT(ate.translation_m.max, 1e-12);
  EXPECT_TRUE(ate.ref_T_est.isApprox(T.inverse(), 1e-12));
}

TEST(Ate, WithoutAlignmentAConstantShiftIsTheError) {
  // Every EST position 3 cm along x and 4 cm along y off: 5 cm each, aligned 0.
  std::vector<StampedPose> est = square();
  for (StampedPose& p : est) p.pose.translation() += Eigen::Vector3d(0.03, 0.04, 0.0);
  const AteResult raw = absolute_trajectory_error(square(), est, {.align = false});
  EXPECT_NEAR(raw.translation_m.rmse, 0.05, 1e-15);
  EXPECT_NEAR(raw.translation_m.min, 0.05, 1e-15);
  EXPECT_LT(absolute_trajectory_error(square(), est).translation_m.rmse, 1e-12);
}

TEST(Ate, OneCornerOneCentimetreOffWithoutAlignment) {
  // Errors {0.01, 0, 0, 0}: RMSE 5 mm, mean 2.5 mm, median 0, max 1 cm (above).
  std::vector<StampedPose> est = square();
  est[2].pose.translation().z() += 0.01;
  const AteResult ate = absolute_trajectory_error(square(), est, {.align = false});
  EXPECT_NEAR(ate.translation_m.rmse, 0.005, 1e-15);
  EXPECT_NEAR(ate.translation_m.mean, 0.0025, 1e-15);
  EXPECT_EQ(ate.translation_m.median, 0.0);
  EXPECT_NEAR(ate.translation_m.max, 0.01, 1e-15);
}

TEST(Ate, ASaddleOfOneCentimetreIsLeftWholeByTheAlignment) {
  // Corners alternately 1 cm above and below the plane (+ - + -): the cross-covariance of
  // the centred points is diag(1, 1, 0) (sum of x * s and y * s vanish), so the best
  // rotation is the identity, the centroids coincide, and every residual stays 1 cm.
  std::vector<StampedPose> est = square();
  for (std::size_t i = 0; i < est.size(); ++i) est[i].pose.translation().z() += i % 2 == 0 ? 0.01 : -0.01;
  const AteResult ate = absolute_trajectory_error(square(), est);
  EXPECT_NEAR(ate.translation_m.rmse, 0.01, 1e-15);
  EXPECT_NEAR(ate.translation_m.std, 0.0, 1e-15);
  EXPECT_TRUE(ate.ref_T_est.isApprox(Eigen::Isometry3d::Identity(), 1e-15));
}

TEST(Ate, OneCornerOffIsSpreadOverAllByTheAlignment) {
  // One corner d = 1 cm above the plane. Centred, the offsets are d * (3/4, -1/4, -1/4,
  // -1/4) at the corners; a small tilt fits any a + b x + c y, leaving the saddle part
  // d * x * y / 0.25 of it: +-d/4 at every corner, RMSE 2.5 mm (to first order in the
  // tilt; the second-order change of the in-plane residuals is below 1e-6 m).
  std::vector<StampedPose> est = square();
  est[0].pose.translation().z() += 0.01;
  const AteResult ate = absolute_trajectory_error(square(), est);
  EXPECT_NEAR(ate.translation_m.rmse, 0.0025, 1e-6);
  EXPECT_NEAR(ate.translation_m.min, 0.0025, 1e-6);
  EXPECT_NEAR(ate.translation_m.max, 0.0025, 1e-6);
}

TEST(Ate, UsesOnlyAssociatedPoses) {
  // A fifth EST pose 50 ms from the last REF stamp, far off, is not associated.
  std::vector<StampedPose> ref = square();
  std::vector<StampedPose> est = square();
  for (StampedPose& p : est) p.timestamp_s += 0.005;
  ref.push_back({4.0, pose_at({0.5, 0.5, 0})});
  est.push_back({4.05, pose_at({9, 9, 9})});
  const AteResult ate = absolute_trajectory_error(ref, est);
  EXPECT_EQ(ate.pairs, 4u);
  EXPECT_LT(ate.translation_m.max, 1e-12);
  ASSERT_EQ(ate.residuals_m.size(), 4u);
}

TEST(Ate, NeedsThreeAssociatedPosesToAlign) {
  std::vector<StampedPose> est = square();
  est[2].timestamp_s += 0.5;
  est[3].timestamp_s += 0.5;
  EXPECT_THAT(error_of([&] { absolute_trajectory_error(square(), est); }),
              HasSubstr("needs at least 3 associated poses to align the trajectories, got 2 (EST stamps within "
                        "0.02 s of a REF stamp; 4 REF and 4 EST poses)"));
  EXPECT_EQ(absolute_trajectory_error(square(), est, {.align = false}).pairs, 2u);
}

TEST(Rpe, AConstantExtraRotationRateIsItsDegreesPerSecond) {
  // REF turns about z at 10 deg/s, EST at 12 deg/s, both at the origin; EST stamps 0.9 s
  // apart, so with delta = 1 s each pose pairs with the next (1.8 s away is farther) and
  // the pair (3, 4) ends on the last pose and is skipped. Each pair's error is a 2 deg/s
  // x 0.9 s = 1.8 deg turn about z, no translation: 1.8 deg and 2 deg/s.
  std::vector<StampedPose> ref, est;
  for (int i = 0; i < 5; ++i) {
    const double t = 0.9 * i;
    ref.push_back({t, pose_at({0, 0, 0}, rotation_z_deg(10.0 * t))});
    est.push_back({t, pose_at({0, 0, 0}, rotation_z_deg(12.0 * t))});
  }
  const RpeResult rpe = relative_pose_error(ref, est, {.delta_s = 1.0});
  EXPECT_EQ(rpe.matched, 5u);
  EXPECT_EQ(rpe.pairs, 3u);
  EXPECT_NEAR(rpe.rotation_deg.rmse, 1.8, 1e-9);
  EXPECT_NEAR(rpe.rotation_deg.min, 1.8, 1e-9);
  EXPECT_NEAR(rpe.rotation_deg_per_s.rmse, 2.0, 1e-9);
  EXPECT_LT(rpe.translation_m.max, 1e-12);
}

TEST(Rpe, AOnePercentFastEstimateDriftsOneCentimetrePerSecond) {
  // REF moves along x at 1 m/s, EST at 1.01 m/s, both unrotated, poses every 0.5 s from 0
  // to 3 s: each pose pairs with the one 1 s later, (i, i + 2) for i = 0..3 (from i = 4 on
  // the partner is the last pose). Each relative motion is 1 cm too long: 1 cm, 1 cm/s.
  // An EST pose at 3.25 s has no REF stamp within 20 ms and plays no part.
  std::vector<StampedPose> ref, est;
  for (int i = 0; i <= 6; ++i) {
    const double t = 0.5 * i;
    ref.push_back({t, pose_at({t, 0, 0})});
    est.push_back({t, pose_at({1.01 * t, 0, 0})});
  }
  est.push_back({3.25, pose_at({5, 5, 5})});
  const RpeResult rpe = relative_pose_error(ref, est);
  EXPECT_EQ(rpe.matched, 7u);
  EXPECT_EQ(rpe.pairs, 4u);
  EXPECT_NEAR(rpe.translation_m.rmse, 0.01, 1e-12);
  EXPECT_NEAR(rpe.translation_m.max, 0.01, 1e-12);
  EXPECT_NEAR(rpe.translation_m_per_s.rmse, 0.01, 1e-12);
  EXPECT_LT(rpe.rotation_deg.max, 1e-9);
}

TEST(Rpe, ARigidlyMovedTrajectoryHasNoRelativeError) {
  // Relative motions do not see a change of world frame: (T a)^-1 (T b) = a^-1 b.
  const Eigen::Isometry3d T = pose_at({2, 3, 4}, rotation_z_deg(90));
  std::vector<StampedPose> ref, est;
  for (int i = 0; i <= 8; ++i) {
    const double t = 0.25 * i;
    ref.push_back({t, pose_at({std::sin(t), t, 0.1 * t * t},
                              Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix())});
    est.push_back({t, T * ref.back().pose});
  }
  const RpeResult rpe = relative_pose_error(ref, est);
  EXPECT_GT(rpe.pairs, 0u);
  EXPECT_LT(rpe.translation_m.max, 1e-12);
  EXPECT_LT(rpe.rotation_deg.max, 1e-6);
}

TEST(Rpe, NoPairIsAnError) {
  // Two poses: the only partner of the first is the last pose, which the script skips.
  const std::vector<StampedPose> two = at_stamps({0.0, 1.0});
  EXPECT_THAT(error_of([&] { relative_pose_error(two, two); }),
              HasSubstr("found no pose pair 1 s apart among 2 associated poses"));
  EXPECT_THAT(error_of([&] { relative_pose_error(square(), square(), {.delta_s = -1.0}); }),
              HasSubstr("delta_s must be > 0 seconds, got -1"));
}

}  // namespace
}  // namespace vkloco::eval
