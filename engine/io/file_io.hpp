#pragma once
// Whole-file reads and atomic writes for the sequence folder, with errors naming the file.

#include <filesystem>
#include <string>
#include <string_view>

namespace vkloco::io {

// The whole file; vkloco::Error naming it when it is missing or cannot be read.
std::string read_file_bytes(const std::filesystem::path& path);

// Writes `bytes` to a temporary file beside `path`, then renames it over `path`, so that
// a crash or a concurrent reader never sees a partly written file.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace vkloco::io
