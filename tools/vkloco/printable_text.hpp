#pragma once
// Error messages quote what they met in a file; from a file of the wrong kind (a PNG given
// as a calibration or a pose) that is binary bytes, which a terminal would print as
// garbage or take for control sequences.

#include <string>
#include <string_view>

namespace vkloco::cli {

// `text` with every byte that is neither printable ASCII, a tab or a newline, nor part of a
// valid UTF-8 character written as \xNN (so non-ASCII file names stay as they are).
std::string printable_text(std::string_view text);

}  // namespace vkloco::cli
