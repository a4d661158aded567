#pragma once
// How the FSM and its nested states read configuration (private to control/fsm): errors
// carry their path in the JSON apart from the expectation, so that a nested FSM's error
// reaches the user with its full path ("fsm.states.Mission.states.Push.base").

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vkloco/control/fsm.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control::fsm_config {

class ConfigError : public Error {
 public:
  ConfigError(std::string path, std::string expectation);
  const std::string& path() const { return path_; }
  const std::string& expectation() const { return expectation_; }

 private:
  std::string path_;
  std::string expectation_;
};

// `spec`'s state, made by the factory from spec's "base" and spec without the keys in
// `own_keys` ("base", and "name" in a Parallel's list). Every error, the state's own
// included, becomes a ConfigError below `path`.
std::unique_ptr<State> create_state(const StateFactory& factory, const std::string& name,
                                    const nlohmann::json& spec, const std::vector<std::string>& own_keys,
                                    const std::string& path);

// "A, B, C".
std::string joined(const std::vector<std::string>& names);
// A JSON value as the user wrote it, for messages.
std::string quoted(const nlohmann::json& value);

}  // namespace vkloco::control::fsm_config
