#include <gtest/gtest.h>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {
namespace {

TEST(MapNames, LayersAndLinkKindsHaveTheirFileNames) {
  EXPECT_EQ(to_string(Layer::prior), "prior");
  EXPECT_EQ(to_string(Layer::temporary), "temporary");
  EXPECT_EQ(to_string(LinkKind::neighbour), "neighbour");
  EXPECT_EQ(to_string(LinkKind::loop), "loop");
  EXPECT_EQ(to_string(LinkKind::layer), "layer");
}

}  // namespace
}  // namespace vkloco::slam
