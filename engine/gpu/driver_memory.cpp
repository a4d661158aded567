#include "vkloco/gpu/driver_memory.hpp"

#include <malloc.h>

namespace vkloco::gpu {

void keep_driver_memory_mapped() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace vkloco::gpu
