#pragma once
// What every fuzz target shares: the input as a file for readers that take a path, and the
// contract each target checks (fuzz/README.md): the reader returns a value that passes the
// target's invariants or throws vkloco::Error; anything else is a finding and aborts, so
// that libFuzzer (and the replay test) reports it with the input.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <typeinfo>

#include "vkloco/error.hpp"

namespace vkloco::fuzz {

// A folder of this process's own (under the system's temporary folder), made on first use
// and removed at exit: readers that take a path read the input from a file in it.
const std::filesystem::path& scratch_folder();

// Writes the input to `name` in scratch_folder(), replacing the previous input, and returns
// its path. One file per name per process, so that a run of millions of inputs makes no
// litter and no new inode per input.
std::filesystem::path write_input(std::string_view name, const std::uint8_t* data, std::size_t size);

// Reports a broken invariant of a value a reader returned, with the target's words, and
// aborts: a reader that accepts an input must return something its users can trust.
[[noreturn]] void fail(std::string_view what);

inline void require(bool condition, std::string_view what) {
  if (!condition) fail(what);
}

// With VKLOCO_FUZZ_VERBOSE set, says whether the reader accepted the input or why it
// refused it: what a seed or a regression exercises, for whoever adds one.
void report(const char* refusal);

// Runs `read_and_check`: a vkloco::Error is the reader refusing the input, which is
// fine; any other exception escaping a reader is a finding.
template <typename Function>
void returns_or_throws_error(Function&& read_and_check) {
  try {
    read_and_check();
    report(nullptr);
  } catch (const vkloco::Error& refusal) {
    report(refusal.what());
  } catch (const std::exception& other) {
    fail(std::string("an exception other than vkloco::Error escaped the reader: ") +
         typeid(other).name() + ": " + other.what());
  }
}

}  // namespace vkloco::fuzz
