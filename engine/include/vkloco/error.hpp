#pragma once
// The one error type for mistakes a user can make: a bad file, option, calibration or
// device. Its message names the input and what was expected; the command-line tools turn
// it into a line on stderr and a non-zero exit. Programming mistakes are assertions.

#include <stdexcept>
#include <string>

namespace vkloco {

// The one error type of every mistake a user can cause (files, options, calibrations,
// devices): its message names the input and what was expected.
class Error : public std::runtime_error {
 public:
  // `message` names the offending input and the expectation.
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace vkloco
