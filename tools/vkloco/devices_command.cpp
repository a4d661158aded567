#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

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

const char* yes_no(bool value) { return value ? "yes" : "no"; }

nlohmann::json limits_json(const gpu::DeviceInfo& d) {
  const gpu::DeviceLimits& l = d.limits;
  return {{"max_compute_shared_memory_bytes", l.max_compute_shared_memory_bytes},
          {"max_compute_workgroup_size", l.max_compute_workgroup_size},
          {"max_compute_workgroup_invocations", l.max_compute_workgroup_invocations},
          {"timestamp_period_ns", l.timestamp_period_ns},
          {"timestamp_valid_bits", l.timestamp_valid_bits},
          {"timestamp_compute_and_graphics", l.timestamp_compute_and_graphics},
          {"shader_float64", d.shader_float64},
          {"pipeline_statistics_query", l.pipeline_statistics_query},
          {"max_storage_buffer_range_bytes", l.max_storage_buffer_range_bytes},
          {"max_image_dimension_2d", l.max_image_dimension_2d}};
}

void print_limits(const gpu::DeviceInfo& d) {
  const gpu::DeviceLimits& l = d.limits;
  std::printf("     compute: shared memory %u B, workgroup %ux%ux%u (%u invocations), float64 %s\n",
              l.max_compute_shared_memory_bytes, l.max_compute_workgroup_size[0], l.max_compute_workgroup_size[1],
              l.max_compute_workgroup_size[2], l.max_compute_workgroup_invocations, yes_no(d.shader_float64));
  std::printf("     timestamps: %u valid bits, period %g ns, timestampComputeAndGraphics %s; "
              "pipeline statistics %s\n",
              l.timestamp_valid_bits, double(l.timestamp_period_ns), yes_no(l.timestamp_compute_and_graphics),
              yes_no(l.pipeline_statistics_query));
  std::printf("     storage buffer range %u B, 2-D images up to %u px\n", l.max_storage_buffer_range_bytes,
              l.max_image_dimension_2d);
  for (const std::string& warning : gpu::timing_warnings(d)) std::printf("     warning: %s\n", warning.c_str());
}

nlohmann::json to_json(const gpu::DeviceInfo& d, bool limits) {
  nlohmann::json heaps = nlohmann::json::array();
  for (const gpu::MemoryHeap& h : d.heaps) {
    heaps.push_back({{"size_bytes", h.size_bytes}, {"device_local", h.device_local}});
  }
  nlohmann::json out = {{"index", d.index},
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
  if (limits) {
    out["limits"] = limits_json(d);
    out["warnings"] = gpu::timing_warnings(d);
  }
  return out;
}

int print_devices(const GlobalOptions& global, bool limits) {
  const std::vector<gpu::DeviceInfo> devices = gpu::list_devices();
  if (global.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& d : devices) out.push_back(to_json(d, limits));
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
    if (limits) print_limits(d);
  }
  if (devices.empty()) std::printf("no Vulkan devices\n");
  else if (chosen < devices.size()) std::printf("(* = the device vkloco uses with these options)\n");
  return 0;
}

}  // namespace

void add_devices_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* cmd = app.add_subcommand("devices", "List the Vulkan devices and which one vkloco uses");
  auto limits = std::make_shared<bool>(false);
  cmd->add_flag("--limits", *limits,
                "also the limits the pipeline depends on (shared memory, workgroups, timestamps, float64) "
                "and warnings where GPU timestamps would mislead");
  cmd->callback([&global, &run, limits] { run = [&global, limits] { return print_devices(global, *limits); }; });
}

}  // namespace vkloco::cli
