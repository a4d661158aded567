#include "vkloco/reliability/process_memory.hpp"

#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::reliability {
namespace {

constexpr const char* kStatus = "/proc/self/status";

// "VmRSS:\t  123456 kB" -> 123456.
std::optional<std::uint64_t> kib_field(const std::string& line, const std::string& name) {
  if (line.rfind(name + ":", 0) != 0) return std::nullopt;
  std::istringstream value(line.substr(name.size() + 1));
  std::uint64_t kib = 0;
  std::string unit;
  if (!(value >> kib >> unit) || unit != "kB") throw Error(std::string(kStatus) + ": cannot read " + name + " in '" + line + "'");
  return kib;
}

}  // namespace

ProcessMemory read_process_memory() {
  std::ifstream status(kStatus);
  if (!status) throw Error(std::string(kStatus) + ": cannot be read (resident memory needs Linux's /proc)");
  std::optional<std::uint64_t> rss, hwm;
  for (std::string line; std::getline(status, line);) {
    if (const auto v = kib_field(line, "VmRSS")) rss = v;
    if (const auto v = kib_field(line, "VmHWM")) hwm = v;
  }
  if (!rss || !hwm) throw Error(std::string(kStatus) + ": no VmRSS or VmHWM line");
  return {.rss_kib = *rss, .hwm_kib = *hwm};
}

}  // namespace vkloco::reliability
