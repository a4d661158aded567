#pragma once
// The one place vkloco includes Vulkan (private to engine/gpu). The loader is opened at
// run time, so a machine without one gets a clear error instead of a failed start.
#define VULKAN_HPP_ENABLE_DYNAMIC_LOADER_TOOL 0
#define VULKAN_HPP_NO_SPACESHIP_OPERATOR
#include <vulkan/vulkan_raii.hpp>
