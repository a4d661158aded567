#include "vkloco/control/action_feed.hpp"

#include <algorithm>

namespace vkloco::control {

ActionFeed::ActionFeed(std::vector<Action> actions, const Pose2& map_machine) : map_machine_(map_machine) {
  for (const Action& action : actions) pending_.push_back(in_map(action));
}

ActionFeed::ActionFeed(std::istream& lines, std::string name, const Pose2& map_machine)
    : lines_(&lines), name_(std::move(name)), map_machine_(map_machine) {}

Action ActionFeed::in_map(Action action) const {
  if (action.kind == ActionKind::walk) action.target = compose(map_machine_, action.target);
  return action;
}

bool ActionFeed::read_one() {
  if (lines_ == nullptr) return false;
  std::string line;
  while (std::getline(*lines_, line)) {
    ++line_number_;
    if (const std::optional<Action> action = parse_action_line(line, name_ + ":" + std::to_string(line_number_))) {
      pending_.push_back(in_map(*action));
      return true;
    }
  }
  lines_ = nullptr;
  return false;
}

std::optional<Action> ActionFeed::next() {
  if (pending_.empty() && !read_one()) return std::nullopt;
  const Action action = pending_.front();
  pending_.pop_front();
  return action;
}

std::optional<Action> ActionFeed::next_motion() {
  const auto is_motion = [](const Action& a) {
    return a.kind == ActionKind::straight_object || a.kind == ActionKind::turn_object;
  };
  auto found = std::find_if(pending_.begin(), pending_.end(), is_motion);
  while (found == pending_.end() && read_one()) {
    found = is_motion(pending_.back()) ? std::prev(pending_.end()) : pending_.end();
  }
  if (found == pending_.end()) return std::nullopt;
  return *found;
}

void ActionFeed::put_first(const std::vector<Action>& actions) {
  pending_.insert(pending_.begin(), actions.begin(), actions.end());
}

}  // namespace vkloco::control
