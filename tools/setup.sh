#!/usr/bin/env bash
# Sets up a Debian 12 machine for vkloco and builds it, then either runs the main job
# (`run`) or the whole test suite through ctest (`test`). Installs only the Debian packages
# that are missing: directly as root, through sudo otherwise.
set -euo pipefail

usage() { echo "usage: tools/setup.sh run|test [extra arguments for vkloco mission]" >&2; exit 2; }
[ $# -ge 1 ] || usage
mode=$1; shift
case "$mode" in run|test) ;; *) usage ;; esac

cd "$(dirname "$0")/.."

# Build tools, the Vulkan loader and CPU driver (lavapipe), shader compiler, validation
# layer, and the libraries vkloco builds against (OpenCV with contrib: the ICPOdometry peer of
# `vkloco bench track`; libopencv-dev holds its CMake package; ViSP: its dense depth tracker
# peer, optional at build time; Open3D: the enriched map's point clouds; MuJoCo: the physics
# of a mission's simulated world; GNU parallel: the mission batch runner; Chromium: a test
# opens the mission report's page headless).
packages=(
  cmake ninja-build g++ pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslc spirv-tools
  libeigen3-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  libtinygltf-dev libdraco-dev libpng-dev
  libopencv-dev libopencv-contrib-dev libvisp-dev
  libceres-dev libsqlite3-dev libopen3d-dev libmujoco-dev parallel chromium
  libglfw3-dev xvfb
  libgtest-dev libgmock-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    sudo_cmd=()
  elif command -v sudo >/dev/null; then
    sudo_cmd=(sudo)
  else
    echo "setup: missing Debian packages (${missing[*]}) and neither root nor sudo to install them" >&2
    exit 1
  fi
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# VKLOCO_SHARED_DATA names the folder of public test data (icl_livingroom1_micro/) when it
# is not ../shared/data beside the repository; tests that need it skip without it.
cmake --preset release ${VKLOCO_SHARED_DATA:+-DVKLOCO_SHARED_DATA_DIR="$VKLOCO_SHARED_DATA"}
cmake --build --preset release

case "$mode" in
  run) exec ./build/release/tools/vkloco mission "$@" ;;
  test) exec ctest --preset release ;;
esac
