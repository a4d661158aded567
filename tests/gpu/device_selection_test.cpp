// Device choice is a pure function of the devices' descriptions: tested without a driver.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vkloco/error.hpp"
#include "vkloco/gpu/device_selection.hpp"

namespace vkloco::gpu {
namespace {

using ::testing::HasSubstr;

DeviceInfo device(std::uint32_t index, std::string name, DeviceType type, std::string unusable = {}) {
  DeviceInfo d;
  d.index = index;
  d.name = std::move(name);
  d.type = type;
  d.unsupported_reason = std::move(unusable);
  return d;
}

const std::vector<DeviceInfo> kLaptop{
    device(0, "llvmpipe (LLVM 15.0.6, 256 bits)", DeviceType::cpu),
    device(1, "Intel(R) UHD Graphics 630", DeviceType::integrated),
    device(2, "NVIDIA GeForce RTX 2060", DeviceType::discrete),
};

std::string error_of(std::span<const DeviceInfo> devices, std::string_view selector) {
  try {
    choose_device(devices, selector);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(DeviceSelection, DefaultPrefersDiscreteThenIntegratedThenCpu) {
  EXPECT_EQ(choose_device(kLaptop, ""), 2u);
  const std::vector no_discrete(kLaptop.begin(), kLaptop.begin() + 2);
  EXPECT_EQ(choose_device(no_discrete, ""), 1u);
  const std::vector cpu_only(kLaptop.begin(), kLaptop.begin() + 1);
  EXPECT_EQ(choose_device(cpu_only, ""), 0u);
}

TEST(DeviceSelection, DefaultSkipsUnusableDevices) {
  std::vector devices = kLaptop;
  devices[2].unsupported_reason = "Vulkan 1.2.0 < 1.3 required";
  EXPECT_EQ(choose_device(devices, ""), 1u);
}

TEST(DeviceSelection, SelectsByIndex) { EXPECT_EQ(choose_device(kLaptop, "0"), 0u); }

TEST(DeviceSelection, SelectsByCaseInsensitiveNameSubstring) {
  EXPECT_EQ(choose_device(kLaptop, "LLVMPIPE"), 0u);
  EXPECT_EQ(choose_device(kLaptop, "uhd"), 1u);
  EXPECT_EQ(choose_device(kLaptop, "RTX"), 2u);
}

TEST(DeviceSelection, NameMatchingNothingIsAnErrorListingTheDevices) {
  const std::string message = error_of(kLaptop, "radeon");
  EXPECT_THAT(message, HasSubstr("'radeon'"));
  EXPECT_THAT(message, HasSubstr("NVIDIA GeForce RTX 2060"));
  EXPECT_THAT(message, HasSubstr("llvmpipe"));
}

TEST(DeviceSelection, IndexOutOfRangeIsAnError) {
  EXPECT_THAT(error_of(kLaptop, "7"), HasSubstr("device index 7 does not exist"));
}

TEST(DeviceSelection, SelectingAnUnusableDeviceSaysWhy) {
  std::vector devices = kLaptop;
  devices[1].unsupported_reason = "no subgroup arithmetic in compute shaders";
  EXPECT_THAT(error_of(devices, "Intel"), HasSubstr("no subgroup arithmetic"));
}

TEST(DeviceSelection, NoDeviceIsAnErrorNamingTheDriverPackage) {
  EXPECT_THAT(error_of({}, ""), HasSubstr("mesa-vulkan-drivers"));
}

TEST(DeviceSelection, NoUsableDeviceIsAnError) {
  const std::vector devices{device(0, "old GPU", DeviceType::discrete, "Vulkan 1.1.0 < 1.3 required")};
  EXPECT_THAT(error_of(devices, ""), HasSubstr("Vulkan 1.1.0 < 1.3 required"));
}

TEST(DeviceSelection, FormatsApiVersions) {
  EXPECT_EQ(api_version_string((1u << 22) | (3u << 12) | 230u), "1.3.230");
}

}  // namespace
}  // namespace vkloco::gpu
