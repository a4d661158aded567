#include "vkloco/files/files.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <fstream>
#include <iterator>
#include <optional>

#include "vkloco/error.hpp"

namespace vkloco::files {

// Process id and a counter: two writers (processes or threads) never share a temporary.
std::filesystem::path temporary_path_beside(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.parent_path() / ("." + path.filename().string() + ".tmp" +
                               std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

namespace {

// The process id in a name temporary_path_beside() gave `path`, if it is one.
std::optional<pid_t> writer_of_temporary(const std::string& name, const std::filesystem::path& path) {
  const std::string prefix = "." + path.filename().string() + ".tmp";
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size();
  pid_t pid = 0;
  const auto [end, error] = std::from_chars(first, last, pid);
  if (error != std::errc() || end == first || end == last || *end != '-' || pid <= 0) return std::nullopt;
  return pid;
}

}  // namespace

int remove_stale_temporaries_beside(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  // Best effort, so without exceptions: a folder that cannot be listed keeps its files.
  std::error_code error;
  int removed = 0;
  for (std::filesystem::directory_iterator entry(folder, error), end; !error && entry != end; entry.increment(error)) {
    const std::optional<pid_t> writer = writer_of_temporary(entry->path().filename().string(), path);
    // kill(pid, 0) sends nothing: it only asks whether the process exists.
    if (!writer || ::kill(*writer, 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    removed += std::filesystem::remove(entry->path(), ignored) ? 1 : 0;
  }
  return removed;
}

std::string read_file_bytes(const std::filesystem::path& path, std::string_view what) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw Error(path.string() + ": no such " + std::string(what));
  if (!std::filesystem::is_regular_file(path, error)) {
    throw Error(path.string() + ": cannot read the " + std::string(what) + ", it is not a regular file");
  }
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path.string() + ": cannot open the " + std::string(what) + " for reading");
  std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (stream.bad()) throw Error(path.string() + ": cannot read the " + std::string(what));
  return bytes;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path temporary = temporary_path_beside(path);
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw Error(path.string() + ": cannot create a file in " + path.parent_path().string());
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    stream.flush();
    if (!stream) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw Error(path.string() + ": cannot write the file (disk full?)");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(path.string() + ": cannot replace the file: " + error.message());
  }
}

}  // namespace vkloco::files
