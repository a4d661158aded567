#pragma once
// The message of the vkloco::Error a piece of code throws, for tests of error messages.

#include <string>

#include "vkloco/error.hpp"

namespace vkloco::test {

// The message of the vkloco::Error that `body` throws, or "no error".
template <class Body>
std::string error_of(const Body& body) {
  try {
    body();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace vkloco::test
