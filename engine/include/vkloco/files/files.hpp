#pragma once
// Whole-file reads and atomic writes, with errors that name the file: what every reader
// and writer of user files (calibrations, models, sequences, tracker output) builds on.

#include <filesystem>
#include <string>
#include <string_view>

namespace vkloco::files {

// The whole file; vkloco::Error "<path>: no such <what>" (or why it cannot be read).
std::string read_file_bytes(const std::filesystem::path& path, std::string_view what = "file");

// Writes `bytes` to a temporary file beside `path`, then renames it over `path`, so that
// a crash or a concurrent reader never sees a partly written file and an existing file is
// only replaced by a complete one.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace vkloco::files
