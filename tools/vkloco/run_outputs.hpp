#pragma once
// The files a command writes into its output folder, removed again when the command fails
// before it is done (issue 12, item 3): a run that stops on a bad frame leaves no partial
// output beside a previous run's, only its error. Each file is itself written atomically
// (engine/files); this makes the run's set of files all or nothing.

#include <filesystem>
#include <utility>
#include <vector>

namespace vkloco::cli {

class RunOutputs {
 public:
  RunOutputs() = default;
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;
  ~RunOutputs() {
    if (done_) return;
    for (const std::filesystem::path& file : files_) {
      std::error_code ignored;
      std::filesystem::remove(file, ignored);
    }
  }

  // Records `file`, which the run has just written.
  void add(std::filesystem::path file) { files_.push_back(std::move(file)); }
  // The run is complete: its files stay.
  void keep() { done_ = true; }

 private:
  std::vector<std::filesystem::path> files_;
  bool done_ = false;
};

}  // namespace vkloco::cli
