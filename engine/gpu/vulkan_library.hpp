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

}  // namespace vkloco::gpu
