#include "file_io.hpp"

#include <fstream>
#include <iterator>

#include <unistd.h>

#include "vkloco/error.hpp"

namespace vkloco::mesh {

std::string read_file_bytes(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw Error(path.string() + ": no such model file");
  }
  if (!std::filesystem::is_regular_file(path, error)) {
    throw Error(path.string() + ": cannot read the model, it is not a regular file");
  }
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path.string() + ": cannot open the model file for reading");
  std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (stream.bad()) throw Error(path.string() + ": cannot read the model file");
  return bytes;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  // The process id keeps two writers of the same file from sharing a temporary.
  std::filesystem::path temporary = path;
  temporary += ".tmp" + std::to_string(::getpid());
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw Error(path.string() + ": cannot create " + temporary.string());
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    stream.flush();
    if (!stream) {
      std::filesystem::remove(temporary);
      throw Error(path.string() + ": cannot write " + temporary.string());
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary);
    throw Error(path.string() + ": cannot replace the file: " + error.message());
  }
}

}  // namespace vkloco::mesh
