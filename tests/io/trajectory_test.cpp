#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_folder.hpp"
#include "vkloco/io/trajectory.hpp"

namespace vkloco::io {
namespace {

using ::testing::HasSubstr;
using test::error_of;

class Trajectory : public test::TempFolderTest {};

Eigen::Isometry3d pose_of(double angle, const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.rotate(Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()));
  pose.translation() = t;
  return pose;
}

void expect_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST_F(Trajectory, TumRoundTrip) {
  const std::vector<StampedPose> poses{{1305031102.175304, pose_of(0.3, {1, -2, 3})},
                                       {1305031102.211214, pose_of(-2.5, {0.1, 0.2, -0.3})}};
  write_tum_trajectory(folder() / "gt.txt", poses, "camera in world");
  const std::vector<StampedPose> back = read_tum_trajectory(folder() / "gt.txt");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(back[i].timestamp_s, poses[i].timestamp_s, 1e-6);
    expect_near(back[i].pose, poses[i].pose);
  }
}

TEST_F(Trajectory, ReadsTumGroundTruthAsPublished) {
  // The first lines of TUM's freiburg1_xyz groundtruth.txt (4-decimal quaternions).
  write_text("gt.txt",
             "# ground truth trajectory\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n"
             "# timestamp tx ty tz qx qy qz qw\n"
             "1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986\n"
             "1305031098.6758 1.3543 0.6306 1.6360 0.6129 0.5966 -0.3316 -0.3980\n");
  const std::vector<StampedPose> poses = read_tum_trajectory(folder() / "gt.txt");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses[1].pose.translation().x(), 1.3543, 1e-12);
  EXPECT_NEAR((poses[0].pose.rotation().transpose() * poses[0].pose.rotation() - Eigen::Matrix3d::Identity()).norm(),
              0.0, 1e-12);
}

TEST_F(Trajectory, ErrorsNameTheFileAndLine) {
  const auto error_for = [&](const std::string& text) {
    write_text("t.txt", text);
    return error_of([&] { read_tum_trajectory(folder() / "t.txt"); });
  };
  EXPECT_THAT(error_for("# c\n1 0 0 0 0 0 0\n"),
              HasSubstr("t.txt:2: expected 8 fields 'timestamp tx ty tz qx qy qz qw', got 7"));
  EXPECT_THAT(error_for("1 0 0 zero 0 0 0 1\n"), HasSubstr("t.txt:1: field 4 must be a finite number, got 'zero'"));
  EXPECT_THAT(error_for("1 0 0 nan 0 0 0 1\n"), HasSubstr("t.txt:1: field 4 must be a finite number"));
  EXPECT_THAT(error_for("1 0 0 0 0 0 0 2\n"), HasSubstr("t.txt:1: the quaternion qx qy qz qw must have unit length, got length 2"));
  EXPECT_THAT(error_for("2 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 0 1\n"), HasSubstr("t.txt:3: timestamp 1 does not increase"));
  EXPECT_THAT(error_of([&] { read_tum_trajectory(folder() / "missing.txt"); }), HasSubstr("missing.txt: no such file"));
}

TEST_F(Trajectory, ObjectPosesRoundTripAndShareTimestamps) {
  const std::vector<StampedObjectPose> poses{{0.0, "bobbin", pose_of(0.1, {0, 0, 1.5})},
                                             {0.0, "unwinder", pose_of(1.0, {1, 0, 2})},
                                             {0.033333, "bobbin", pose_of(0.12, {0, 0, 1.49})}};
  write_object_poses(folder() / "objects.txt", poses);
  const std::vector<StampedObjectPose> back = read_object_poses(folder() / "objects.txt");
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].name, poses[i].name);
    EXPECT_NEAR(back[i].timestamp_s, poses[i].timestamp_s, 1e-6);
    expect_near(back[i].c_T_o, poses[i].c_T_o);
  }
}

TEST_F(Trajectory, ObjectPoseErrors) {
  write_text("o.txt", "1 bobbin 0 0 1 0 0 0 1\n0.5 bobbin 0 0 1 0 0 0 1\n");
  EXPECT_THAT(error_of([&] { read_object_poses(folder() / "o.txt"); }),
              HasSubstr("o.txt:2: timestamp 0.5 is earlier than the line before"));
  write_text("o.txt", "1 0 0 1 0 0 0 1\n");
  EXPECT_THAT(error_of([&] { read_object_poses(folder() / "o.txt"); }),
              HasSubstr("o.txt:1: expected 9 fields 'timestamp name tx ty tz qx qy qz qw', got 8"));
  const std::vector<StampedObjectPose> spaced{{0.0, "my bobbin", Eigen::Isometry3d::Identity()}};
  EXPECT_THAT(error_of([&] { write_object_poses(folder() / "w.txt", spaced); }),
              HasSubstr("object name 'my bobbin' must be non-empty, without white space"));
}

TEST_F(Trajectory, PoseFileRoundTrip) {
  const Eigen::Isometry3d pose = pose_of(0.7, {0.25, -0.5, 1.75});
  write_pose_file(folder() / "p.txt", pose);
  EXPECT_TRUE(read_pose_file(folder() / "p.txt").isApprox(pose, 1e-15));
}

TEST_F(Trajectory, PoseFileErrors) {
  const auto error_for = [&](const std::string& text) {
    write_text("p.txt", text);
    return error_of([&] { read_pose_file(folder() / "p.txt"); });
  };
  EXPECT_THAT(error_for("1 0 0 0\n0 1 0 0\n0 0 1 0\n"), HasSubstr("p.txt: a pose file has 16 numbers (a row-major 4x4 matrix), got 12"));
  EXPECT_THAT(error_for("1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1 5\n"), HasSubstr("p.txt:4: a pose file has 16 numbers"));
  EXPECT_THAT(error_for("1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n"), HasSubstr("p.txt: the last row of the pose must be 0 0 0 1"));
  EXPECT_THAT(error_for("2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"), HasSubstr("p.txt: the pose's rotation must be orthonormal"));
  EXPECT_THAT(error_for("1 0 0 x\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"), HasSubstr("p.txt:1: field 4 must be a finite number, got 'x'"));
}

}  // namespace
}  // namespace vkloco::io
