// Machine registration (vkloco/slam/machine_registration.hpp) on map clouds that it did
// not make: the original lab.glb and unwinder.glb, the unwinder where the synthetic
// scenarios put it (engine/sensor/scenarios_static.cpp, lab_T_unwinder), ray cast on the
// CPU through the Azure Kinect's WFOV lens from head height (1.5 m), with the sensor's
// depth noise, fused into 2 cm voxels with normals from the voxels' neighbourhoods.
#include "vkloco/slam/machine_registration.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <map>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "support/error_of.hpp"
#include "support/pose_error.hpp"
#include "support/shapes.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/ray_caster.hpp"
#include "vkloco/sensor/depth_noise.hpp"

namespace vkloco::slam {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
constexpr double kVoxelM = 0.02;
constexpr double kEyeHeightM = 1.5;

// The synthetic scenarios' unwinder: x 4.6 m, turned by pi, its back portal 0.4 m from
// the lab's wall at x = 6 m.
Eigen::Isometry3d lab_T_unwinder() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(4.6, 0.0, 0.0);
  pose.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

// Camera (x right, y down, z forward) at `eye` looking at `target`, level.
Eigen::Isometry3d looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear() << x, z.cross(x), z;
  w_T_c.translation() = eye;
  return w_T_c;
}

struct VoxelSum {
  Eigen::Vector3d position_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d towards_cameras = Eigen::Vector3d::Zero();
  int count = 0;
};
using VoxelKey = std::array<int, 3>;

// A map's dense cloud as `map build` makes one: depth points averaged per voxel, normals by
// a plane fit to the neighbouring voxels (3 x 3 x 3), facing the cameras that saw them.
class CloudFusion {
 public:
  void add(const std::vector<std::uint16_t>& depth_mm, const camera::RayTable& rays, const Eigen::Isometry3d& w_T_c) {
    for (int v = 0; v < rays.height(); ++v) {
      for (int u = 0; u < rays.width(); ++u) {
        const std::uint16_t d = depth_mm[std::size_t(v) * std::size_t(rays.width()) + std::size_t(u)];
        const auto ray = rays.ray(u, v);
        if (d == 0 || !ray) continue;
        const Eigen::Vector3d p_w = w_T_c * (1e-3 * d * Eigen::Vector3d(ray->x(), ray->y(), 1.0));
        VoxelSum& voxel = voxels_[key_of(p_w)];
        voxel.position_sum += p_w;
        voxel.towards_cameras += (w_T_c.translation() - p_w).normalized();
        ++voxel.count;
      }
    }
  }

  DenseCloud cloud() const {
    DenseCloud out;
    out.voxel_m = kVoxelM;
    for (const auto& [key, voxel] : voxels_) {
      Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = voxels_.find({key[0] + dx, key[1] + dy, key[2] + dz});
            if (it == voxels_.end()) continue;
            const Eigen::Vector3d p = it->second.position_sum / it->second.count;
            scatter += p * p.transpose();
            sum += p;
            ++n;
          }
        }
      }
      if (n < 4) continue;  // no plane to fit
      const Eigen::Vector3d mean = sum / n;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> fit(scatter / n - mean * mean.transpose());
      Eigen::Vector3d normal = fit.eigenvectors().col(0);
      if (normal.dot(voxel.towards_cameras) < 0.0) normal = -normal;
      out.points_w.push_back((voxel.position_sum / voxel.count).cast<float>());
      out.normals_w.push_back(normal.cast<float>());
    }
    return out;
  }

 private:
  static VoxelKey key_of(const Eigen::Vector3d& p) {
    return {int(std::floor(p.x() / kVoxelM)), int(std::floor(p.y() / kVoxelM)), int(std::floor(p.z() / kVoxelM))};
  }
  std::map<VoxelKey, VoxelSum> voxels_;
};

// A machine placed in the lab.
struct Placed {
  const mesh::Model* model;
  Eigen::Isometry3d lab_T_machine;
};

// The lab and `machines` seen by cameras at w_T_cameras, rays_per_side x rays_per_side
// depth pixels each.
DenseCloud fused_cloud(const std::vector<Placed>& machines, const std::vector<Eigen::Isometry3d>& w_T_cameras,
                       int rays_per_side) {
  const camera::Calibration calibration =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
  const camera::RayTable rays(camera::resized(calibration.depth, rays_per_side, rays_per_side));
  std::vector<mesh::Mesh> merged{mesh::merge_meshes(mesh::load_model(VKLOCO_ASSETS_DIR "/models/lab.glb"))};
  for (const Placed& machine : machines) merged.push_back(mesh::merge_meshes(*machine.model));
  std::vector<render::TriangleMesh> meshes;
  for (const mesh::Mesh& m : merged) meshes.push_back({m.positions, m.indices});
  CloudFusion fusion;
  std::uint64_t frame = 0;
  for (const Eigen::Isometry3d& w_T_c : w_T_cameras) {
    std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = w_T_c.inverse(), .object_id = 1}};
    for (std::uint32_t k = 0; k < machines.size(); ++k) {
      instances.push_back({.mesh = k + 1, .c_T_o = w_T_c.inverse() * machines[k].lab_T_machine, .object_id = k + 2});
    }
    const render::DepthFrame exact = render::ray_cast(rays, meshes, instances, {}, 2);
    const std::vector<std::uint16_t> measured = sensor::measure_depth(
        {.exact_depth_m = exact.depth_m, .seed = 9, .frame = frame++}, rays, sensor::DepthNoiseOptions{},
        calibration.depth_scale);
    fusion.add(measured, rays, w_T_c);
  }
  return fusion.cloud();
}

// The lab and `machines`, seen from head height, 1.6 m from `centre_w` at the azimuths
// given (from the lab's +x), looking at a point 0.6 m above it.
DenseCloud map_cloud(const std::vector<Placed>& machines, const Eigen::Vector3d& centre_w,
                     const std::vector<double>& azimuths_deg) {
  std::vector<Eigen::Isometry3d> w_T_cameras;
  for (const double azimuth_deg : azimuths_deg) {
    const double a = azimuth_deg * kPi / 180.0;
    const Eigen::Vector3d eye = centre_w + Eigen::Vector3d(1.6 * std::cos(a), 1.6 * std::sin(a), kEyeHeightM);
    w_T_cameras.push_back(looking_at(eye, centre_w + Eigen::Vector3d(0.0, 0.0, 0.6)));
  }
  // Half the resolution is a 3 mm spacing at 1 m: still several depth points per voxel.
  return fused_cloud(machines, w_T_cameras, 256);
}

const mesh::Model& unwinder() {
  static const mesh::Model model = mesh::load_model(VKLOCO_ASSETS_DIR "/models/unwinder.glb");
  return model;
}

// The centre of the unwinder's footprint (x in [-1.0, 0.5], y in [-0.7, 1.1] m in its
// frame) in the lab.
Eigen::Vector3d unwinder_centre_w() { return lab_T_unwinder() * Eigen::Vector3d(-0.25, 0.2, 0.0); }

// Every 15 deg around the unwinder where a person fits between it and the wall: 60 to
// 300 deg (the unwinder's +x side, its slot's open end, faces 180 deg).
std::vector<double> around_the_unwinder_deg() {
  std::vector<double> azimuths;
  for (double a = 60.0; a <= 300.0; a += 15.0) azimuths.push_back(a);
  return azimuths;
}

// Each cloud is made once per test binary, when a test first needs it (ctest runs every
// test in a process of its own).
const DenseCloud& fully_mapped() {
  static const DenseCloud cloud =
      map_cloud({{&unwinder(), lab_T_unwinder()}}, unwinder_centre_w(), around_the_unwinder_deg());
  return cloud;
}

// The whole lab, its floor, walls, pillars and shelves, as a mapping walk sees it: from
// the corners of the loop that the lab-map scenario walks (engine/sensor/
// scenarios_static.cpp), which passes the unwinder on three sides, and halfway between
// them, looking north, east, south and west, 20 deg down, and, within 2.6 m of the
// unwinder (the depth's reach), at the unwinder's middle; 160 x 160 rays, a 2 cm spacing
// (the voxel) at 1.5 m. With the corners alone, at 192 x 192 rays (684k points), FPFH
// matches, which the global search used before, still found the unwinder; with the stops
// between them too (773k), they did not, as in the map of the whole lab walk.
const DenseCloud& whole_lab_mapped() {
  static const DenseCloud cloud = [] {
    const std::vector<Eigen::Vector2d> loop{{5.0, 3.5},   {5.3, 2.6},  {4.5, 2.1},   {3.5, 1.5},  {3.0, 0.0},
                                            {3.5, -1.5},  {4.5, -2.1}, {5.3, -2.6},  {5.0, -3.5}, {3.6, -3.7},
                                            {1.5, -3.5},  {-0.5, -3.0}, {-1.8, -1.6}, {-2.2, 0.0}, {-1.8, 1.6},
                                            {-0.5, 3.0},  {1.5, 3.5},  {3.6, 3.7}};
    std::vector<Eigen::Isometry3d> w_T_cameras;
    std::vector<Eigen::Vector2d> stops;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      stops.push_back(loop[i]);
      stops.push_back(0.5 * (loop[i] + loop[(i + 1) % loop.size()]));
    }
    for (const Eigen::Vector2d& p : stops) {
      const Eigen::Vector3d eye(p.x(), p.y(), kEyeHeightM);
      for (int k = 0; k < 4; ++k) {
        const double a = k * kPi / 2.0;
        const Eigen::Vector3d ahead(std::cos(a), std::sin(a), -std::tan(20.0 * kPi / 180.0));
        w_T_cameras.push_back(looking_at(eye, eye + ahead));
      }
      const Eigen::Vector3d middle_w = unwinder_centre_w() + Eigen::Vector3d(0.0, 0.0, 0.7);
      if ((middle_w - eye).head<2>().norm() < 2.6) w_T_cameras.push_back(looking_at(eye, middle_w));
    }
    return fused_cloud({{&unwinder(), lab_T_unwinder()}}, w_T_cameras, 160);
  }();
  return cloud;
}

// Only from in front of the slot's open end, +-30 deg.
const DenseCloud& mapped_from_the_front() {
  static const DenseCloud cloud =
      map_cloud({{&unwinder(), lab_T_unwinder()}}, unwinder_centre_w(), {150.0, 165.0, 180.0, 195.0, 210.0});
  return cloud;
}

const DenseCloud& mapped_without_the_machine() {
  static const DenseCloud cloud = map_cloud({}, unwinder_centre_w(), around_the_unwinder_deg());
  return cloud;
}

// A cabinet, 1.2 x 0.8 x 1.0 m, its origin on the floor under its centre: the same after a
// half turn.
const mesh::Model& cabinet() {
  static const mesh::Model model = [] {
    const test::Shape box = test::make_box({1.2f, 0.8f, 1.0f}, 1);
    mesh::Mesh m;
    m.name = "cabinet";
    for (const Eigen::Vector3f& p : box.positions) m.positions.push_back(p + Eigen::Vector3f(0.0f, 0.0f, 0.5f));
    m.indices = box.indices;
    mesh::compute_normals(m);
    return mesh::Model{{m}};
  }();
  return model;
}

Eigen::Isometry3d lab_T_cabinet() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-1.0, 1.0, 0.0);
  pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

const DenseCloud& cabinet_mapped() {
  static const DenseCloud cloud = [] {
    std::vector<double> azimuths;
    for (double a = 0.0; a < 360.0; a += 30.0) azimuths.push_back(a);
    return map_cloud({{&cabinet(), lab_T_cabinet()}}, lab_T_cabinet().translation(), azimuths);
  }();
  return cloud;
}

RegistrationResult timed_registration(const DenseCloud& cloud, const RegistrationOptions& options,
                                      const mesh::Model& model = unwinder(),
                                      const Eigen::Isometry3d& lab_T_machine = lab_T_unwinder()) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t start_cpu = std::clock();
  RegistrationResult result = register_machine(cloud, model, options);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  const double cpu_s = double(std::clock() - start_cpu) / CLOCKS_PER_SEC;
  const test::PoseError error = test::error_between(lab_T_machine, result.map_T_machine);
  std::cout << "registration of " << cloud.points_w.size() << " map points: " << elapsed.count() << " s (" << cpu_s
            << " s CPU), " << to_string(result.status) << ", fitness " << result.fitness << " ("
            << result.covered_samples << " of " << result.visible_samples << "), rmse " << result.rmse_m * 1000.0
            << " mm, runner-up " << result.runner_up_fitness << ", error " << error.translation_m * 1000.0 << " mm "
            << error.rotation_deg << " deg" << (result.refusal.empty() ? "" : ": ") << result.refusal << "\n";
  return result;
}

void expect_accurate(const RegistrationResult& result) {
  ASSERT_TRUE(result.registered()) << result.refusal;
  const test::PoseError error = test::error_between(lab_T_unwinder(), result.map_T_machine);
  EXPECT_LE(error.translation_m, 0.01);
  EXPECT_LE(error.rotation_deg, 1.0);
  EXPECT_GE(result.fitness, 0.8);
  EXPECT_GT(result.correspondences, 1000);
  // The covariance is a covariance, and as confident as thousands of millimetre residuals
  // make it.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(result.covariance);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(std::sqrt(result.covariance.topLeftCorner<3, 3>().diagonal().maxCoeff()), 0.002);
  EXPECT_LT(std::sqrt(result.covariance.bottomRightCorner<3, 3>().diagonal().maxCoeff()), 0.2 * kPi / 180.0);
}

TEST(MachineRegistration, FindsTheUnwinderInAMappedLabWithoutAGuess) {
  expect_accurate(timed_registration(fully_mapped(), {}));
}

// Walls, pillars and shelves give the model's parts many look-alikes: the global search
// must still find the one placement where all of them fit.
TEST(MachineRegistration, FindsTheUnwinderInAMapOfTheWholeLabWithoutAGuess) {
  expect_accurate(timed_registration(whole_lab_mapped(), {}));
}

TEST(MachineRegistration, FindsTheUnwinderFromAGuess30cmAnd20DegOffTheSameTwice) {
  RegistrationOptions options;
  options.guess = FloorPlacement{4.6 + 0.18, 0.24, kPi + 20.0 * kPi / 180.0};
  const RegistrationResult first = timed_registration(fully_mapped(), options);
  expect_accurate(first);
  EXPECT_EQ(register_machine(fully_mapped(), unwinder(), options).map_T_machine.matrix(), first.map_T_machine.matrix());
}

TEST(MachineRegistration, RefusesAnUnwinderMappedFromOneSideAsPartlyMapped) {
  const RegistrationResult result = timed_registration(mapped_from_the_front(), {});
  EXPECT_EQ(result.status, RegistrationStatus::partly_mapped);
  EXPECT_THAT(result.refusal, HasSubstr("only partly mapped"));
  EXPECT_LT(result.fitness, RegistrationOptions{}.min_fitness);
}

TEST(MachineRegistration, RefusesAMapWithoutTheMachine) {
  const RegistrationResult result = timed_registration(mapped_without_the_machine(), {});
  EXPECT_EQ(result.status, RegistrationStatus::not_found);
  EXPECT_THAT(result.refusal, HasSubstr("does not seem to be in the map"));
}

// Half a turn maps the cabinet onto itself: without a guess two placements fit equally
// well; a guess within 30 deg of one leaves only that one.
TEST(MachineRegistration, RefusesASymmetricCabinetAsAmbiguousUnlessGuessed) {
  const RegistrationResult unguessed = timed_registration(cabinet_mapped(), {}, cabinet(), lab_T_cabinet());
  EXPECT_EQ(unguessed.status, RegistrationStatus::ambiguous);
  EXPECT_THAT(unguessed.refusal, HasSubstr("180 deg apart fit almost equally well"));

  RegistrationOptions options;
  options.guess = FloorPlacement{-1.1, 0.9, 0.3 + 15.0 * kPi / 180.0};
  const RegistrationResult guessed = timed_registration(cabinet_mapped(), options, cabinet(), lab_T_cabinet());
  ASSERT_TRUE(guessed.registered()) << guessed.refusal;
  const test::PoseError error = test::error_between(lab_T_cabinet(), guessed.map_T_machine);
  EXPECT_LE(error.translation_m, 0.01);
  EXPECT_LE(error.rotation_deg, 1.0);
}

TEST(MachineRegistration, AnEmptyModelOrCloudIsAClearError) {
  DenseCloud floor_patch;
  floor_patch.voxel_m = kVoxelM;
  for (int i = 0; i < 10; ++i) {
    floor_patch.points_w.emplace_back(0.02f * float(i), 0.0f, 0.0f);
    floor_patch.normals_w.emplace_back(0.0f, 0.0f, 1.0f);
  }
  EXPECT_THAT(test::error_of([&] { register_machine(floor_patch, mesh::Model{}); }),
              HasSubstr("the model has no triangle with an area"));
  EXPECT_THAT(test::error_of([&] { register_machine(DenseCloud{}, unwinder()); }),
              HasSubstr("the map's dense cloud is empty"));
  DenseCloud missing_normal = floor_patch;
  missing_normal.normals_w.pop_back();
  EXPECT_THAT(test::error_of([&] { register_machine(missing_normal, unwinder()); }),
              HasSubstr("has 9 normals for 10 points"));
  RegistrationOptions bad;
  bad.min_fitness = 1.5;
  EXPECT_THAT(test::error_of([&] { register_machine(floor_patch, unwinder(), bad); }),
              HasSubstr("option min_fitness must be in (0, 1], got 1.5"));
}

}  // namespace
}  // namespace vkloco::slam
