#include "fsm/state_config.hpp"

#include <utility>

namespace vkloco::control::fsm_config {

ConfigError::ConfigError(std::string path, std::string expectation)
    : Error(path + ": " + expectation), path_(std::move(path)), expectation_(std::move(expectation)) {}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

std::string quoted(const nlohmann::json& value) { return value.dump(); }

namespace {

const std::string& base_type(const StateFactory& factory, const nlohmann::json& spec, const std::string& path) {
  if (!spec.is_object())
    throw ConfigError(path, "expected an object with the state's \"base\" type and its parameters, got " +
                                quoted(spec));
  const auto base = spec.find("base");
  if (base == spec.end())
    throw ConfigError(path + ".base", "missing; expected one of the state types " + joined(factory.types()));
  if (!base->is_string() || !factory.has(base->get_ref<const std::string&>()))
    throw ConfigError(path + ".base", "unknown state type " + quoted(*base) + "; expected one of " +
                                          joined(factory.types()));
  return base->get_ref<const std::string&>();
}

}  // namespace

std::unique_ptr<State> create_state(const StateFactory& factory, const std::string& name,
                                    const nlohmann::json& spec, const std::vector<std::string>& own_keys,
                                    const std::string& path) {
  const std::string& type = base_type(factory, spec, path);
  nlohmann::json parameters = spec;
  for (const std::string& key : own_keys) parameters.erase(key);
  try {
    return factory.create(type, name, parameters);
  } catch (const ConfigError& error) {
    // A nested FSM's error: its path continues this one.
    throw ConfigError(path + error.path(), error.expectation());
  } catch (const Error& error) {
    throw ConfigError(path, error.what());
  } catch (const nlohmann::json::exception& error) {
    // A state that reads its parameters with at() or get<>() and finds them missing or of
    // the wrong type.
    throw ConfigError(path, error.what());
  }
}

}  // namespace vkloco::control::fsm_config
