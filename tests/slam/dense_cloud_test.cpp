// The dense cloud against analytic scenes: a plane seen by a pinhole camera, fused from
// one or more views.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/slam/dense_cloud.hpp"

namespace vkloco::slam {
namespace {

using ::testing::HasSubstr;

camera::Intrinsics pinhole(int width, int height) {
  camera::Intrinsics k;
  k.model = camera::LensModel::pinhole;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.8 * width;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

// The depth of the plane z_w = wall_m seen from w_T_c (z of the camera's points).
std::vector<float> plane_depth(const camera::RayTable& rays, const Eigen::Isometry3d& w_T_c, double wall_m) {
  std::vector<float> depth(std::size_t(rays.width()) * std::size_t(rays.height()), 0.0f);
  for (int v = 0; v < rays.height(); ++v) {
    for (int u = 0; u < rays.width(); ++u) {
      const auto ray = rays.ray(u, v);
      if (!ray) continue;
      const Eigen::Vector3d dir_w = w_T_c.linear() * Eigen::Vector3d(ray->x(), ray->y(), 1.0);
      const double s = (wall_m - w_T_c.translation().z()) / dir_w.z();
      if (s > 0.0) depth[std::size_t(v) * std::size_t(rays.width()) + std::size_t(u)] = float(s);
    }
  }
  return depth;
}

TEST(CloudFusion, APlaneSeenTwiceGivesPointsOnItWithNormalsTowardsTheCamera) {
  const camera::RayTable rays(pinhole(160, 120));
  CloudFusion fusion({.voxel_m = 0.02, .max_depth_m = 3.0, .min_images = 2});
  const Eigen::Isometry3d first = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d second = Eigen::Isometry3d::Identity();
  second.translation() = Eigen::Vector3d(0.1, -0.05, 0.2);
  second.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  fusion.add_depth(rays, plane_depth(rays, first, 1.5), first);
  fusion.add_depth(rays, plane_depth(rays, second, 1.5), second);
  const DenseCloud cloud = fusion.cloud();
  EXPECT_EQ(fusion.images(), 2u);
  ASSERT_GT(cloud.points_w.size(), 1000u);
  ASSERT_EQ(cloud.normals_w.size(), cloud.points_w.size());
  EXPECT_DOUBLE_EQ(cloud.voxel_m, 0.02);
  // The views' footprint is about 1.9 x 1.4 m: some 6600 voxels of 2 cm where both overlap.
  EXPECT_LT(cloud.points_w.size(), 8000u);
  for (std::size_t i = 0; i < cloud.points_w.size(); ++i) {
    ASSERT_NEAR(cloud.points_w[i].z(), 1.5, 1e-5);
    ASSERT_NEAR(cloud.normals_w[i].z(), -1.0, 1e-4) << "the cameras are at z < 1.5";
  }
}

TEST(CloudFusion, KeepsOnlyVoxelsThatEnoughImagesSawAndNothingBeyondTheRange) {
  const camera::RayTable rays(pinhole(80, 60));
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  CloudFusion twice({.voxel_m = 0.05, .min_images = 2});
  twice.add_depth(rays, plane_depth(rays, pose, 1.0), pose);
  EXPECT_GT(twice.voxels(), 0u);
  EXPECT_TRUE(twice.cloud().points_w.empty()) << "one image is not enough";
  CloudFusion once({.voxel_m = 0.05, .min_images = 1});
  once.add_depth(rays, plane_depth(rays, pose, 1.0), pose);
  EXPECT_FALSE(once.cloud().points_w.empty());
  CloudFusion near({.voxel_m = 0.05, .max_depth_m = 0.9, .min_images = 1});
  near.add_depth(rays, plane_depth(rays, pose, 1.0), pose);
  EXPECT_EQ(near.voxels(), 0u);
}

TEST(CloudFusion, TwoRunsGiveTheSameCloud) {
  const camera::RayTable rays(pinhole(80, 60));
  const auto run = [&] {
    CloudFusion fusion({.voxel_m = 0.03, .min_images = 1});
    for (int k = 0; k < 3; ++k) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation().x() = 0.07 * k;
      fusion.add_depth(rays, plane_depth(rays, pose, 1.2 + 0.01 * k), pose);
    }
    return fusion.cloud();
  };
  const DenseCloud a = run(), b = run();
  EXPECT_EQ(a.points_w, b.points_w);
  EXPECT_EQ(a.normals_w, b.normals_w);
}

TEST(CloudFusion, WrongSizesAndOptionsAreErrors) {
  const camera::RayTable rays(pinhole(80, 60));
  CloudFusion fusion;
  EXPECT_THAT([&] { fusion.add_depth(rays, std::vector<float>(10, 1.0f), Eigen::Isometry3d::Identity()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("10 pixels for a 80x60 camera")));
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::nan("");
  EXPECT_THAT([&] { fusion.add_depth(rays, std::vector<float>(80 * 60, 1.0f), nan_pose); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not finite")));
  EXPECT_THROW(CloudFusion({.voxel_m = 0.0}), Error);
  EXPECT_THROW(CloudFusion({.min_images = 0}), Error);
}

}  // namespace
}  // namespace vkloco::slam
