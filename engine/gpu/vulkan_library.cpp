#include "vulkan_library.hpp"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <vector>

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

void keep_libraries_for_leak_reports() {
#if defined(__SANITIZE_ADDRESS__)
  // Names first, dlopen after: dl_iterate_phdr holds the dynamic linker's lock.
  std::vector<std::string> names;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0') {
          static_cast<std::vector<std::string>*>(out)->emplace_back(info->dlpi_name);
        }
        return 0;
      },
      &names);
  // A reference never released: the library stays mapped after the loader's dlclose.
  for (const std::string& name : names) dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

}  // namespace vkloco::gpu
