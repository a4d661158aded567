#pragma once
// Progress of a long command on stderr: a bar that redraws itself on a terminal, one line
// per tenth of the run otherwise (logs, CI).

#include <unistd.h>

#include <cstdio>
#include <string>

namespace vkloco::cli {

class Progress {
 public:
  Progress(std::string label, int total)
      : label_(std::move(label)), total_(total), terminal_(::isatty(STDERR_FILENO) == 1) {}

  void frame_done(int done, double seconds) const {
    const double fps = seconds > 0.0 ? done / seconds : 0.0;
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = total_ > 0 ? done * kWidth / total_ : kWidth;
      std::fprintf(stderr, "\r%s [%s%s] %d/%d frames, %.1f fps", label_.c_str(),
                   std::string(std::size_t(filled), '#').c_str(),
                   std::string(std::size_t(kWidth - filled), '.').c_str(), done, total_, fps);
      if (done == total_) std::fprintf(stderr, "\n");
    } else if (done == total_ || (total_ > 0 && done * 10 / total_ != (done - 1) * 10 / total_)) {
      std::fprintf(stderr, "%s: %d/%d frames, %.1f fps\n", label_.c_str(), done, total_, fps);
    }
  }

 private:
  std::string label_;
  int total_;
  bool terminal_;
};

}  // namespace vkloco::cli
