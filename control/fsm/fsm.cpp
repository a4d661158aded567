#include "vkloco/control/fsm.hpp"

#include <cassert>
#include <stdexcept>

#include "fsm/state_config.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control {

using fsm_config::ConfigError;
using fsm_config::joined;
using fsm_config::quoted;

State::State(std::string name, nlohmann::json config) : name_(std::move(name)), config_(std::move(config)) {}

void State::start(Tick&) {}

void State::teardown(Tick&) {}

std::string State::inner_path() const { return {}; }

void State::enter(Tick& tick) {
  output_.clear();
  start(tick);
}

StateFactory::StateFactory() {
  add("Meta", [](const std::string& name, const nlohmann::json& config, const StateFactory& factory) {
    return std::make_unique<MetaState>(name, config, factory);
  });
  add("Parallel", [](const std::string& name, const nlohmann::json& config, const StateFactory& factory) {
    return std::make_unique<ParallelState>(name, config, factory);
  });
}

void StateFactory::add(std::string type, Creator creator) {
  const std::string name = type;
  if (!creators_.emplace(std::move(type), std::move(creator)).second)
    throw std::logic_error("StateFactory: the state type \"" + name + "\" is registered twice");
}

std::vector<std::string> StateFactory::types() const {
  std::vector<std::string> names;
  for (const auto& [type, creator] : creators_) names.push_back(type);
  return names;
}

std::unique_ptr<State> StateFactory::create(const std::string& type, const std::string& name,
                                            const nlohmann::json& config) const {
  const auto found = creators_.find(type);
  if (found == creators_.end())
    throw Error("unknown state type \"" + type + "\" for state \"" + name + "\"; expected one of " + joined(types()));
  return found->second(name, config, *this);
}

Fsm::Fsm(const nlohmann::json& config, const StateFactory& factory, std::string json_path) {
  const std::string& path = json_path;
  if (!config.is_object())
    throw ConfigError(path, "expected an object with \"initial\", \"states\" and \"transitions\", got " +
                                quoted(config));
  for (const auto& [key, value] : config.items()) {
    if (key != "initial" && key != "states" && key != "transitions")
      throw ConfigError(path + "." + key, "unknown key; expected \"initial\", \"states\" or \"transitions\"");
  }
  const auto states = config.find("states");
  if (states == config.end()) throw ConfigError(path + ".states", "missing; expected an object of named states");
  read_states(*states, factory, path + ".states");

  const auto initial = config.find("initial");
  if (initial == config.end())
    throw ConfigError(path + ".initial", "missing; expected the name of the first state, one of " +
                                             joined(state_names()));
  initial_ = &state_named(*initial, path + ".initial");
  current_ = initial_;

  const auto transitions = config.find("transitions");
  if (transitions != config.end()) read_transitions(*transitions, path + ".transitions");
}

std::vector<std::string> Fsm::state_names() const {
  std::vector<std::string> names;
  for (const auto& [name, state] : states_) names.push_back(name);
  return names;
}

void Fsm::read_states(const nlohmann::json& states, const StateFactory& factory, const std::string& path) {
  if (!states.is_object() || states.empty())
    throw ConfigError(path, "expected an object of named states, each {\"base\": TYPE, ...}, got " +
                                quoted(states));
  for (const auto& [name, spec] : states.items())
    states_.emplace(name, fsm_config::create_state(factory, name, spec, {"base"}, path + "." + name));
}

State& Fsm::state_named(const nlohmann::json& name, const std::string& path) const {
  const auto found = name.is_string() ? states_.find(name.get<std::string>()) : states_.end();
  if (found == states_.end())
    throw ConfigError(path, quoted(name) + " is not a state; expected one of " + joined(state_names()));
  return *found->second;
}

void Fsm::read_transitions(const nlohmann::json& transitions, const std::string& path) {
  if (!transitions.is_array())
    throw ConfigError(path, "expected an array of [from, output, to] triples, got " + quoted(transitions));
  std::map<TransitionKey, std::size_t> first_index;
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const nlohmann::json& transition = transitions[i];
    const std::string at = path + "[" + std::to_string(i) + "]";
    if (!transition.is_array() || transition.size() != 3 || !transition[1].is_string() ||
        transition[1].get_ref<const std::string&>().empty())
      throw ConfigError(at, "expected [from state, output, to state] with a non-empty output, got " +
                                quoted(transition));
    State& from = state_named(transition[0], at + "[0]");
    State& to = state_named(transition[2], at + "[2]");
    TransitionKey key{from.name(), transition[1].get<std::string>()};
    const auto [earlier, inserted] = first_index.emplace(key, i);
    if (!inserted)
      throw ConfigError(at, "a second transition from \"" + key.from + "\" on output \"" + key.output +
                                "\" (the first is at index " + std::to_string(earlier->second) + ")");
    transitions_.emplace(std::move(key), &to);
  }
}

void Fsm::run(Tick& tick) {
  if (finished_) return;
  if (!current_active_) {
    if (next_ != nullptr) current_ = std::exchange(next_, nullptr);
    current_->enter(tick);
    current_active_ = true;
  }
  if (!current_->run(tick)) return;
  current_->teardown(tick);
  current_active_ = false;
  const std::string& output = current_->output();
  assert(!output.empty() && "a state's run() returned true without setting its output");
  const auto transition = transitions_.find(TransitionKey{current_->name(), output});
  if (transition == transitions_.end()) {
    finished_ = true;
    output_ = output;
    return;
  }
  next_ = transition->second;
}

void Fsm::restart() {
  assert(!current_active_ && "an FSM restarts only between its states' lives");
  current_ = initial_;
  next_ = nullptr;
  finished_ = false;
  output_.clear();
}

std::string Fsm::current_state() const {
  const std::string inner = current_->inner_path();
  return inner.empty() ? current_->name() : current_->name() + "/" + inner;
}

void Fsm::add_state_column(TickLog& log) const {
  log.add_text("state", [this] { return current_state(); });
}

}  // namespace vkloco::control
