#include "vkloco/files/files.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>

#include "vkloco/error.hpp"

namespace vkloco::files {

// Process id and a counter: two writers (processes or threads) never share a temporary.
std::filesystem::path temporary_path_beside(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.parent_path() / ("." + path.filename().string() + ".tmp" +
                               std::to_string(::getpid()) + "-" + std::to_string(counter++));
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
