#include <nlohmann/json.hpp>

#include <cstdio>

#include "commands.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/context.hpp"

namespace vkloco::cli {
namespace {

std::string heaps_text(const gpu::DeviceInfo& d) {
  std::string out;
  for (const gpu::MemoryHeap& h : d.heaps) {
    if (!out.empty()) out += ", ";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f GiB%s", double(h.size_bytes) / double(1ull << 30),
                  h.device_local ? " device-local" : "");
    out += buf;
  }
  return out;
}

nlohmann::json to_json(const gpu::DeviceInfo& d) {
  nlohmann::json heaps = nlohmann::json::array();
  for (const gpu::MemoryHeap& h : d.heaps) {
    heaps.push_back({{"size_bytes", h.size_bytes}, {"device_local", h.device_local}});
  }
  return {{"index", d.index},
          {"name", d.name},
          {"type", gpu::to_string(d.type)},
          {"driver", d.driver_name},
          {"driver_info", d.driver_info},
          {"api_version", gpu::api_version_string(d.api_version)},
          {"subgroup_size", d.subgroup_size},
          {"subgroup_size_range", {d.min_subgroup_size, d.max_subgroup_size}},
          {"pinned_subgroup_size", d.pinned_subgroup_size},
          {"memory_heaps", heaps},
          {"usable", d.unsupported_reason.empty()},
          {"unusable_reason", d.unsupported_reason}};
}

int print_devices(const GlobalOptions& global) {
  const std::vector<gpu::DeviceInfo> devices = gpu::list_devices();
  if (global.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& d : devices) out.push_back(to_json(d));
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::size_t chosen = devices.size();
  try {
    chosen = gpu::choose_device(devices, global.device);
  } catch (const Error&) {
    // Listing devices must work even when none is usable or the selector is wrong.
  }
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const gpu::DeviceInfo& d = devices[i];
    std::printf("%s %u: %s\n", i == chosen ? "*" : " ", d.index, d.name.c_str());
    std::printf("     type %s, driver %s (%s), Vulkan %s, subgroup size %u (%u-%u, pinned %u)\n",
                std::string(gpu::to_string(d.type)).c_str(), d.driver_name.c_str(),
                d.driver_info.c_str(), gpu::api_version_string(d.api_version).c_str(),
                d.subgroup_size, d.min_subgroup_size, d.max_subgroup_size, d.pinned_subgroup_size);
    std::printf("     memory heaps: %s\n", heaps_text(d).c_str());
    if (!d.unsupported_reason.empty()) std::printf("     unusable: %s\n", d.unsupported_reason.c_str());
  }
  if (devices.empty()) std::printf("no Vulkan devices\n");
  else if (chosen < devices.size()) std::printf("(* = the device vkloco uses with these options)\n");
  return 0;
}

}  // namespace

void add_devices_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* cmd = app.add_subcommand("devices", "List the Vulkan devices and which one vkloco uses");
  cmd->callback([&global, &run] { run = [&global] { return print_devices(global); }; });
}

}  // namespace vkloco::cli
