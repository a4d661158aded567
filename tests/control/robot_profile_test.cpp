#include "vkloco/control/robot_profile.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::filesystem::path kProfiles = std::filesystem::path(VKLOCO_ASSETS_DIR) / "profiles";
const std::filesystem::path kFixtures = std::filesystem::path(VKLOCO_TEST_DATA_DIR) / "control";

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

std::string load_error(const std::filesystem::path& file) {
  try {
    load_robot_profile(file);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(RobotProfile, BothProfilesLoadUnderTheirFileNames) {
  for (const std::string name : {"hrp2kai", "hrp5p"}) {
    EXPECT_EQ(load_robot_profile(kProfiles / (name + ".json")).name, name);
  }
}

TEST(RobotProfile, AnglesAreReadInDegrees) {
  const RobotProfile hrp5p = load_robot_profile(kProfiles / "hrp5p.json");
  // hrp5p.json: step_turn_deg 15, camera_pitch_deg 30, turn_per_grasp_deg 20, object_turn_rate_degps 8.
  EXPECT_NEAR(hrp5p.step_turn_rad, 15.0 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(hrp5p.camera_pitch_rad, 30.0 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(hrp5p.turn_per_grasp_rad, 20.0 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(hrp5p.object_turn_rate_radps, 8.0 * kRadPerDeg, 1e-12);
}

// Paper Sec. VI-D: one StraightObject moves the bobbin 63.8 cm with HRP-5P, 28.4 cm with
// HRP-2KAI; only HRP-2KAI walks to the side before turning; HRP-5P stands further away,
// is twice as powerful, its support foot slips less, and a re-grasp takes it about 4 s.
TEST(RobotProfile, ProfilesDifferAsThePaperReports) {
  const RobotProfile hrp2kai = find_robot_profile("hrp2kai", kProfiles);
  const RobotProfile hrp5p = find_robot_profile("hrp5p", kProfiles);
  EXPECT_DOUBLE_EQ(hrp2kai.push_length_m, 0.284);
  EXPECT_DOUBLE_EQ(hrp5p.push_length_m, 0.638);
  EXPECT_TRUE(hrp2kai.side_step_before_turn);
  EXPECT_GT(hrp2kai.side_step_m, 0.0);
  EXPECT_FALSE(hrp5p.side_step_before_turn);
  EXPECT_GT(hrp5p.stance_distance_m, hrp2kai.stance_distance_m);
  EXPECT_GT(hrp5p.reach_m, hrp2kai.reach_m);
  EXPECT_GT(hrp5p.camera_height_m, hrp2kai.camera_height_m);
  EXPECT_DOUBLE_EQ(hrp5p.arm_force_n, 2.0 * hrp2kai.arm_force_n);
  EXPECT_DOUBLE_EQ(hrp5p.arm_torque_nm, 2.0 * hrp2kai.arm_torque_nm);
  EXPECT_LT(hrp5p.support_slip_per_turn, hrp2kai.support_slip_per_turn);
  EXPECT_NEAR(hrp5p.regrasp_time_s, 4.0, 0.5);
}

// The camera sits a few centimetres under the top of the head (1.71 m and 1.83 m tall)
// and, pitched down, keeps the bobbin's floor contact at the stance inside the Azure
// Kinect's 120 deg wide depth field of view (+-60 deg about the optical axis).
TEST(RobotProfile, HeadCameraSeesTheBobbinAtItsFeet) {
  for (const auto& [name, height_m] : {std::pair{"hrp2kai", 1.71}, std::pair{"hrp5p", 1.83}}) {
    const RobotProfile profile = find_robot_profile(name, kProfiles);
    EXPECT_LT(profile.camera_height_m, height_m) << name;
    EXPECT_GT(profile.camera_height_m, height_m - 0.12) << name;
    const double contact_down_rad =
        std::atan2(profile.camera_height_m, profile.stance_distance_m - profile.camera_forward_m);
    EXPECT_LT(contact_down_rad - profile.camera_pitch_rad, 60.0 * kRadPerDeg) << name;
  }
}

// About 0.2-0.25 m/s with 0.2 m steps of 0.8 s (issue 10, both robots walk alike: paper VI-D).
TEST(RobotProfile, WalkingIsSlowAndShortStepped) {
  for (const std::string name : {"hrp2kai", "hrp5p"}) {
    const RobotProfile profile = find_robot_profile(name, kProfiles);
    EXPECT_GE(profile.walk_speed_mps, 0.2) << name;
    EXPECT_LE(profile.walk_speed_mps, 0.25) << name;
    EXPECT_NEAR(profile.step_length_m, 0.2, 0.03) << name;
    EXPECT_NEAR(profile.step_duration_s, 0.8, 0.1) << name;
  }
}

TEST(RobotProfile, FindTakesAFileToo) {
  EXPECT_EQ(find_robot_profile((kProfiles / "hrp2kai.json").string(), "/nonexistent").name, "hrp2kai");
}

TEST(RobotProfile, FindListsTheKnownNamesForAnUnknownOne) {
  try {
    find_robot_profile("hrp4", kProfiles);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), AllOf(HasSubstr("\"hrp4\""), HasSubstr("hrp2kai, hrp5p")));
  }
}

TEST(RobotProfile, MissingKeyIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "profile_missing_key.json"),
              AllOf(HasSubstr("profile_missing_key.json"), HasSubstr("push_length_m is missing")));
}

TEST(RobotProfile, UnknownKeyIsNamedWithTheKnownOnes) {
  EXPECT_THAT(load_error(kFixtures / "profile_unknown_key.json"),
              AllOf(HasSubstr("profile_unknown_key.json"), HasSubstr("step_turn_rad is not a known key"),
                    HasSubstr("step_turn_deg")));
}

TEST(RobotProfile, WrongTypeIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "profile_wrong_type.json"),
              AllOf(HasSubstr("profile_wrong_type.json"), HasSubstr("side_step_before_turn must be true or false"),
                    HasSubstr("\"no\"")));
}

TEST(RobotProfile, NanIsAnErrorQuotingItsLine) {
  EXPECT_THAT(load_error(kFixtures / "profile_nan.json"),
              AllOf(HasSubstr("profile_nan.json:11"), HasSubstr("\"camera_height_m\": NaN")));
}

TEST(RobotProfile, NegativeLengthIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "profile_negative.json"),
              AllOf(HasSubstr("profile_negative.json"), HasSubstr("reach_m must be > 0"), HasSubstr("-0.75")));
}

TEST(RobotProfile, PushLongerThanTwiceTheReachIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "profile_push_too_long.json"),
              AllOf(HasSubstr("push_length_m must be <= 2 * reach_m (1.5), got 1.6")));
}

TEST(RobotProfile, SideStepLengthWithoutSideStepIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "profile_side_step_without_turn.json"),
              AllOf(HasSubstr("side_step_m must be in [0, 0]"), HasSubstr("got 0.3")));
}

TEST(RobotProfile, WalkFasterThanItsStepsIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "profile_walks_faster_than_steps.json"),
              HasSubstr("walk_speed_mps must be <= step_length_m / step_duration_s (0.275 m/s)"));
}

TEST(RobotProfile, KeyGivenTwiceIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "profile_duplicate_key.json"), HasSubstr("\"reach_m\" appears twice"));
}

}  // namespace
}  // namespace vkloco::control
