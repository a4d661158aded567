// `vkloco bench track` without ViSP (CMake did not find it): the peer is reported as not
// built in and skipped.
#include "bench_visp.hpp"

#include "vkloco/error.hpp"

namespace vkloco::cli {

bool visp_built_in() { return false; }

std::string visp_version() { return {}; }

struct VispDepthTracker::State {};

VispDepthTracker::VispDepthTracker(const PinholeCamera&, const std::vector<Eigen::Vector3f>&,
                                   const std::vector<std::uint32_t>&, const VispOptions&) {
  throw Error("this vkloco was built without ViSP (install libvisp-dev and configure again)");
}

VispDepthTracker::~VispDepthTracker() = default;

VispRun VispDepthTracker::track(const std::vector<std::vector<std::uint16_t>>&, double, const Eigen::Isometry3d&,
                                unsigned) {
  return {};
}

std::size_t VispDepthTracker::faces() const { return 0; }
double VispDepthTracker::setup_ms() const { return 0.0; }

}  // namespace vkloco::cli
