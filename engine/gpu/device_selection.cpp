#include "vkloco/gpu/device_selection.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <optional>

#include "vkloco/error.hpp"

namespace vkloco::gpu {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string device_list(std::span<const DeviceInfo> devices) {
  if (devices.empty()) return " (none)";
  std::string out;
  for (const DeviceInfo& d : devices) {
    out += "\n  " + std::to_string(d.index) + ": " + d.name + " (" + std::string(to_string(d.type)) + ")";
    if (!d.unsupported_reason.empty()) out += " unusable: " + d.unsupported_reason;
  }
  return out;
}

std::size_t require_usable(std::span<const DeviceInfo> devices, std::size_t i,
                           std::string_view selector) {
  if (!devices[i].unsupported_reason.empty()) {
    throw Error("device '" + std::string(selector) + "' selects " + devices[i].name +
                ", which vkloco cannot use: " + devices[i].unsupported_reason);
  }
  return i;
}

}  // namespace

std::string_view to_string(DeviceType type) {
  switch (type) {
    case DeviceType::discrete: return "discrete GPU";
    case DeviceType::integrated: return "integrated GPU";
    case DeviceType::virtual_gpu: return "virtual GPU";
    case DeviceType::cpu: return "CPU";
    case DeviceType::other: return "other";
  }
  return "other";
}

std::string api_version_string(std::uint32_t v) {
  return std::to_string(v >> 22 & 0x7Fu) + "." + std::to_string(v >> 12 & 0x3FFu) + "." +
         std::to_string(v & 0xFFFu);
}

std::size_t choose_device(std::span<const DeviceInfo> devices, std::string_view selector) {
  if (devices.empty()) {
    throw Error("no Vulkan device found; install a driver (Debian: mesa-vulkan-drivers "
                "provides the lavapipe CPU device) or check VK_ICD_FILENAMES");
  }
  if (selector.empty()) {
    constexpr std::array preference{DeviceType::discrete, DeviceType::integrated,
                                    DeviceType::virtual_gpu, DeviceType::cpu, DeviceType::other};
    for (DeviceType type : preference) {
      for (std::size_t i = 0; i < devices.size(); ++i) {
        if (devices[i].type == type && devices[i].unsupported_reason.empty()) return i;
      }
    }
    throw Error("none of the Vulkan devices can run vkloco:" + device_list(devices));
  }
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(selector.data(), selector.data() + selector.size(), index);
  if (ec == std::errc() && end == selector.data() + selector.size()) {
    for (std::size_t i = 0; i < devices.size(); ++i) {
      if (devices[i].index == index) return require_usable(devices, i, selector);
    }
    throw Error("device index " + std::string(selector) + " does not exist; devices:" +
                device_list(devices));
  }
  const std::string wanted = lower(selector);
  std::optional<std::size_t> first_match;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (lower(devices[i].name).find(wanted) == std::string::npos) continue;
    if (devices[i].unsupported_reason.empty()) return i;
    if (!first_match) first_match = i;
  }
  if (first_match) return require_usable(devices, *first_match, selector);
  throw Error("no Vulkan device name contains '" + std::string(selector) + "'; devices:" +
              device_list(devices));
}

}  // namespace vkloco::gpu
