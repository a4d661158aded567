#include "vkloco/control/action_feed.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <sstream>

#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

TEST(ActionFeed, HandsOutTheListInOrderWithWalksInTheMap) {
  // The machine's frame turned a quarter turn in the map, 1 m along its x.
  ActionFeed feed({{.kind = ActionKind::walk, .target = {1.0, 0.0, 0.0}}, {.kind = ActionKind::grasp_object}},
                  Pose2{1.0, 0.0, 0.5 * std::numbers::pi});
  const std::optional<Action> walk = feed.next();
  ASSERT_TRUE(walk);
  EXPECT_NEAR(walk->target.x_m, 1.0, 1e-12);
  EXPECT_NEAR(walk->target.y_m, 1.0, 1e-12);
  EXPECT_NEAR(walk->target.yaw_rad, 0.5 * std::numbers::pi, 1e-12);
  EXPECT_EQ(feed.next()->kind, ActionKind::grasp_object);
  EXPECT_FALSE(feed.next());
}

TEST(ActionFeed, ReadsLinesOnlyAsFarAsItMust) {
  std::istringstream lines("WalkRelative\n# a comment\n\nGraspObject\nStraightObject 0.5\nNotAnAction\n");
  ActionFeed feed(lines, "commands.txt", Pose2{});
  EXPECT_EQ(feed.next()->kind, ActionKind::walk_relative);
  // The stance needs the motion two lines on: read ahead, not handed out.
  const std::optional<Action> motion = feed.next_motion();
  ASSERT_TRUE(motion);
  EXPECT_DOUBLE_EQ(motion->distance_m, 0.5);
  EXPECT_EQ(feed.next()->kind, ActionKind::grasp_object);
  feed.put_first({{.kind = ActionKind::release_object}});
  EXPECT_EQ(feed.next()->kind, ActionKind::release_object);
  EXPECT_EQ(feed.next()->kind, ActionKind::straight_object);
  // The bad line is met only now, and named with its number.
  try {
    feed.next();
    FAIL() << "a bad line was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("commands.txt:6"), std::string::npos) << error.what();
  }
}

TEST(ActionFeed, NoMotionAheadIsNone) {
  std::istringstream lines("GraspObject\nReleaseObject\n");
  ActionFeed feed(lines, "stdin", Pose2{});
  EXPECT_FALSE(feed.next_motion());
  EXPECT_EQ(feed.next()->kind, ActionKind::grasp_object);
  EXPECT_EQ(feed.next()->kind, ActionKind::release_object);
  EXPECT_FALSE(feed.next());
}

}  // namespace
}  // namespace vkloco::control
