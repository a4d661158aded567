#pragma once
// This process's resident memory, as the kernel reports it in /proc/self/status.

#include <cstdint>

namespace vkloco::reliability {

struct ProcessMemory {
  std::uint64_t rss_kib = 0;  // VmRSS: resident now
  std::uint64_t hwm_kib = 0;  // VmHWM: the most ever resident
};

// vkloco::Error when /proc/self/status cannot be read or lacks VmRSS or VmHWM (not Linux).
ProcessMemory read_process_memory();

}  // namespace vkloco::reliability
