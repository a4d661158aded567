#pragma once
// Whole-file reads and atomic writes, with errors that name the file.

#include <filesystem>
#include <string>
#include <string_view>

namespace vkloco::mesh {

// The whole file, or vkloco::Error naming it when it is missing or cannot be read.
std::string read_file_bytes(const std::filesystem::path& path);

// Writes the bytes to a temporary file beside `path` and renames it over `path`, so that a
// crash or a concurrent reader never sees a partly written file.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace vkloco::mesh
