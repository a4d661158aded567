#pragma once
// The operator's actions of an interactive mission (paper III-B: the task templates
// programmed one by one), handed out one at a time: from the mission file's list, or read a
// line at a time from a command file or the standard input as the robot gets to them, so an
// operator at a terminal types the next action when the last is done.

#include <deque>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/control/mission.hpp"
#include "vkloco/control/pose2.hpp"

namespace vkloco::control {

// Hands out an interactive mission's actions one at a time, in the map's frame.
class ActionFeed {
 public:
  // The mission file's actions. `map_machine`: the machine's floor frame in the map; a
  // Walk's target (given in the machine's frame) is handed out in the map's.
  ActionFeed(std::vector<Action> actions, const Pose2& map_machine);
  // The actions on the lines of `lines` (which must outlive the feed), read when needed;
  // `name` ("commands.txt", "stdin") names a bad line in vkloco::Error with its number.
  ActionFeed(std::istream& lines, std::string name, const Pose2& map_machine);

  // The next action, std::nullopt when there is none left (the end of the list or of the
  // lines). Throws vkloco::Error for a line that does not parse.
  std::optional<Action> next();
  // The first StraightObject or TurnObject among those not yet handed out, without handing
  // it out (WalkRelative's stance depends on it): reads lines ahead as far as it must.
  std::optional<Action> next_motion();
  // Hands these out before anything else, in this order (the rest of an interrupted motion
  // and the actions it needs first).
  void put_first(const std::vector<Action>& actions);

 private:
  // Reads one more action into pending_; false at the end of the lines.
  bool read_one();
  Action in_map(Action action) const;

  std::deque<Action> pending_;
  std::istream* lines_ = nullptr;
  std::string name_;
  int line_number_ = 0;
  Pose2 map_machine_;
};

}  // namespace vkloco::control
