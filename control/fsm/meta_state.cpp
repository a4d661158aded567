#include "vkloco/control/fsm.hpp"

namespace vkloco::control {

// The inner FSM's path is relative (""): its errors reach the user below this state's
// path, which create_state adds.
MetaState::MetaState(const std::string& name, const nlohmann::json& config, const StateFactory& factory)
    : State(name, config), fsm_(config, factory, "") {}

void MetaState::start(Tick&) { fsm_.restart(); }

bool MetaState::run(Tick& tick) {
  fsm_.run(tick);
  if (!fsm_.finished()) return false;
  set_output(fsm_.output());
  return true;
}

std::string MetaState::inner_path() const { return fsm_.current_state(); }

}  // namespace vkloco::control
