// The scripted scenarios stay within what the brief and the tracker expect: smooth motion
// (about 2 cm and 2 deg per 30 Hz frame at most; lab-turn, made to turn fast, 6 deg) and
// the bobbin 0.6-2 m from the camera.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/sensor/scenario.hpp"

namespace vkloco::sensor {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kModels = VKLOCO_ASSETS_DIR "/models";

double angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180.0 / M_PI;
}

class EveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenario, MovesSmoothlyAndKeepsTheBobbinInRange) {
  const Scenario s = make_scenario(GetParam(), kModels);
  EXPECT_EQ(s.name, GetParam());
  int bobbin = -1;
  for (std::size_t m = 0; m < s.models.size(); ++m) {
    if (s.models[m].name == "bobbin") bobbin = int(m);
  }
  const double max_turn_deg = GetParam() == "lab-turn" ? 6.0 : 2.0;
  // 60 s, every third frame checked against the frame before it.
  for (int frame = 1; frame < 1800; frame += 3) {
    const ScenarioPoses before = s.poses_at((frame - 1) / 30.0);
    const ScenarioPoses now = s.poses_at(frame / 30.0);
    ASSERT_EQ(now.w_T_o.size(), s.models.size());
    EXPECT_LE((now.w_T_c.translation() - before.w_T_c.translation()).norm(), 0.021) << "frame " << frame;
    EXPECT_LE(angle_deg(now.w_T_c, before.w_T_c), max_turn_deg) << "frame " << frame;
    if (bobbin < 0) continue;
    const Eigen::Isometry3d c_T_b = now.w_T_c.inverse() * now.w_T_o[std::size_t(bobbin)];
    const Eigen::Isometry3d w_T_b_before = before.w_T_o[std::size_t(bobbin)];
    EXPECT_GE(c_T_b.translation().norm(), 0.6) << "frame " << frame;
    EXPECT_LE(c_T_b.translation().norm(), 2.0) << "frame " << frame;
    EXPECT_GT(c_T_b.translation().z(), 0.0) << "the bobbin is in front of the camera";
    EXPECT_LE((now.w_T_o[std::size_t(bobbin)].translation() - w_T_b_before.translation()).norm(), 0.021);
    EXPECT_LE(angle_deg(now.w_T_o[std::size_t(bobbin)], w_T_b_before), 2.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenario, EveryScenario, ::testing::ValuesIn(scenario_names()),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(Scenario, BlocksApproachFrom60To40cmInFrontOfTheCamera) {
  const Scenario s = make_scenario("blocks-approach", kModels);
  ASSERT_EQ(s.models.size(), 3u);
  ASSERT_EQ(s.models[1].name, "blocks");
  EXPECT_TRUE(s.models[1].ground_truth);
  const auto distance_m = [&](double t) {
    const ScenarioPoses poses = s.poses_at(t);
    const Eigen::Vector3d centre_c = poses.w_T_c.inverse() * poses.w_T_o[1] * Eigen::Vector3d(0, 0, 0.06);
    EXPECT_GT(centre_c.z(), 0.3) << "t " << t;
    EXPECT_LT(std::hypot(centre_c.x(), centre_c.y()), 0.05 * centre_c.z()) << "near the image centre at t " << t;
    return centre_c.norm();
  };
  EXPECT_NEAR(distance_m(0.0), 0.6, 1e-9);
  EXPECT_NEAR(distance_m(4.0), 0.4, 1e-9);  // frame 120
  for (int frame = 0; frame < 1800; frame += 7) {
    EXPECT_GE(distance_m(frame / 30.0), 0.4 - 1e-9);
    EXPECT_LE(distance_m(frame / 30.0), 0.6 + 1e-9);
  }
}

TEST(Scenario, KeepsEachModelAsLoadedBesideTheSubdividedOne) {
  const Scenario s = make_scenario("blocks-approach", kModels);
  const mesh::Model file = mesh::load_model(kModels / "blocks.glb");
  const ScenarioModel& blocks = s.models[1];
  EXPECT_EQ(mesh::triangle_count(blocks.original), mesh::triangle_count(file));
  EXPECT_EQ(blocks.original.meshes[0].positions, file.meshes[0].positions);
  EXPECT_GT(mesh::triangle_count(blocks.model), mesh::triangle_count(file)) << "split for the lens";
}

TEST(Scenario, UnknownNameListsTheKnownOnes) {
  try {
    make_scenario("moon-walk", kModels);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown scenario \"moon-walk\", expected one of: lab-walk, bobbin-handheld"));
  }
}

TEST(Scenario, MissingModelFolderNamesTheFile) {
  try {
    make_scenario("lab-walk", "/nonexistent/models");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/models/lab.glb"));
  }
}

}  // namespace
}  // namespace vkloco::sensor
