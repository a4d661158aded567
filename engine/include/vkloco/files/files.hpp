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

// A new name beside `path` for the temporary that replaces it: hidden (a leading dot) and
// unique per process and call, so that two writers never share one and a listing of the
// folder passes it by. Writers that build their file in place (the SQLite map) use it.
std::filesystem::path temporary_path_beside(const std::filesystem::path& path);

// Removes the temporaries beside `path` (temporary_path_beside's names) whose writer no
// longer runs: what a writer killed before its rename left. Returns how many it removed.
// A writer in another process id namespace sharing the folder would look dead: its save
// would then fail at the rename, and the file at `path` would stay as it was.
int remove_stale_temporaries_beside(const std::filesystem::path& path);

}  // namespace vkloco::files
