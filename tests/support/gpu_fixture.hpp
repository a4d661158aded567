#pragma once
// One Vulkan device per test binary (lavapipe in CI), always with the Khronos validation
// layer on. A test fails if the layer reports any warning or error while it runs.

#include <gtest/gtest.h>

#include <memory>

#include "vkloco/gpu/context.hpp"

namespace vkloco::test {

inline const gpu::Context& shared_gpu_context() {
  static const std::unique_ptr<gpu::Context> context = [] {
    return std::make_unique<gpu::Context>(gpu::Context::create({.validation = true}));
  }();
  return *context;
}

class GpuTest : public ::testing::Test {
 protected:
  const gpu::Context& context() const { return shared_gpu_context(); }

  void SetUp() override { messages_before_ = context().validation_messages().size(); }

  void TearDown() override {
    context().wait_idle();
    const auto messages = context().validation_messages();
    for (std::size_t i = messages_before_; i < messages.size(); ++i) {
      ADD_FAILURE() << "validation " << (messages[i].is_error ? "error" : "warning") << ": "
                    << messages[i].text;
    }
  }

 private:
  std::size_t messages_before_ = 0;
};

}  // namespace vkloco::test
