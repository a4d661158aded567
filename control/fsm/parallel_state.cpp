#include <set>

#include "fsm/state_config.hpp"
#include "vkloco/control/fsm.hpp"

namespace vkloco::control {

using fsm_config::ConfigError;
using fsm_config::quoted;

ParallelState::ParallelState(const std::string& name, const nlohmann::json& config, const StateFactory& factory)
    : State(name, config) {
  for (const auto& [key, value] : config.items()) {
    if (key != "states") throw ConfigError("." + key, "unknown key; a Parallel state has only \"states\"");
  }
  const auto states = config.find("states");
  if (states == config.end() || !states->is_array() || states->empty())
    throw ConfigError(".states", "expected a non-empty array of states, each {\"name\": NAME, \"base\": TYPE, ...}");
  std::set<std::string> names;
  for (std::size_t i = 0; i < states->size(); ++i) {
    const nlohmann::json& spec = (*states)[i];
    const std::string at = ".states[" + std::to_string(i) + "]";
    const auto member_name = spec.is_object() ? spec.find("name") : spec.end();
    if (!spec.is_object() || member_name == spec.end() || !member_name->is_string() ||
        member_name->get_ref<const std::string&>().empty())
      throw ConfigError(at + ".name", "expected the state's name, a non-empty string");
    const std::string& state_name = member_name->get_ref<const std::string&>();
    if (!names.insert(state_name).second)
      throw ConfigError(at + ".name", quoted(*member_name) + " names two states of this Parallel state");
    members_.push_back({fsm_config::create_state(factory, state_name, spec, {"base", "name"}, at), false});
  }
}

void ParallelState::start(Tick& tick) {
  for (Member& member : members_) {
    member.state->enter(tick);
    member.done = false;
  }
}

bool ParallelState::run(Tick& tick) {
  bool all_done = true;
  for (Member& member : members_) {
    if (!member.done) member.done = member.state->run(tick);
    all_done = all_done && member.done;
  }
  if (all_done) set_output(members_.back().state->output());
  return all_done;
}

void ParallelState::teardown(Tick& tick) {
  for (Member& member : members_) member.state->teardown(tick);
}

std::string ParallelState::inner_path() const {
  std::string path = "[";
  for (const Member& member : members_) {
    if (path.size() > 1) path += ", ";
    const std::string inner = member.state->inner_path();
    path += inner.empty() ? member.state->name() : member.state->name() + "/" + inner;
  }
  return path + "]";
}

}  // namespace vkloco::control
