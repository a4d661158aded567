#pragma once
// Process-wide malloc tuning for Mesa's lavapipe: llvmpipe frees and re-maps its per-frame
// raster memory unless glibc's mmap and trim thresholds are raised, and rendering is then
// 3-4x slower and not repeatable (reference/lavapipe.md, pitfall 1). Programs call it first
// thing in main(); it is harmless for other drivers.

namespace vkloco::gpu {

// Raises glibc's mmap and trim thresholds for the whole process (see above); call it
// first thing in main().
void keep_driver_memory_mapped();

}  // namespace vkloco::gpu
