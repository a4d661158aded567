#pragma once
// Maps in one SQLite file (DESIGN.md, "Data formats"): keyframes with poses, features and
// descriptors, map points, links and metadata, with a format version. A save is one
// transaction on a new file that then replaces the old one by a rename, so that a save
// interrupted at any point leaves the previous map readable.

#include <filesystem>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// The format version this build writes; it reads this and every older version.
inline constexpr int kMapFormatVersion = 1;

// Writes `map` to `path`, replacing the file there, if any, atomically. Throws
// vkloco::Error naming the file when it cannot be written.
void save_map(const Map& map, const std::filesystem::path& path);

// Reads a map saved by save_map(). Throws vkloco::Error naming the file and the problem
// when it is missing, not an SQLite file, not a vkloco map, of a newer format version, or
// corrupted (a failed integrity check, a feature naming a missing point, ...).
Map load_map(const std::filesystem::path& path);

}  // namespace vkloco::slam
