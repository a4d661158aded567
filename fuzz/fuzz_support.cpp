#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

namespace vkloco::fuzz {
namespace {

namespace fs = std::filesystem;

// Owns the scratch folder; its destructor runs at exit (libFuzzer's -max_total_time and
// -runs end with exit(), as does the replay main).
class ScratchFolder {
 public:
  ScratchFolder() {
    path_ = fs::temp_directory_path() / ("vkloco-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

const fs::path& scratch_folder() {
  static const ScratchFolder folder;
  return folder.path();
}

fs::path write_input(std::string_view name, const std::uint8_t* data, std::size_t size) {
  fs::path path = scratch_folder() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  // The harness, not the reader, failed: say so rather than fuzz an empty file.
  if (!out) fail("cannot write the input to " + path.string());
  return path;
}

void report(const char* refusal) {
  static const bool verbose = std::getenv("VKLOCO_FUZZ_VERBOSE") != nullptr;
  if (!verbose) return;
  std::fprintf(stderr, "  %s%s\n", refusal ? "refused: " : "accepted", refusal ? refusal : "");
}

void fail(std::string_view what) {
  std::fprintf(stderr, "vkloco fuzz finding: %.*s\n", static_cast<int>(what.size()), what.data());
  std::fflush(stderr);
  std::abort();
}

}  // namespace vkloco::fuzz
