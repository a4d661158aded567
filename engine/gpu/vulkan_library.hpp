#pragma once
// Owns the dlopen()ed Vulkan loader.

#include <string>

#include "vulkan.hpp"

namespace vkloco::gpu {

class VulkanLibrary {
 public:
  // Opens VKLOCO_VULKAN_LIBRARY if set, else libvulkan.so.1; throws vkloco::Error
  // naming the library when it cannot be opened.
  static VulkanLibrary open();

  VulkanLibrary(VulkanLibrary&& other) noexcept;
  VulkanLibrary& operator=(VulkanLibrary&&) = delete;
  VulkanLibrary(const VulkanLibrary&) = delete;
  ~VulkanLibrary();

  PFN_vkGetInstanceProcAddr get_instance_proc_addr() const { return get_proc_; }

 private:
  VulkanLibrary(void* handle, PFN_vkGetInstanceProcAddr get_proc)
      : handle_(handle), get_proc_(get_proc) {}
  void* handle_ = nullptr;
  PFN_vkGetInstanceProcAddr get_proc_ = nullptr;
};

// In builds with AddressSanitizer: keeps every shared library loaded now (with a device
// made: the Vulkan driver and layers, which the loader unloads with the instance) mapped
// until exit, so that LeakSanitizer's reports at exit name their libraries and
// tools/reliability/lsan.supp can tell their leaks from vkloco's (an unloaded library's
// frames are "<unknown module>", which no suppression matches). Elsewhere it does nothing.
void keep_libraries_for_leak_reports();

}  // namespace vkloco::gpu
