#include "vulkan_library.hpp"

#include <dlfcn.h>

#include <cstdlib>

#include "vkloco/error.hpp"

namespace vkloco::gpu {

VulkanLibrary VulkanLibrary::open() {
  const char* env = std::getenv("VKLOCO_VULKAN_LIBRARY");
  const std::string name = (env != nullptr && *env != '\0') ? env : "libvulkan.so.1";
  void* handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw Error("no Vulkan loader: cannot open " + name + " (" + (why ? why : "unknown") +
                "); install the Debian package libvulkan1 and a driver such as "
                "mesa-vulkan-drivers");
  }
  auto get_proc = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(handle, "vkGetInstanceProcAddr"));
  if (get_proc == nullptr) {
    dlclose(handle);
    throw Error("no Vulkan loader: " + name + " has no vkGetInstanceProcAddr");
  }
  return VulkanLibrary(handle, get_proc);
}

VulkanLibrary::VulkanLibrary(VulkanLibrary&& other) noexcept
    : handle_(other.handle_), get_proc_(other.get_proc_) {
  other.handle_ = nullptr;
  other.get_proc_ = nullptr;
}

VulkanLibrary::~VulkanLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

}  // namespace vkloco::gpu
