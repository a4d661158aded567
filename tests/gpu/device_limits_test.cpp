// The warnings about a device's timers are a pure function of its description: tested
// without a driver, on descriptions of the devices vkloco meets.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vkloco/gpu/device_selection.hpp"

namespace vkloco::gpu {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

DeviceInfo device(std::string name, DeviceType type, std::uint32_t timestamp_valid_bits) {
  DeviceInfo d;
  d.name = std::move(name);
  d.type = type;
  d.limits.timestamp_valid_bits = timestamp_valid_bits;
  d.limits.timestamp_period_ns = 1.0f;
  d.limits.timestamp_compute_and_graphics = true;
  return d;
}

TEST(TimingWarnings, NoneForAGpuWithTimestamps) {
  EXPECT_THAT(timing_warnings(device("NVIDIA GeForce RTX 2060", DeviceType::discrete, 64)), IsEmpty());
  EXPECT_THAT(timing_warnings(device("Intel(R) UHD Graphics 630", DeviceType::integrated, 36)), IsEmpty());
}

TEST(TimingWarnings, LavapipeTimestampsMeasureSerializedWork) {
  // lavapipe reports 64 valid bits and a 1 ns period: its timestamps exist but time
  // commands run one after another on the host.
  EXPECT_THAT(timing_warnings(device("llvmpipe (LLVM 15.0.6, 256 bits)", DeviceType::cpu, 64)),
              ElementsAre(AllOf(HasSubstr("llvmpipe (LLVM 15.0.6, 256 bits) is a CPU device"),
                                HasSubstr("serialized work"),
                                HasSubstr("vkloco-prof will time per submission on the CPU"))));
}

TEST(TimingWarnings, QueueWithoutTimestampsSaysSoWhateverTheDeviceType) {
  for (DeviceType type : {DeviceType::discrete, DeviceType::cpu}) {
    EXPECT_THAT(timing_warnings(device("some GPU", type, 0)),
                ElementsAre(AllOf(HasSubstr("some GPU has no timestamps"), HasSubstr("timestampValidBits 0"),
                                  HasSubstr("vkloco-prof will time per submission on the CPU"))))
        << to_string(type);
  }
}

TEST(TimingWarnings, TimestampsOnlyOnSomeQueuesAreFineWhereVklocosQueueHasThem) {
  DeviceInfo d = device("a GPU timing only its graphics queue", DeviceType::discrete, 48);
  d.limits.timestamp_compute_and_graphics = false;
  EXPECT_THAT(timing_warnings(d), IsEmpty());
}

}  // namespace
}  // namespace vkloco::gpu
